#pragma once
// Control bounds lower <= u <= upper (componentwise; -inf / +inf: none) and
// the clip a saturating controller applies:
//   clip(u)_i = min(max(u_i, lower_i), upper_i).
// A control is saturated when the law lies beyond a bound by more than
// kSaturationTolerance (1 + |bound|), i.e. when the clip changed it by more
// than round-off.

#include <string>

#include <Eigen/Core>

namespace nmpc {

inline constexpr double kSaturationTolerance = 1e-9;

struct ControlBounds {
  Eigen::VectorXd lower, upper;  ///< nu each, or both empty (no bounds)

  bool empty() const { return lower.size() == 0 && upper.size() == 0; }
  /// Both of size nu (or both empty), no NaN, lower <= upper, lower < +inf
  /// and upper > -inf.
  bool IsValid(int nu, std::string* error) const;
  /// Clips u in place; returns true when it was saturated (see above).
  bool Clip(Eigen::VectorXd* u) const;
  /// How far u lies beyond the bounds, per control (0 inside).
  Eigen::VectorXd Excess(const Eigen::VectorXd& u) const;
};

}  // namespace nmpc
