#include "nmpc_sim/runner/controllers/built_in_controllers.h"

#include <mutex>

#include "nmpc_sim/runner/controllers/constant_entry.h"
#include "nmpc_sim/runner/controllers/finite_horizon_lqr_entry.h"
#include "nmpc_sim/runner/controllers/lqr_entry.h"
#include "nmpc_sim/runner/controllers/nmpc_entry.h"
#include "nmpc_sim/runner/controllers/open_loop_entry.h"
#include "nmpc_sim/scenario/controller_registry.h"

namespace nmpc {

void RegisterBuiltInControllers() {
  static std::once_flag once;
  std::call_once(once, [] {
    // The built-in controllers, in documentation order: one line each.
    SetBuiltInControllers({
        ConstantControllerEntry(),
        OpenLoopControllerEntry(),
        NmpcControllerEntry(),
        LqrControllerEntry(),
        FiniteHorizonLqrControllerEntry(),
    });
  });
}

}  // namespace nmpc
