#pragma once
// The one table of elementary functions for the expression compiler: for
// each function its value, first and second derivative (for the binary ones
// the partials d/da, d/db, d2/da2, d2/da db, d2/db2), with the behaviour at
// the edges of the domain defined here and nowhere else.
//
// Conventions (every one is tested in tests/unit/test_expr_elementary.cc):
//  * Outside the domain the value is NaN (asin(2), log(-1), sqrt(-1)); where
//    a derivative is infinite or undefined it is returned as +-Inf or NaN, never
//    replaced by a finite number, so that a caller can report it:
//    sqrt(0): d = +Inf; log(0): -Inf, d = +Inf; asin/acos at +-1: d = +-Inf.
//  * atan2(y, x) (arguments in that order) is differentiated as the angle,
//    d atan2 = (x dy - y dx) / (x^2 + y^2), finite on both axes except the
//    origin; never as atan(y / x). At (0, 0) every partial is NaN (0 / 0).
//  * hypot(a, b) = sqrt(a^2 + b^2): at (0, 0) the partials are NaN (0 / 0).
//  * PowConst(x, c), x^c with c a constant: c = 0 gives d = dd = 0 (the
//    compiler folds x^0 to 1), c = 1 gives dd = 0, so x^2 at 0 has d = 0 and
//    dd = 2 exactly; for any other c the textbook formulas c x^(c-1),
//    c (c-1) x^(c-2), which at x = 0 are 0 or +-Inf and for x < 0 with a
//    non-integer c are NaN (std::pow's domain).
//  * pow(a, b) with a non-constant exponent b: d/db = a^b ln a needs a > 0;
//    for a <= 0 the b-partials are NaN (reported), the a-partials as above.
//  * Switches take a one-sided convention: the derivative is that of the
//    branch the comparison selects. abs(x) = x >= 0 ? x : -x, so d abs(0) = +1;
//    min(a, b) = a <= b ? a : b and max(a, b) = a >= b ? a : b, so at a tie
//    the derivative is that of the first argument; if(c, a, b) that of the
//    branch c selects. Their second derivatives are 0 (piecewise linear);
//    structurally (sparsity) both branches always count.
//
// The formulas are the standard calculus ones (e.g. Abramowitz & Stegun,
// Handbook of Mathematical Functions, ch. 4; Griewank & Walther, Evaluating
// Derivatives, 2nd ed., SIAM 2008, table 2.3 for the elementary list).

#include <cmath>
#include <string_view>

namespace nmpc {
namespace expr {

/// Value and the first and second derivative of a function of one variable.
struct Unary {
  double v, d, dd;
};
/// Value and partials of a function of two variables f(a, b).
struct Binary {
  double v, da, db, daa, dab, dbb;
};

// --- functions of one variable ---------------------------------------------

inline Unary SinD(double x) {
  const double s = std::sin(x), c = std::cos(x);
  return {s, c, -s};
}
inline Unary CosD(double x) {
  const double s = std::sin(x), c = std::cos(x);
  return {c, -s, -c};
}
inline Unary TanD(double x) {
  const double t = std::tan(x), d = 1.0 + t * t;
  return {t, d, 2.0 * t * d};
}
inline Unary AsinD(double x) {
  const double r = 1.0 - x * x, d = 1.0 / std::sqrt(r);
  return {std::asin(x), d, x * d / r};
}
inline Unary AcosD(double x) {
  const double r = 1.0 - x * x, d = 1.0 / std::sqrt(r);
  return {std::acos(x), -d, -x * d / r};
}
inline Unary AtanD(double x) {
  const double r = 1.0 / (1.0 + x * x);
  return {std::atan(x), r, -2.0 * x * r * r};
}
inline Unary SinhD(double x) {
  const double s = std::sinh(x), c = std::cosh(x);
  return {s, c, s};
}
inline Unary CoshD(double x) {
  const double s = std::sinh(x), c = std::cosh(x);
  return {c, s, c};
}
inline Unary TanhD(double x) {
  const double t = std::tanh(x), d = 1.0 - t * t;
  return {t, d, -2.0 * t * d};
}
inline Unary ExpD(double x) {
  const double e = std::exp(x);
  return {e, e, e};
}
inline Unary LogD(double x) {
  const double r = 1.0 / x;
  return {std::log(x), r, -r * r};
}
inline Unary SqrtD(double x) {
  const double s = std::sqrt(x), d = 0.5 / s;  // sqrt(0): d = +Inf, dd = -Inf
  return {s, d, -0.5 * d / x};
}
inline Unary AbsD(double x) { return {std::abs(x), x >= 0.0 ? 1.0 : -1.0, 0.0}; }

/// x^c for a constant c (the `^` operator and pow() with a constant exponent).
inline double PowConstValue(double x, double c) {
  if (c == 2.0) return x * x;
  if (c == -1.0) return 1.0 / x;
  return std::pow(x, c);
}
inline Unary PowConstD(double x, double c) {
  if (c == 2.0) return {x * x, 2.0 * x, 2.0};
  if (c == 0.0) return {1.0, 0.0, 0.0};
  const double d = c * std::pow(x, c - 1.0);
  const double dd = c == 1.0 ? 0.0 : c * (c - 1.0) * std::pow(x, c - 2.0);
  return {PowConstValue(x, c), d, dd};
}

// --- functions of two variables ------------------------------------------------

inline Binary DivideD(double a, double b) {
  const double r = 1.0 / b, q = a / b;
  return {q, r, -q * r, 0.0, -r * r, 2.0 * q * r * r};
}
inline Binary Atan2D(double y, double x) {
  const double r2 = x * x + y * y, i = 1.0 / r2, i2 = i * i;
  return {std::atan2(y, x),     x * i,           -y * i, -2.0 * x * y * i2,
          (y * y - x * x) * i2, 2.0 * x * y * i2};
}
inline Binary PowD(double a, double b) {
  const double v = std::pow(a, b), l = std::log(a);  // l is NaN for a < 0, -Inf at 0
  const double pa = std::pow(a, b - 1.0);
  const double lb = a > 0.0 ? l : NAN;
  return {v,          b * pa, v * lb, b * (b - 1.0) * std::pow(a, b - 2.0), pa * (1.0 + b * lb),
          v * lb * lb};
}
inline Binary HypotD(double a, double b) {
  const double r = std::hypot(a, b), i = 1.0 / r, i3 = i * i * i;
  return {r, a * i, b * i, b * b * i3, -a * b * i3, a * a * i3};
}
inline Binary MinD(double a, double b) {
  return a <= b ? Binary{a, 1.0, 0.0, 0.0, 0.0, 0.0} : Binary{b, 0.0, 1.0, 0.0, 0.0, 0.0};
}
inline Binary MaxD(double a, double b) {
  return a >= b ? Binary{a, 1.0, 0.0, 0.0, 0.0, 0.0} : Binary{b, 0.0, 1.0, 0.0, 0.0, 0.0};
}

// --- the table -------------------------------------------------------------------

/// The functions an expression can call (`if` is the conditional, separate).
enum class Function : unsigned char {
  kSin,
  kCos,
  kTan,
  kAsin,
  kAcos,
  kAtan,
  kSinh,
  kCosh,
  kTanh,
  kExp,
  kLog,
  kSqrt,
  kAbs,
  kAtan2,
  kPow,
  kHypot,
  kMin,
  kMax,
};
constexpr int kNumFunctions = 18;

struct FunctionInfo {
  Function function;
  const char* name;
  int arity;  ///< 1 or 2
  Unary (*unary)(double);
  Binary (*binary)(double, double);
  /// Piecewise linear (abs, min, max): second derivatives 0, the variable
  /// does not become "nonlinear" through it.
  bool piecewise_linear;
};

inline const FunctionInfo* FunctionTable() {
  static const FunctionInfo table[kNumFunctions] = {
      {Function::kSin, "sin", 1, SinD, nullptr, false},
      {Function::kCos, "cos", 1, CosD, nullptr, false},
      {Function::kTan, "tan", 1, TanD, nullptr, false},
      {Function::kAsin, "asin", 1, AsinD, nullptr, false},
      {Function::kAcos, "acos", 1, AcosD, nullptr, false},
      {Function::kAtan, "atan", 1, AtanD, nullptr, false},
      {Function::kSinh, "sinh", 1, SinhD, nullptr, false},
      {Function::kCosh, "cosh", 1, CoshD, nullptr, false},
      {Function::kTanh, "tanh", 1, TanhD, nullptr, false},
      {Function::kExp, "exp", 1, ExpD, nullptr, false},
      {Function::kLog, "log", 1, LogD, nullptr, false},
      {Function::kSqrt, "sqrt", 1, SqrtD, nullptr, false},
      {Function::kAbs, "abs", 1, AbsD, nullptr, true},
      {Function::kAtan2, "atan2", 2, nullptr, Atan2D, false},
      {Function::kPow, "pow", 2, nullptr, PowD, false},
      {Function::kHypot, "hypot", 2, nullptr, HypotD, false},
      {Function::kMin, "min", 2, nullptr, MinD, true},
      {Function::kMax, "max", 2, nullptr, MaxD, true},
  };
  return table;
}

inline const FunctionInfo& Info(Function f) { return FunctionTable()[static_cast<int>(f)]; }

/// The function called `name`, or null.
inline const FunctionInfo* FindFunction(std::string_view name) {
  for (int i = 0; i < kNumFunctions; ++i)
    if (name == FunctionTable()[i].name) return &FunctionTable()[i];
  return nullptr;
}

/// The value alone (bit for bit the `v` of the derivative functions).
inline double UnaryValue(Function f, double x) {
  switch (f) {
    case Function::kSin:
      return std::sin(x);
    case Function::kCos:
      return std::cos(x);
    case Function::kTan:
      return std::tan(x);
    case Function::kAsin:
      return std::asin(x);
    case Function::kAcos:
      return std::acos(x);
    case Function::kAtan:
      return std::atan(x);
    case Function::kSinh:
      return std::sinh(x);
    case Function::kCosh:
      return std::cosh(x);
    case Function::kTanh:
      return std::tanh(x);
    case Function::kExp:
      return std::exp(x);
    case Function::kLog:
      return std::log(x);
    case Function::kSqrt:
      return std::sqrt(x);
    case Function::kAbs:
      return std::abs(x);
    default:
      return NAN;
  }
}
inline double BinaryValue(Function f, double a, double b) {
  switch (f) {
    case Function::kAtan2:
      return std::atan2(a, b);
    case Function::kPow:
      return std::pow(a, b);
    case Function::kHypot:
      return std::hypot(a, b);
    case Function::kMin:
      return a <= b ? a : b;
    case Function::kMax:
      return a >= b ? a : b;
    default:
      return NAN;
  }
}

}  // namespace expr
}  // namespace nmpc
