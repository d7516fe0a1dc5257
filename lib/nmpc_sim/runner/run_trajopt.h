#pragma once
// nmpc-sim trajopt: one trajectory optimisation over [t0, t0 + tf] (Hermite-
// Simpson by default), then its replays: the plan's controls open loop, and
// the plant under a finite-horizon LQR tracking the plan (spec 3.5 and 4).
// Writes plan.csv, open_loop.csv, stabilized.csv, summary.json and
// scenario.resolved.yaml atomically.
//
// The replays use the plan's own control parameterisation
// (summary.json "control_parameterisation"): direct transcription, direct
// shooting and Hermite-Simpson with control_hold: zero_order hold u_k over
// [t_k, t_k+1); Hermite-Simpson interpolates linearly. The open-loop replay
// integrates the continuous plant with the adaptive integrator, so it
// differs from the plan by the plan's discretisation error only (RK4 with nh
// substeps, or collocation), until an unstable plant amplifies it. The
// stabilizing LQR tracks the same nominal, clipped to trajopt.u_lower /
// u_upper; its saturated samples are recorded (replays.stabilized.saturation).
// Each replay reports |x(tf) - x_goal| per state ("goal_error") and, for
// plants with positions (x, y[, z]), their distance from the goal in metres
// ("goal_position_error_m").
//
// Status: failed when the plan failed or the stabilized replay did not reach
// its end; degraded when the replay that executes the plan (the stabilized
// one, or the open loop when there is no stabilized replay) leaves the
// trajopt state bounds (the open loop's drift is only reported); else ok.
// Saturation alone is recorded, not a degradation: it degrades the run only
// through its consequence, the state bounds left.

#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

RunReport RunTrajopt(const Scenario& scenario, const RunOptions& options);

}  // namespace nmpc
