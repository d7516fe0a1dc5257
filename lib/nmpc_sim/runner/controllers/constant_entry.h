#pragma once
// controller.type constant: u(t) = u, whatever the state (controllers/constant_controller.h).

#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

struct ConstantControllerSpec {
  VectorSpec u;  ///< required
};

ControllerRegistration ConstantControllerEntry();

}  // namespace nmpc
