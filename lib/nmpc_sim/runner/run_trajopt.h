#pragma once
// nmpc-sim trajopt: one trajectory optimisation over [t0, t0 + tf] (Hermite-
// Simpson by default), then its replays: the plan's controls open loop, and
// the plant under a finite-horizon LQR tracking the plan (spec 3.5 and 4).
// Writes plan.csv, open_loop.csv, stabilized.csv, summary.json and
// scenario.resolved.yaml atomically.

#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

RunReport RunTrajopt(const Scenario& scenario, const RunOptions& options);

}  // namespace nmpc
