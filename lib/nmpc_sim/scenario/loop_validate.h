#pragma once
// Checks of the keys that make a sampled controller's loop realistic
// (simulation/sampled_loop.h): measurement, estimator, controller.delay,
// controller.u_rate_max. Called by ValidateScenario once the plant's states
// and controls are known.
//
//  - they need a run with a sampled controller (nmpc, lqr mode: discrete);
//  - measurement.states: known, distinct state names (did-you-mean);
//  - measurement.noise_std: a scalar or one per measured state, finite, >= 0;
//  - measurement.rate: >= 0; when > 0, 1/rate an integer multiple n >= 1 of
//    the sample period (to 1e-9 relative);
//  - estimator: type none needs every state measured; the EKF (type ekf, or
//    auto with a state left out) needs process_std; its vectors are scalars
//    or per state, finite, >= 0; every measured state needs noise_std > 0 or
//    both P0_std > 0 and process_std > 0 (else H P H' + R can be singular);
//    EKF keys without the EKF are refused; rk4_steps in [1, kMaxSubsteps];
//  - controller.delay 0 or 1; controller.u_rate_max scalar or per control, > 0.

#include <functional>
#include <string>
#include <vector>

#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

/// True when any of the keys above differs from its default (the run then
/// wraps its controller in a SampledLoop).
bool SampledLoopRequested(const Scenario& scenario);

/// Indices of the measured states (measurement.states; every state when
/// absent or empty); unknown names are skipped.
std::vector<int> MeasuredStateIndices(const Scenario& scenario,
                                      const std::vector<std::string>& state_names);

/// True when the run estimates with the EKF (estimator.type ekf, or auto
/// with a state left unmeasured).
bool UsesEkf(const Scenario& scenario, const std::vector<std::string>& state_names);

/// The controller's sample period (nmpc dt, discrete lqr dt); 0 otherwise.
double ControllerSamplePeriod(const Scenario& scenario);

/// Samples per measurement for measurement.rate (1 when rate is 0); 0 when
/// 1/rate is not an integer multiple >= 1 of the sample period dt.
int MeasurementEvery(double rate, double dt);

using LoopErrorFn = std::function<void(const std::string& path, const std::string& message)>;

void CheckSampledLoopKeys(const Scenario& scenario, const std::vector<std::string>& state_names,
                          int num_controls, int max_substeps, const LoopErrorFn& error);

}  // namespace nmpc
