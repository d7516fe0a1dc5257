#pragma once
// Lanes<L>: L doubles computed in lock step, the value type of a tape that
// records one model evaluation for L points at once (tape_ad.h,
// AdKernels::NonlinearWeightedHessians). Arithmetic and the elementary functions
// act lane by lane; the loops have a compile-time trip count, so the
// compiler turns them into vector instructions.
//
// A comparison can only return one bool: Compare returns lane 0's answer
// and, when another lane answers differently, raises the divergence flag it
// is given (the recording's: HessianTape::diverged() in tape_ad.h, whose
// TapeScalar comparisons pass it). A model whose control flow depends on its
// values then takes a different path in some lane; the kernel sees the flag
// and evaluates those points one at a time instead, so a lane never silently
// follows another lane's branch. Lanes have no comparison operators of their
// own: there is no flag without a recording.

#include <cmath>

namespace nmpc {
namespace ad {

template <int L>
struct Lanes {
  static_assert(L >= 1, "Lanes: at least one lane");
  double x[L];

  Lanes() = default;  // uninitialised, like a double
  Lanes(double c) {   // NOLINT: constants broadcast implicitly
    for (int l = 0; l < L; ++l) x[l] = c;
  }
  double& operator[](int l) { return x[l]; }
  double operator[](int l) const { return x[l]; }

  /// True when every lane is exactly zero.
  bool AllZero() const {
    bool zero = true;
    for (int l = 0; l < L; ++l) zero = zero && x[l] == 0.0;
    return zero;
  }

  template <typename F>
  static Lanes Map(const Lanes& a, F f) {
    Lanes r;
    for (int l = 0; l < L; ++l) r.x[l] = f(a.x[l]);
    return r;
  }
  template <typename F>
  static Lanes Map(const Lanes& a, const Lanes& b, F f) {
    Lanes r;
    for (int l = 0; l < L; ++l) r.x[l] = f(a.x[l], b.x[l]);
    return r;
  }

  Lanes& operator+=(const Lanes& b) {
    for (int l = 0; l < L; ++l) x[l] += b.x[l];
    return *this;
  }
  Lanes& operator-=(const Lanes& b) {
    for (int l = 0; l < L; ++l) x[l] -= b.x[l];
    return *this;
  }
};

inline bool AllZero(double v) { return v == 0.0; }
template <int L>
inline bool AllZero(const Lanes<L>& v) {
  return v.AllZero();
}

template <int L>
inline Lanes<L> operator-(const Lanes<L>& a) {
  return Lanes<L>::Map(a, [](double p) { return -p; });
}
#define NMPC_AD_LANES_BINARY(op)                                      \
  template <int L>                                                    \
  inline Lanes<L> operator op(const Lanes<L>& a, const Lanes<L>& b) { \
    Lanes<L> r;                                                       \
    for (int l = 0; l < L; ++l) r.x[l] = a.x[l] op b.x[l];            \
    return r;                                                         \
  }                                                                   \
  template <int L>                                                    \
  inline Lanes<L> operator op(const Lanes<L>& a, double c) {          \
    Lanes<L> r;                                                       \
    for (int l = 0; l < L; ++l) r.x[l] = a.x[l] op c;                 \
    return r;                                                         \
  }                                                                   \
  template <int L>                                                    \
  inline Lanes<L> operator op(double c, const Lanes<L>& b) {          \
    Lanes<L> r;                                                       \
    for (int l = 0; l < L; ++l) r.x[l] = c op b.x[l];                 \
    return r;                                                         \
  }
NMPC_AD_LANES_BINARY(+)
NMPC_AD_LANES_BINARY(-)
NMPC_AD_LANES_BINARY(*)
NMPC_AD_LANES_BINARY(/)
#undef NMPC_AD_LANES_BINARY

/// a op b: lane 0's answer; *diverged is set when another lane answers
/// differently (left alone otherwise). For double, simply a op b.
template <int L, typename Op>
inline bool Compare(const Lanes<L>& a, const Lanes<L>& b, Op op, bool* diverged) {
  const bool first = op(a.x[0], b.x[0]);
  bool differ = false;
  for (int l = 1; l < L; ++l) differ = differ || op(a.x[l], b.x[l]) != first;
  if (differ) *diverged = true;
  return first;
}
template <typename Op>
inline bool Compare(double a, double b, Op op, bool* /*diverged*/) {
  return op(a, b);
}

#define NMPC_AD_LANES_UNARY_FUNCTION(name)                          \
  template <int L>                                                  \
  inline Lanes<L> name(const Lanes<L>& a) {                         \
    return Lanes<L>::Map(a, [](double p) { return std::name(p); }); \
  }
NMPC_AD_LANES_UNARY_FUNCTION(sin)
NMPC_AD_LANES_UNARY_FUNCTION(cos)
NMPC_AD_LANES_UNARY_FUNCTION(tan)
NMPC_AD_LANES_UNARY_FUNCTION(asin)
NMPC_AD_LANES_UNARY_FUNCTION(acos)
NMPC_AD_LANES_UNARY_FUNCTION(atan)
NMPC_AD_LANES_UNARY_FUNCTION(sinh)
NMPC_AD_LANES_UNARY_FUNCTION(cosh)
NMPC_AD_LANES_UNARY_FUNCTION(tanh)
NMPC_AD_LANES_UNARY_FUNCTION(exp)
NMPC_AD_LANES_UNARY_FUNCTION(log)
NMPC_AD_LANES_UNARY_FUNCTION(sqrt)
#undef NMPC_AD_LANES_UNARY_FUNCTION

template <int L>
inline Lanes<L> pow(const Lanes<L>& a, double p) {
  return Lanes<L>::Map(a, [p](double q) { return std::pow(q, p); });
}
template <int L>
inline Lanes<L> atan2(const Lanes<L>& y, const Lanes<L>& x) {
  return Lanes<L>::Map(y, x, [](double p, double q) { return std::atan2(p, q); });
}

}  // namespace ad
}  // namespace nmpc
