#pragma once
// Uniform time grids whose points are exact decimals where the user wrote
// decimals.
//
// t0 + k * dt in binary floating point drifts off the decimal grid: with
// dt = 0.1, 3 * 0.1 = 0.30000000000000004. When t0 and dt are short
// decimals (at most 15 places), both are integers T0, D on the scale 10^-d,
// and t_k = (T0 + k D) / 10^d is a quotient of two exactly representable
// integers: IEEE division rounds it once, to the double nearest the decimal
// value, which prints as that decimal (0.3). Grids that are not short
// decimals, or whose integers would exceed 2^53, fall back to t0 + k dt.

namespace nmpc {

class TimeGrid {
 public:
  TimeGrid(double t0, double dt);

  /// The k-th grid point.
  double operator()(long k) const;

  double t0() const { return t0_; }
  double dt() const { return dt_; }
  /// True when the points are exact decimals (the integer form is used).
  bool decimal() const { return places_ >= 0; }

 private:
  double t0_, dt_;
  int places_ = -1;     ///< d, or -1 for the floating-point fallback
  double scale_ = 1.0;  ///< 10^d
  double start_ = 0.0;  ///< T0
  double step_ = 0.0;   ///< D
};

/// Decimal places (0..15) with which v is written exactly as a decimal, i.e.
/// the smallest d with round(v 10^d) / 10^d == v; -1 if there is none.
int DecimalPlaces(double v);

}  // namespace nmpc
