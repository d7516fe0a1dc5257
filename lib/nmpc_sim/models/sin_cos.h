#pragma once
// SinCos: sin and cos of one argument together, remembering the last
// argument (per thread and value type).
//
// The tape's scalars need both for either function (the value and the
// derivative), and a model usually takes sin and cos of the same angle one
// after the other (cos(phi), sin(phi)); the second call then costs a
// comparison. The argument is compared bit for bit, so the results are
// those of std::sin and std::cos of it (the remembered ones were computed
// from the same bits; the compiler may fuse the pair into sincos, which in
// glibc returns the same bits). Lanes are computed lane by lane. (The
// forward-mode HessianScalar does not use it: there the compiler already
// fuses each function's two calls, and the lookup cost more than the second
// call saved.)

#include <cmath>
#include <cstring>

#include "nmpc_sim/models/lanes.h"

namespace nmpc {
namespace ad {

namespace sin_cos_detail {
inline void Compute(double x, double* s, double* c) {
  *s = std::sin(x);
  *c = std::cos(x);
}
template <int L>
inline void Compute(const Lanes<L>& x, Lanes<L>* s, Lanes<L>* c) {
  for (int l = 0; l < L; ++l) {
    (*s)[l] = std::sin(x[l]);
    (*c)[l] = std::cos(x[l]);
  }
}
}  // namespace sin_cos_detail

/// *s = sin(x), *c = cos(x), for V = double or Lanes<L>.
template <typename V>
inline void SinCos(const V& x, V* s, V* c) {
  struct Last {  // thread storage starts zeroed: valid is false
    V x, s, c;
    bool valid;
  };
  thread_local Last last;
  if (!last.valid || std::memcmp(&last.x, &x, sizeof(V)) != 0) {
    sin_cos_detail::Compute(x, &last.s, &last.c);
    last.x = x;
    last.valid = true;
  }
  *s = last.s;
  *c = last.c;
}

}  // namespace ad
}  // namespace nmpc
