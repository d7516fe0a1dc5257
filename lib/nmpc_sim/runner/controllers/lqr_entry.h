#pragma once
// controller.type lqr: an infinite-horizon LQR about an equilibrium,
// continuous (CARE) or sampled (DARE) (controllers/lqr_controller.h).

#include <string>

#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

struct LqrSpec {
  std::string mode = "continuous";  ///< continuous | discrete
  double dt = 0.1;                  ///< s, discrete only
  VectorSpec x_eq, u_eq;            ///< equilibrium (default 0)
  MatrixSpec Q, R;
  VectorSpec u_lower, u_upper;  ///< the law is clipped to these (default none)
};

ControllerRegistration LqrControllerEntry();

}  // namespace nmpc
