#pragma once
// controller.type open_loop: u(t) = the reference's control part
// (controllers/open_loop_controller.h).

#include <string>

#include "nmpc_sim/scenario/controller_registry.h"

namespace nmpc {

struct OpenLoopControllerSpec {
  std::string source = "reference";  ///< where u(t) comes from: reference
};

ControllerRegistration OpenLoopControllerEntry();

}  // namespace nmpc
