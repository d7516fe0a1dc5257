#pragma once
// controller.type finite_horizon_lqr: a time-varying LQR tracking the
// reference as its nominal (controllers/finite_horizon_lqr_controller.h).
// Its spec, FiniteHorizonLqrSpec, is in scenario.h: a trajopt's stabilized
// replay (replay.lqr) shares it.

#include "nmpc_sim/scenario/controller_registry.h"

namespace nmpc {

ControllerRegistration FiniteHorizonLqrControllerEntry();

}  // namespace nmpc
