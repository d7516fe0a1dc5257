#pragma once
// A run's sampled loop (simulation/sampled_loop.h) from its scenario, and
// what the run reports of it.
//
// The controller is wrapped only when a key asks for it (measurement,
// estimator, controller.delay != 0, controller.u_rate_max;
// scenario/loop_validate.h): with every key at its default the run is the
// ideal loop, byte for byte.
//
// trajectory.csv gains, after the reference columns:
//   meas_<state> for each measured state (with a measurement section): the
//     measurement at the sample rows where one was taken, nan elsewhere;
//   est_<state> for every state (with the EKF): the filtered estimate x^_k|k
//     at each sample row, held on the rows between samples.
// summary.json gains "sampled_loop": measured states, noise_std, the
// measurement period and count, the estimator, the RMS of estimate - truth
// per state over the sample rows (EKF), the delay, and with u_rate_max the
// rate limit's count (samples, limited_samples, first_limited_t,
// limited_per_control).

#include <memory>

#include <nlohmann/json.hpp>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/io/result_writers.h"
#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/scenario/scenario.h"
#include "nmpc_sim/simulation/sampled_loop.h"
#include "nmpc_sim/simulation/simulator.h"

namespace nmpc {

/// The loop's options for a validated scenario; x0 is the plant's initial
/// state (the EKF's default initial estimate).
SampledLoopOptions MakeSampledLoopOptions(const Scenario& scenario, const Plant& model,
                                          const Eigen::VectorXd& x0,
                                          const SimulatorOptions& sim_options,
                                          double sample_period);

/// `controller` wrapped in a SampledLoop when the scenario asks for one;
/// otherwise returned unchanged. `model` must outlive the result.
std::unique_ptr<Controller> WrapInSampledLoop(const Scenario& scenario, const Plant& model,
                                              const Eigen::VectorXd& x0,
                                              const SimulatorOptions& sim_options,
                                              std::unique_ptr<Controller> controller);

/// The meas_/est_ columns for the result's rows (empty names: none);
/// meas_ only `with_measurements` (the scenario has a measurement section).
ExtraColumns SampledLoopColumns(const SampledLoop& loop, const Plant& plant,
                                const SimulationResult& result, bool with_measurements);

/// summary.json's "sampled_loop" object.
nlohmann::ordered_json SampledLoopSummary(const SampledLoop& loop, const Plant& plant,
                                          const SimulationResult& result);

}  // namespace nmpc
