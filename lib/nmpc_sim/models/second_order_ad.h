#pragma once
// Scalar types for the plant AD kernels (autodiff_plant.h).
//
// SparsityScalar: a double that also carries, as bit sets over the input
//   variables v (at most 64), the variables it depends on (`dep`) and the
//   variables that enter it nonlinearly (`nl`: j is in nl when some second
//   derivative d2/dv_j dv_k may be nonzero). Running a model's Rhs on it once
//   gives, structurally and exactly (no numerical test), the rows/columns of
//   the Hessian of mu' f that can be nonzero, for every mu and every point
//   (the rules are those of Hessian sparsity propagation; Walther, "Computing
//   sparse Hessians with automatic differentiation", ACM TOMS 34(1), 2008,
//   reduced here to the union over rows). Branches in Rhs follow the probe
//   point's values, so callers probe at several points and take the union.
//
// HessianScalar<N, M>: forward-mode second order ("hyper-dual" / truncated
//   Taylor) arithmetic with a dense gradient over all N inputs and the packed
//   lower triangle of the Hessian over the first M inputs only. When the
//   inputs are ordered so that the first M are exactly the nonlinear ones,
//   the Hessian over all N is the M x M block padded with zeros, so one pass
//   gives f, the full Jacobian and the exact Hessian at O(N + M^2) work per
//   operation instead of the O(N^2) (plus nested-expression overhead) of
//   Eigen's AutoDiffScalar<AutoDiffScalar>. M = 0 is plain forward mode.
//
// Both are plain value types (fixed-size arrays, no heap) with the operators
// and <cmath> functions the models use, found by argument-dependent lookup
// (`using std::sin; sin(x)` in a model's Rhs picks them up).

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace nmpc {
namespace ad {

// ---------------------------------------------------------------------------
// SparsityScalar
// ---------------------------------------------------------------------------

struct SparsityScalar {
  double v = 0.0;
  std::uint64_t dep = 0;  ///< variables this value depends on
  std::uint64_t nl = 0;   ///< variables with possibly nonzero second derivatives

  SparsityScalar() = default;
  SparsityScalar(double value) : v(value) {}  // NOLINT: constants convert implicitly
  static SparsityScalar Variable(double value, int index) {
    SparsityScalar s(value);
    s.dep = std::uint64_t{1} << index;
    return s;
  }
  SparsityScalar& operator+=(const SparsityScalar& b);
  SparsityScalar& operator-=(const SparsityScalar& b);
  SparsityScalar& operator*=(const SparsityScalar& b);
  SparsityScalar& operator/=(const SparsityScalar& b);
};

inline SparsityScalar Linear(const SparsityScalar& a, const SparsityScalar& b, double v) {
  SparsityScalar r(v);
  r.dep = a.dep | b.dep;
  r.nl = a.nl | b.nl;
  return r;
}
// A nonlinear function of the inputs' values (sin, exp, 1/x, ...).
inline SparsityScalar Nonlinear(const SparsityScalar& a, double v) {
  SparsityScalar r(v);
  r.dep = a.dep;
  r.nl = a.dep;
  return r;
}
inline SparsityScalar Nonlinear(const SparsityScalar& a, const SparsityScalar& b, double v) {
  SparsityScalar r(v);
  r.dep = a.dep | b.dep;
  r.nl = a.dep | b.dep;
  return r;
}

inline SparsityScalar operator+(const SparsityScalar& a) { return a; }
inline SparsityScalar operator-(const SparsityScalar& a) {
  SparsityScalar r = a;
  r.v = -a.v;
  return r;
}
inline SparsityScalar operator+(const SparsityScalar& a, const SparsityScalar& b) {
  return Linear(a, b, a.v + b.v);
}
inline SparsityScalar operator-(const SparsityScalar& a, const SparsityScalar& b) {
  return Linear(a, b, a.v - b.v);
}
// H(ab) = a H(b) + b H(a) + g_a g_b' + g_b g_a'.
inline SparsityScalar operator*(const SparsityScalar& a, const SparsityScalar& b) {
  SparsityScalar r(a.v * b.v);
  r.dep = a.dep | b.dep;
  r.nl = a.nl | b.nl | (b.dep ? a.dep : 0) | (a.dep ? b.dep : 0);
  return r;
}
// a / b = a * (1/b) with 1/b nonlinear in b's variables.
inline SparsityScalar operator/(const SparsityScalar& a, const SparsityScalar& b) {
  SparsityScalar r(a.v / b.v);
  r.dep = a.dep | b.dep;
  r.nl = a.nl | b.dep | (b.dep ? a.dep : 0);
  return r;
}
inline SparsityScalar& SparsityScalar::operator+=(const SparsityScalar& b) { return *this = *this + b; }
inline SparsityScalar& SparsityScalar::operator-=(const SparsityScalar& b) { return *this = *this - b; }
inline SparsityScalar& SparsityScalar::operator*=(const SparsityScalar& b) { return *this = *this * b; }
inline SparsityScalar& SparsityScalar::operator/=(const SparsityScalar& b) { return *this = *this / b; }

#define NMPC_AD_SPARSITY_COMPARE(op) \
  inline bool operator op(const SparsityScalar& a, const SparsityScalar& b) { return a.v op b.v; }
NMPC_AD_SPARSITY_COMPARE(<)
NMPC_AD_SPARSITY_COMPARE(>)
NMPC_AD_SPARSITY_COMPARE(<=)
NMPC_AD_SPARSITY_COMPARE(>=)
NMPC_AD_SPARSITY_COMPARE(==)
NMPC_AD_SPARSITY_COMPARE(!=)
#undef NMPC_AD_SPARSITY_COMPARE

#define NMPC_AD_SPARSITY_UNARY(name) \
  inline SparsityScalar name(const SparsityScalar& a) { return Nonlinear(a, std::name(a.v)); }
NMPC_AD_SPARSITY_UNARY(sin)
NMPC_AD_SPARSITY_UNARY(cos)
NMPC_AD_SPARSITY_UNARY(tan)
NMPC_AD_SPARSITY_UNARY(asin)
NMPC_AD_SPARSITY_UNARY(acos)
NMPC_AD_SPARSITY_UNARY(atan)
NMPC_AD_SPARSITY_UNARY(sinh)
NMPC_AD_SPARSITY_UNARY(cosh)
NMPC_AD_SPARSITY_UNARY(tanh)
NMPC_AD_SPARSITY_UNARY(exp)
NMPC_AD_SPARSITY_UNARY(log)
NMPC_AD_SPARSITY_UNARY(sqrt)
#undef NMPC_AD_SPARSITY_UNARY
inline SparsityScalar abs(const SparsityScalar& a) {  // piecewise linear
  SparsityScalar r = a;
  r.v = std::abs(a.v);
  return r;
}
inline SparsityScalar pow(const SparsityScalar& a, double p) {
  return p == 1.0 || p == 0.0 ? (p == 0.0 ? SparsityScalar(1.0) : a)
                              : Nonlinear(a, std::pow(a.v, p));
}
inline SparsityScalar pow(const SparsityScalar& a, const SparsityScalar& b) {
  return Nonlinear(a, b, std::pow(a.v, b.v));
}
inline SparsityScalar atan2(const SparsityScalar& a, const SparsityScalar& b) {
  return Nonlinear(a, b, std::atan2(a.v, b.v));
}

// ---------------------------------------------------------------------------
// HessianScalar<N, M>
// ---------------------------------------------------------------------------

template <int N, int M>
struct HessianScalar {
  static_assert(N >= 1 && M >= 0 && M <= N, "HessianScalar: need 0 <= M <= N, N >= 1");
  static constexpr int kPacked = M * (M + 1) / 2;  // lower triangle, row-major: (i, j<=i)
  static constexpr int kH = kPacked > 0 ? kPacked : 1;  // storage (no zero-size arrays)
  /// Packed size of the Hessian rows below `n` (rows >= M are not stored).
  static constexpr int Packed(int n) { return M == 0 ? 0 : n < M ? n * (n + 1) / 2 : kPacked; }
  /// Hessian rows in use for active prefix n.
  static constexpr int Rows(int n) { return M == 0 ? 0 : n < M ? n : M; }

  double v;
  /// Active prefix: g[i] = 0 for i >= n and the packed Hessian is zero from
  /// Packed(n) on (invariants every operation keeps). The Hessian part of a
  /// value that depends on the first few inputs only then costs O(n^2) per
  /// operation instead of O(M^2) (the gradient is always updated in full:
  /// fixed-length loops vectorise better than the saving).
  int n;
  std::array<double, N> g;
  std::array<double, kH> h;

  HessianScalar() : v(0.0), n(0) {
    g.fill(0.0);
    h.fill(0.0);
  }
  HessianScalar(double value) : v(value), n(0) {  // NOLINT: constants convert implicitly
    g.fill(0.0);
    h.fill(0.0);
  }
  struct Uninitialized {};
  /// Leaves everything unset (results call Finish after writing the prefix).
  explicit HessianScalar(Uninitialized) : n(0) {}
  static constexpr int Index(int i, int j) { return i * (i + 1) / 2 + j; }  // j <= i
  /// Independent variable number `index` (0 <= index < N) with value `value`.
  static HessianScalar Variable(double value, int index) {
    HessianScalar s{Uninitialized()};
    s.SetVariable(value, index);
    return s;
  }
  /// Makes this independent variable number `index`, in place (seed an
  /// Eigen vector's entries this way rather than by assigning Variable: a
  /// seeded temporary copied in stalls on store forwarding).
  void SetVariable(double value, int index) {
    v = value;
    g.fill(0.0);
    h.fill(0.0);
    g[index] = 1.0;
    n = index + 1;
  }
  /// Zeroes the entries past the active prefix (restores the invariant).
  void Finish() {
    if constexpr (M > 0)
        for (int i = Packed(n); i < kPacked; ++i) h[i] = 0.0;
  }

  HessianScalar& operator+=(const HessianScalar& b) {
    v += b.v;
    if constexpr (M > 0) n = n > b.n ? n : b.n;
    for (int i = 0; i < N; ++i) g[i] += b.g[i];
    const int p = Packed(n);
    for (int i = 0; i < p; ++i) h[i] += b.h[i];
    return *this;
  }
  HessianScalar& operator-=(const HessianScalar& b) {
    v -= b.v;
    if constexpr (M > 0) n = n > b.n ? n : b.n;
    for (int i = 0; i < N; ++i) g[i] -= b.g[i];
    const int p = Packed(n);
    for (int i = 0; i < p; ++i) h[i] -= b.h[i];
    return *this;
  }
  HessianScalar& operator*=(double c) {
    v *= c;
    for (int i = 0; i < N; ++i) g[i] *= c;
    const int p = Packed(n);
    for (int i = 0; i < p; ++i) h[i] *= c;
    return *this;
  }
  HessianScalar& operator+=(double c) {
    v += c;
    return *this;
  }
  HessianScalar& operator-=(double c) {
    v -= c;
    return *this;
  }
  HessianScalar& operator*=(const HessianScalar& b);
  HessianScalar& operator/=(const HessianScalar& b);
  HessianScalar& operator/=(double c) { return *this = *this / c; }
};

/// r = d1 * a + d2 * g_a g_a'  with value `value`: the chain rule for a
/// unary function with first and second derivatives d1, d2 at a.v.
template <int N, int M>
inline HessianScalar<N, M> Chain(const HessianScalar<N, M>& a, double value, double d1, double d2) {
  using S = HessianScalar<N, M>;
  S r{typename S::Uninitialized()};
  r.v = value;
  if constexpr (M > 0) r.n = a.n;
  for (int i = 0; i < N; ++i) r.g[i] = d1 * a.g[i];
  const int rows = S::Rows(r.n);
  for (int i = 0; i < rows; ++i) {
    const double gi = d2 * a.g[i];
    const int row = S::Index(i, 0);
    for (int j = 0; j <= i; ++j) r.h[row + j] = d1 * a.h[row + j] + gi * a.g[j];
  }
  r.Finish();
  return r;
}

template <int N, int M>
inline HessianScalar<N, M> operator+(const HessianScalar<N, M>& a) {
  return a;
}
template <int N, int M>
inline HessianScalar<N, M> operator-(const HessianScalar<N, M>& a) {
  using S = HessianScalar<N, M>;
  S r{typename S::Uninitialized()};
  r.v = -a.v;
  if constexpr (M > 0) r.n = a.n;
  for (int i = 0; i < N; ++i) r.g[i] = -a.g[i];
  const int p = S::Packed(r.n);
  for (int i = 0; i < p; ++i) r.h[i] = -a.h[i];
  r.Finish();
  return r;
}
template <int N, int M>
inline HessianScalar<N, M> operator+(HessianScalar<N, M> a, const HessianScalar<N, M>& b) {
  return a += b;
}
template <int N, int M>
inline HessianScalar<N, M> operator-(HessianScalar<N, M> a, const HessianScalar<N, M>& b) {
  return a -= b;
}
template <int N, int M>
inline HessianScalar<N, M> operator*(const HessianScalar<N, M>& a, const HessianScalar<N, M>& b) {
  using S = HessianScalar<N, M>;
  S r{typename S::Uninitialized()};
  r.v = a.v * b.v;
  if constexpr (M > 0) r.n = a.n > b.n ? a.n : b.n;
  for (int i = 0; i < N; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
  const int rows = S::Rows(r.n);
  for (int i = 0; i < rows; ++i) {
    const double ai = a.g[i], bi = b.g[i];
    const int row = S::Index(i, 0);
    for (int j = 0; j <= i; ++j)
      r.h[row + j] = a.v * b.h[row + j] + b.v * a.h[row + j] + ai * b.g[j] + bi * a.g[j];
  }
  r.Finish();
  return r;
}
// q = a / b from a = q b: g_q = (g_a - q g_b) / b,
// H_q = (H_a - q H_b - g_q g_b' - g_b g_q') / b. The value is a.v / b.v
// exactly (as in plain double arithmetic).
template <int N, int M>
inline HessianScalar<N, M> operator/(const HessianScalar<N, M>& a, const HessianScalar<N, M>& b) {
  using S = HessianScalar<N, M>;
  S r{typename S::Uninitialized()};
  r.v = a.v / b.v;
  if constexpr (M > 0) r.n = a.n > b.n ? a.n : b.n;
  const double inv = 1.0 / b.v, q = r.v, db = -q * inv;
  // The tape's form (tape_ad.h) rounds identically, so that Linearize and
  // WeightedHessian return bitwise the same Jacobian.
  for (int i = 0; i < N; ++i) r.g[i] = inv * a.g[i] + db * b.g[i];
  const int rows = S::Rows(r.n);
  for (int i = 0; i < rows; ++i) {
    const double qi = r.g[i], bi = b.g[i];
    const int row = S::Index(i, 0);
    for (int j = 0; j <= i; ++j)
      r.h[row + j] = (a.h[row + j] - q * b.h[row + j] - qi * b.g[j] - bi * r.g[j]) * inv;
  }
  r.Finish();
  return r;
}
template <int N, int M>
inline HessianScalar<N, M>& HessianScalar<N, M>::operator*=(const HessianScalar<N, M>& b) {
  return *this = *this * b;
}
template <int N, int M>
inline HessianScalar<N, M>& HessianScalar<N, M>::operator/=(const HessianScalar<N, M>& b) {
  return *this = *this / b;
}

// Mixed with double constants.
template <int N, int M>
inline HessianScalar<N, M> operator+(HessianScalar<N, M> a, double c) {
  return a += c;
}
template <int N, int M>
inline HessianScalar<N, M> operator+(double c, HessianScalar<N, M> a) {
  return a += c;
}
template <int N, int M>
inline HessianScalar<N, M> operator-(HessianScalar<N, M> a, double c) {
  return a -= c;
}
template <int N, int M>
inline HessianScalar<N, M> operator-(double c, const HessianScalar<N, M>& a) {
  HessianScalar<N, M> r = -a;
  r.v += c;
  return r;
}
template <int N, int M>
inline HessianScalar<N, M> operator*(HessianScalar<N, M> a, double c) {
  return a *= c;
}
template <int N, int M>
inline HessianScalar<N, M> operator*(double c, HessianScalar<N, M> a) {
  return a *= c;
}
template <int N, int M>
inline HessianScalar<N, M> operator/(const HessianScalar<N, M>& a, double c) {
  using S = HessianScalar<N, M>;
  S r{typename S::Uninitialized()};
  r.v = a.v / c;  // exactly the double quotient
  if constexpr (M > 0) r.n = a.n;
  const double inv = 1.0 / c;
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] * inv;
  const int p = S::Packed(r.n);
  for (int i = 0; i < p; ++i) r.h[i] = a.h[i] * inv;
  r.Finish();
  return r;
}
template <int N, int M>
inline HessianScalar<N, M> operator/(double c, const HessianScalar<N, M>& a) {
  const double inv = 1.0 / a.v, v = c / a.v;
  return Chain(a, v, -v * inv, 2.0 * v * inv * inv);
}

#define NMPC_AD_HESSIAN_COMPARE(op)                                                        \
  template <int N, int M>                                                                  \
  inline bool operator op(const HessianScalar<N, M>& a, const HessianScalar<N, M>& b) {    \
    return a.v op b.v;                                                                     \
  }                                                                                        \
  template <int N, int M>                                                                  \
  inline bool operator op(const HessianScalar<N, M>& a, double b) {                        \
    return a.v op b;                                                                       \
  }                                                                                        \
  template <int N, int M>                                                                  \
  inline bool operator op(double a, const HessianScalar<N, M>& b) {                        \
    return a op b.v;                                                                       \
  }
NMPC_AD_HESSIAN_COMPARE(<)
NMPC_AD_HESSIAN_COMPARE(>)
NMPC_AD_HESSIAN_COMPARE(<=)
NMPC_AD_HESSIAN_COMPARE(>=)
NMPC_AD_HESSIAN_COMPARE(==)
NMPC_AD_HESSIAN_COMPARE(!=)
#undef NMPC_AD_HESSIAN_COMPARE

template <int N, int M>
inline HessianScalar<N, M> sin(const HessianScalar<N, M>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return Chain(a, s, c, -s);
}
template <int N, int M>
inline HessianScalar<N, M> cos(const HessianScalar<N, M>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return Chain(a, c, -s, -c);
}
template <int N, int M>
inline HessianScalar<N, M> tan(const HessianScalar<N, M>& a) {
  const double t = std::tan(a.v), d1 = 1.0 + t * t;
  return Chain(a, t, d1, 2.0 * t * d1);
}
template <int N, int M>
inline HessianScalar<N, M> asin(const HessianScalar<N, M>& a) {
  const double q = 1.0 / (1.0 - a.v * a.v), d1 = std::sqrt(q);
  return Chain(a, std::asin(a.v), d1, a.v * q * d1);
}
template <int N, int M>
inline HessianScalar<N, M> acos(const HessianScalar<N, M>& a) {
  const double q = 1.0 / (1.0 - a.v * a.v), d1 = std::sqrt(q);
  return Chain(a, std::acos(a.v), -d1, -a.v * q * d1);
}
template <int N, int M>
inline HessianScalar<N, M> atan(const HessianScalar<N, M>& a) {
  const double d1 = 1.0 / (1.0 + a.v * a.v);
  return Chain(a, std::atan(a.v), d1, -2.0 * a.v * d1 * d1);
}
template <int N, int M>
inline HessianScalar<N, M> sinh(const HessianScalar<N, M>& a) {
  const double s = std::sinh(a.v);
  return Chain(a, s, std::cosh(a.v), s);
}
template <int N, int M>
inline HessianScalar<N, M> cosh(const HessianScalar<N, M>& a) {
  const double c = std::cosh(a.v);
  return Chain(a, c, std::sinh(a.v), c);
}
template <int N, int M>
inline HessianScalar<N, M> tanh(const HessianScalar<N, M>& a) {
  const double t = std::tanh(a.v), d1 = 1.0 - t * t;
  return Chain(a, t, d1, -2.0 * t * d1);
}
template <int N, int M>
inline HessianScalar<N, M> exp(const HessianScalar<N, M>& a) {
  const double e = std::exp(a.v);
  return Chain(a, e, e, e);
}
template <int N, int M>
inline HessianScalar<N, M> log(const HessianScalar<N, M>& a) {
  const double inv = 1.0 / a.v;
  return Chain(a, std::log(a.v), inv, -inv * inv);
}
template <int N, int M>
inline HessianScalar<N, M> sqrt(const HessianScalar<N, M>& a) {
  const double s = std::sqrt(a.v), d1 = 0.5 / s;
  return Chain(a, s, d1, -0.5 * d1 / a.v);
}
template <int N, int M>
inline HessianScalar<N, M> abs(const HessianScalar<N, M>& a) {
  return a.v < 0.0 ? -a : a;
}
template <int N, int M>
inline HessianScalar<N, M> pow(const HessianScalar<N, M>& a, double p) {
  if (p == 0.0) return HessianScalar<N, M>(1.0);
  if (p == 1.0) return a;
  if (p == 2.0) return a * a;
  const double y = std::pow(a.v, p - 2.0);
  return Chain(a, std::pow(a.v, p), p * y * a.v, p * (p - 1.0) * y);
}
template <int N, int M>
inline HessianScalar<N, M> pow(const HessianScalar<N, M>& a, const HessianScalar<N, M>& b) {
  return exp(b * log(a));
}
template <int N, int M>
inline HessianScalar<N, M> atan2(const HessianScalar<N, M>& y, const HessianScalar<N, M>& x) {
  // atan2(y, x) = atan(y / x) up to a piecewise constant; derivatives agree.
  HessianScalar<N, M> r = atan(y / x);
  r.v = std::atan2(y.v, x.v);
  return r;
}

}  // namespace ad
}  // namespace nmpc

namespace Eigen {
template <>
struct NumTraits<nmpc::ad::SparsityScalar> : NumTraits<double> {
  using Real = nmpc::ad::SparsityScalar;
  using NonInteger = nmpc::ad::SparsityScalar;
  using Nested = nmpc::ad::SparsityScalar;
  using Literal = double;
  enum { IsComplex = 0, RequireInitialization = 1, ReadCost = 1, AddCost = 1, MulCost = 1 };
};
template <int N, int M>
struct NumTraits<nmpc::ad::HessianScalar<N, M>> : NumTraits<double> {
  using Real = nmpc::ad::HessianScalar<N, M>;
  using NonInteger = nmpc::ad::HessianScalar<N, M>;
  using Nested = nmpc::ad::HessianScalar<N, M>;
  using Literal = double;
  enum {
    IsComplex = 0,
    RequireInitialization = 1,
    ReadCost = N + M * (M + 1) / 2,
    AddCost = N + M * (M + 1) / 2,
    MulCost = 3 * (N + M * (M + 1))
  };
};
}  // namespace Eigen
