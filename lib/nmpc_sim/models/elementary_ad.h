#pragma once
// The elementary functions of the AD scalar types, all taken from the one
// table (expr/elementary.h): value, first and second derivatives, and the
// behaviour at the edges of the domain (atan2 on both axes, sqrt and pow at
// 0, the switch conventions of abs/min/max) are defined there and nowhere
// else, for the expression compiler and for compiled plants alike.
//
// TabulateUnary / TabulateBinary evaluate a table entry on a value type V:
// double, or ad::Lanes<L> (lane by lane). The scalar types (gradient_scalar.h,
// tape_ad.h) build their chain rules on these.

#include "nmpc_sim/expr/elementary.h"
#include "nmpc_sim/models/lanes.h"

namespace nmpc {
namespace ad {

template <typename V>
struct UnaryValues {
  V v, d, dd;
};
template <typename V>
struct BinaryValues {
  V v, da, db, daa, dab, dbb;
};

template <typename F>
inline UnaryValues<double> TabulateUnary(double x, F f) {
  const expr::Unary r = f(x);
  return {r.v, r.d, r.dd};
}
template <int L, typename F>
inline UnaryValues<Lanes<L>> TabulateUnary(const Lanes<L>& x, F f) {
  UnaryValues<Lanes<L>> r;
  for (int l = 0; l < L; ++l) {
    const expr::Unary e = f(x[l]);
    r.v[l] = e.v;
    r.d[l] = e.d;
    r.dd[l] = e.dd;
  }
  return r;
}
template <typename F>
inline BinaryValues<double> TabulateBinary(double a, double b, F f) {
  const expr::Binary r = f(a, b);
  return {r.v, r.da, r.db, r.daa, r.dab, r.dbb};
}
template <int L, typename F>
inline BinaryValues<Lanes<L>> TabulateBinary(const Lanes<L>& a, const Lanes<L>& b, F f) {
  BinaryValues<Lanes<L>> r;
  for (int l = 0; l < L; ++l) {
    const expr::Binary e = f(a[l], b[l]);
    r.v[l] = e.v;
    r.da[l] = e.da;
    r.db[l] = e.db;
    r.daa[l] = e.daa;
    r.dab[l] = e.dab;
    r.dbb[l] = e.dbb;
  }
  return r;
}

/// The unary functions of the table a C++ model may call (by argument-
/// dependent lookup: `using std::sin; sin(x)`), as X(name, table entry).
#define NMPC_AD_UNARY_FUNCTIONS(X) \
  X(sin, SinD)                     \
  X(cos, CosD)                     \
  X(tan, TanD)                     \
  X(asin, AsinD)                   \
  X(acos, AcosD)                   \
  X(atan, AtanD)                   \
  X(sinh, SinhD)                   \
  X(cosh, CoshD)                   \
  X(tanh, TanhD)                   \
  X(exp, ExpD)                     \
  X(log, LogD)                     \
  X(sqrt, SqrtD)
/// The binary ones (pow with a variable exponent is separate).
#define NMPC_AD_BINARY_FUNCTIONS(X) \
  X(atan2, Atan2D)                  \
  X(hypot, HypotD)                  \
  X(min, MinD)                      \
  X(max, MaxD)

}  // namespace ad
}  // namespace nmpc
