#pragma once
// GradientScalar<N>: forward-mode first-order AD, a value and its dense
// gradient over N inputs (Griewank & Walther, Evaluating Derivatives, 2nd
// ed., SIAM 2008, ch. 3). AdKernels::Linearize runs a model's Rhs on it for
// f and the Jacobian [fx fu] in one pass.
//
// Elementary functions take their derivatives from the one table
// (elementary_ad.h -> expr/elementary.h), and every operation rounds as the
// tape's does (tape_ad.h: a node's tangent is da * t_a + db * t_b), so
// Linearize and WeightedHessian return bitwise the same Jacobian.
//
// A plain value type (a fixed-size array, no heap), found by argument-
// dependent lookup (`using std::sin; sin(x)` in a model picks it up).
// Comparisons compare values; a model that branches gets the derivative of
// the branch taken (its sparsity is handled by the probe, sparsity_scalar.h).

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "nmpc_sim/models/elementary_ad.h"

namespace nmpc {
namespace ad {

template <int N>
struct GradientScalar {
  static_assert(N >= 1, "GradientScalar: at least one input");
  double v;
  std::array<double, N> g;

  GradientScalar() : v(0.0) { g.fill(0.0); }
  GradientScalar(double value) : v(value) { g.fill(0.0); }  // NOLINT: constants convert implicitly
  /// Makes this independent variable number `index`, in place (seed an
  /// Eigen vector's entries this way rather than by assigning a temporary:
  /// a seeded temporary copied in stalls on store forwarding).
  void SetVariable(double value, int index) {
    v = value;
    g.fill(0.0);
    g[index] = 1.0;
  }

  GradientScalar& operator+=(const GradientScalar& b) {
    v += b.v;
    for (int i = 0; i < N; ++i) g[i] += b.g[i];
    return *this;
  }
  GradientScalar& operator-=(const GradientScalar& b) {
    v -= b.v;
    for (int i = 0; i < N; ++i) g[i] -= b.g[i];
    return *this;
  }
  GradientScalar& operator*=(double c) {
    v *= c;
    for (int i = 0; i < N; ++i) g[i] *= c;
    return *this;
  }
  GradientScalar& operator+=(double c) {
    v += c;
    return *this;
  }
  GradientScalar& operator-=(double c) {
    v -= c;
    return *this;
  }
  GradientScalar& operator*=(const GradientScalar& b) { return *this = *this * b; }
  GradientScalar& operator/=(const GradientScalar& b) { return *this = *this / b; }
  GradientScalar& operator/=(double c) { return *this = *this / c; }

  friend GradientScalar operator+(const GradientScalar& a) { return a; }
  friend GradientScalar operator-(const GradientScalar& a) {
    GradientScalar r = a;
    r.v = -a.v;
    for (int i = 0; i < N; ++i) r.g[i] = -a.g[i];
    return r;
  }
  friend GradientScalar operator+(GradientScalar a, const GradientScalar& b) { return a += b; }
  friend GradientScalar operator-(GradientScalar a, const GradientScalar& b) { return a -= b; }
  friend GradientScalar operator*(const GradientScalar& a, const GradientScalar& b) {
    GradientScalar r;
    r.v = a.v * b.v;
    for (int i = 0; i < N; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
    return r;
  }
  // q = a / b: g_q = g_a / b - (q / b) g_b, in the tape's rounding.
  friend GradientScalar operator/(const GradientScalar& a, const GradientScalar& b) {
    GradientScalar r;
    r.v = a.v / b.v;
    const double inv = 1.0 / b.v, db = -r.v * inv;
    for (int i = 0; i < N; ++i) r.g[i] = inv * a.g[i] + db * b.g[i];
    return r;
  }
  friend GradientScalar operator+(GradientScalar a, double c) { return a += c; }
  friend GradientScalar operator+(double c, GradientScalar a) { return a += c; }
  friend GradientScalar operator-(GradientScalar a, double c) { return a -= c; }
  friend GradientScalar operator-(double c, const GradientScalar& a) {
    GradientScalar r = -a;
    r.v += c;
    return r;
  }
  friend GradientScalar operator*(GradientScalar a, double c) { return a *= c; }
  friend GradientScalar operator*(double c, GradientScalar a) { return a *= c; }
  friend GradientScalar operator/(const GradientScalar& a, double c) {
    GradientScalar r;
    r.v = a.v / c;  // exactly the double quotient
    const double inv = 1.0 / c;
    for (int i = 0; i < N; ++i) r.g[i] = a.g[i] * inv;
    return r;
  }
  friend GradientScalar operator/(double c, const GradientScalar& a) {
    const double inv = 1.0 / a.v, q = c / a.v;
    return Chain(a, q, -q * inv);
  }

  /// r = d1 * a with value `value` (the chain rule of a unary function).
  /// An infinite or NaN partial (sqrt at 0, the table's edges) reaches only
  /// the entries its argument's gradient has, not the zeros (Inf * 0 would
  /// make every entry NaN), as on the tape, which works over supports.
  static GradientScalar Chain(const GradientScalar& a, double value, double d1) {
    GradientScalar r;
    r.v = value;
    if (std::isfinite(d1)) {
      for (int i = 0; i < N; ++i) r.g[i] = d1 * a.g[i];
    } else {
      for (int i = 0; i < N; ++i) r.g[i] = a.g[i] == 0.0 ? 0.0 : d1 * a.g[i];
    }
    return r;
  }
  /// r = da * a + db * b with value `value` (non-finite partials as above).
  static GradientScalar Chain(const GradientScalar& a, const GradientScalar& b, double value,
                              double da, double db) {
    GradientScalar r;
    r.v = value;
    if (std::isfinite(da) && std::isfinite(db)) {
      for (int i = 0; i < N; ++i) r.g[i] = da * a.g[i] + db * b.g[i];
    } else {
      for (int i = 0; i < N; ++i)
        r.g[i] = (a.g[i] == 0.0 ? 0.0 : da * a.g[i]) + (b.g[i] == 0.0 ? 0.0 : db * b.g[i]);
    }
    return r;
  }
};

#define NMPC_AD_GRADIENT_COMPARE(op)                                                \
  template <int N>                                                                  \
  inline bool operator op(const GradientScalar<N>& a, const GradientScalar<N>& b) { \
    return a.v op b.v;                                                              \
  }                                                                                 \
  template <int N>                                                                  \
  inline bool operator op(const GradientScalar<N>& a, double b) {                   \
    return a.v op b;                                                                \
  }                                                                                 \
  template <int N>                                                                  \
  inline bool operator op(double a, const GradientScalar<N>& b) {                   \
    return a op b.v;                                                                \
  }
NMPC_AD_GRADIENT_COMPARE(<)
NMPC_AD_GRADIENT_COMPARE(>)
NMPC_AD_GRADIENT_COMPARE(<=)
NMPC_AD_GRADIENT_COMPARE(>=)
NMPC_AD_GRADIENT_COMPARE(==)
NMPC_AD_GRADIENT_COMPARE(!=)
#undef NMPC_AD_GRADIENT_COMPARE

#define NMPC_AD_GRADIENT_UNARY(name, entry)                   \
  template <int N>                                            \
  inline GradientScalar<N> name(const GradientScalar<N>& a) { \
    const expr::Unary r = expr::entry(a.v);                   \
    return GradientScalar<N>::Chain(a, r.v, r.d);             \
  }
NMPC_AD_UNARY_FUNCTIONS(NMPC_AD_GRADIENT_UNARY)
#undef NMPC_AD_GRADIENT_UNARY

#define NMPC_AD_GRADIENT_BINARY(name, entry)                                              \
  template <int N>                                                                        \
  inline GradientScalar<N> name(const GradientScalar<N>& a, const GradientScalar<N>& b) { \
    const expr::Binary r = expr::entry(a.v, b.v);                                         \
    return GradientScalar<N>::Chain(a, b, r.v, r.da, r.db);                               \
  }
NMPC_AD_BINARY_FUNCTIONS(NMPC_AD_GRADIENT_BINARY)
#undef NMPC_AD_GRADIENT_BINARY

/// abs(x) = x >= 0 ? x : -x (the table's convention: d abs(0) = +1).
template <int N>
inline GradientScalar<N> abs(const GradientScalar<N>& a) {
  return a.v < 0.0 ? -a : a;
}
/// x^c for a constant c: 0 and 1 are identities, 2 a product (exact).
template <int N>
inline GradientScalar<N> pow(const GradientScalar<N>& a, double c) {
  if (c == 0.0) return GradientScalar<N>(1.0);
  if (c == 1.0) return a;
  if (c == 2.0) return a * a;
  const expr::Unary r = expr::PowConstD(a.v, c);
  return GradientScalar<N>::Chain(a, r.v, r.d);
}
/// a^b; an exponent that depends on no input is the constant case (its
/// partial, NaN for a <= 0, would otherwise reach the gradient as NaN * 0).
template <int N>
inline GradientScalar<N> pow(const GradientScalar<N>& a, const GradientScalar<N>& b) {
  bool constant_exponent = true;
  for (int i = 0; i < N; ++i) constant_exponent = constant_exponent && b.g[i] == 0.0;
  if (constant_exponent) return pow(a, b.v);
  const expr::Binary r = expr::PowD(a.v, b.v);
  return GradientScalar<N>::Chain(a, b, r.v, r.da, r.db);
}

}  // namespace ad
}  // namespace nmpc

namespace Eigen {
template <int N>
struct NumTraits<nmpc::ad::GradientScalar<N>> : NumTraits<double> {
  using Real = nmpc::ad::GradientScalar<N>;
  using NonInteger = nmpc::ad::GradientScalar<N>;
  using Nested = nmpc::ad::GradientScalar<N>;
  using Literal = double;
  enum {
    IsComplex = 0,
    RequireInitialization = 1,
    ReadCost = N + 1,
    AddCost = N + 1,
    MulCost = 3 * N
  };
};
}  // namespace Eigen
