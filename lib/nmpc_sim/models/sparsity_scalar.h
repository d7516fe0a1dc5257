#pragma once
// SparsityScalar: a double that also carries, as bit sets over the input
// variables v (at most 64), the variables it depends on (`dep`) and the
// variables that enter it nonlinearly (`nl`: j is in nl when some second
// derivative d2/dv_j dv_k may be nonzero). Running a model's Rhs on it
// gives, structurally (from the operations, not from values), the
// rows/columns of the Hessian of mu' f that can be nonzero and the sparsity
// of the Jacobian (the rules of Hessian sparsity propagation; Walther,
// "Computing sparse Hessians with automatic differentiation", ACM TOMS
// 34(1), 2008, reduced here to the union over rows).
//
// Branches. A C++ `if` on a value takes one path, so the operations seen
// are those of the probe point's branch only. Every comparison whose
// operands depend on an input is therefore logged (the `log` pointer that
// the probe's variables carry and every result inherits): a model whose
// control flow depends on its inputs is detected, and AdKernels then uses
// the dense structure (every output depends on every input, every input
// nonlinear), which is right for every branch. min/max/abs of the table
// are piecewise linear and branch-free here: both arguments count.

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "nmpc_sim/models/elementary_ad.h"

namespace nmpc {
namespace ad {

/// What a structure probe records besides the outputs' sets.
struct SparsityLog {
  std::uint64_t compared = 0;  ///< inputs that some value-dependent comparison depended on
};

struct SparsityScalar {
  double v = 0.0;
  std::uint64_t dep = 0;       ///< variables this value depends on
  std::uint64_t nl = 0;        ///< variables with possibly nonzero second derivatives
  SparsityLog* log = nullptr;  ///< the probe's log (inherited by results)

  SparsityScalar() = default;
  SparsityScalar(double value) : v(value) {}  // NOLINT: constants convert implicitly
  static SparsityScalar Variable(double value, int index, SparsityLog* log) {
    SparsityScalar s(value);
    s.dep = std::uint64_t{1} << index;
    s.log = log;
    return s;
  }
  SparsityScalar& operator+=(const SparsityScalar& b);
  SparsityScalar& operator-=(const SparsityScalar& b);
  SparsityScalar& operator*=(const SparsityScalar& b);
  SparsityScalar& operator/=(const SparsityScalar& b);
};

inline SparsityScalar Result(const SparsityScalar& a, const SparsityScalar& b, double v,
                             std::uint64_t nl) {
  SparsityScalar r(v);
  r.dep = a.dep | b.dep;
  r.nl = nl;
  r.log = a.log ? a.log : b.log;
  return r;
}
/// An affine (or piecewise-linear) function of a and b.
inline SparsityScalar Linear(const SparsityScalar& a, const SparsityScalar& b, double v) {
  return Result(a, b, v, a.nl | b.nl);
}
/// A nonlinear function of the inputs' values (sin, exp, atan2, ...).
inline SparsityScalar Nonlinear(const SparsityScalar& a, const SparsityScalar& b, double v) {
  return Result(a, b, v, a.dep | b.dep | a.nl | b.nl);
}
inline SparsityScalar Nonlinear(const SparsityScalar& a, double v) {
  return Nonlinear(a, SparsityScalar(), v);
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
  return Result(a, b, a.v * b.v, a.nl | b.nl | (b.dep ? a.dep : 0) | (a.dep ? b.dep : 0));
}
// a / b = a * (1/b) with 1/b nonlinear in b's variables.
inline SparsityScalar operator/(const SparsityScalar& a, const SparsityScalar& b) {
  return Result(a, b, a.v / b.v, a.nl | b.nl | b.dep | (b.dep ? a.dep : 0));
}
inline SparsityScalar& SparsityScalar::operator+=(const SparsityScalar& b) {
  return *this = *this + b;
}
inline SparsityScalar& SparsityScalar::operator-=(const SparsityScalar& b) {
  return *this = *this - b;
}
inline SparsityScalar& SparsityScalar::operator*=(const SparsityScalar& b) {
  return *this = *this * b;
}
inline SparsityScalar& SparsityScalar::operator/=(const SparsityScalar& b) {
  return *this = *this / b;
}

/// Logs a comparison's operands when they depend on an input.
inline bool Compared(const SparsityScalar& a, const SparsityScalar& b, bool answer) {
  SparsityLog* log = a.log ? a.log : b.log;
  if (log && (a.dep | b.dep)) log->compared |= a.dep | b.dep;
  return answer;
}
#define NMPC_AD_SPARSITY_COMPARE(op)                                          \
  inline bool operator op(const SparsityScalar& a, const SparsityScalar& b) { \
    return Compared(a, b, a.v op b.v);                                        \
  }
NMPC_AD_SPARSITY_COMPARE(<)
NMPC_AD_SPARSITY_COMPARE(>)
NMPC_AD_SPARSITY_COMPARE(<=)
NMPC_AD_SPARSITY_COMPARE(>=)
NMPC_AD_SPARSITY_COMPARE(==)
NMPC_AD_SPARSITY_COMPARE(!=)
#undef NMPC_AD_SPARSITY_COMPARE

#define NMPC_AD_SPARSITY_UNARY(name, entry) \
  inline SparsityScalar name(const SparsityScalar& a) { return Nonlinear(a, expr::entry(a.v).v); }
NMPC_AD_UNARY_FUNCTIONS(NMPC_AD_SPARSITY_UNARY)
#undef NMPC_AD_SPARSITY_UNARY
inline SparsityScalar atan2(const SparsityScalar& a, const SparsityScalar& b) {
  return Nonlinear(a, b, std::atan2(a.v, b.v));
}
inline SparsityScalar hypot(const SparsityScalar& a, const SparsityScalar& b) {
  return Nonlinear(a, b, std::hypot(a.v, b.v));
}
// Piecewise linear: no comparison is logged, both arguments count.
inline SparsityScalar min(const SparsityScalar& a, const SparsityScalar& b) {
  return Linear(a, b, expr::MinD(a.v, b.v).v);
}
inline SparsityScalar max(const SparsityScalar& a, const SparsityScalar& b) {
  return Linear(a, b, expr::MaxD(a.v, b.v).v);
}
inline SparsityScalar abs(const SparsityScalar& a) {
  SparsityScalar r = a;
  r.v = std::abs(a.v);
  return r;
}
inline SparsityScalar pow(const SparsityScalar& a, double p) {
  if (p == 0.0) return SparsityScalar(1.0);
  if (p == 1.0) return a;
  return Nonlinear(a, expr::PowConstValue(a.v, p));
}
inline SparsityScalar pow(const SparsityScalar& a, const SparsityScalar& b) {
  return b.dep ? Nonlinear(a, b, std::pow(a.v, b.v)) : pow(a, b.v);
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
}  // namespace Eigen
