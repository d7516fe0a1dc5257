#include "nmpc_sim/runner/sampled_loop_setup.h"

#include <cmath>
#include <limits>

#include "nmpc_sim/runner/run_summary.h"
#include "nmpc_sim/scenario/loop_validate.h"

namespace nmpc {

SampledLoopOptions MakeSampledLoopOptions(const Scenario& scenario, const Plant& model,
                                          const Eigen::VectorXd& x0,
                                          const SimulatorOptions& sim_options,
                                          double sample_period) {
  const int nx = model.num_states(), nu = model.num_controls();
  SampledLoopOptions o;
  o.t0 = sim_options.t0;
  o.t_end = sim_options.t_end;
  o.output_dt = sim_options.output_dt;
  o.measured = MeasuredStateIndices(scenario, model.state_names());
  const int nm = static_cast<int>(o.measured.size());
  o.noise_std = scenario.measurement ? scenario.measurement->noise_std.Resolve(nm, 0.0)
                                     : Eigen::VectorXd::Zero(nm);
  o.measurement_every =
      scenario.measurement ? MeasurementEvery(scenario.measurement->rate, sample_period) : 1;
  o.seed = static_cast<std::uint64_t>(scenario.simulation.seed);
  const EstimatorSpec e = scenario.estimator ? *scenario.estimator : EstimatorSpec();
  o.ekf = UsesEkf(scenario, model.state_names());
  if (o.ekf) {
    o.process_std = e.process_std.Resolve(nx, 0.0);
    o.P0_std = e.P0_std.Resolve(nx, 0.0);
    o.x0_estimate = e.x0.is_set ? e.x0.Resolve(nx, 0.0) : x0;
  }
  o.rk4_steps = e.rk4_steps;
  if (scenario.controller) {
    o.delay = scenario.controller->delay;
    o.u_rate_max = scenario.controller->u_rate_max.Resolve(nu, INFINITY);
  }
  return o;
}

std::unique_ptr<Controller> WrapInSampledLoop(const Scenario& scenario, const Plant& model,
                                              const Eigen::VectorXd& x0,
                                              const SimulatorOptions& sim_options,
                                              std::unique_ptr<Controller> controller) {
  if (!SampledLoopRequested(scenario)) return controller;
  const double dt = controller->sample_period();
  SampledLoopOptions options = MakeSampledLoopOptions(scenario, model, x0, sim_options, dt);
  return std::make_unique<SampledLoop>(std::move(controller), model, std::move(options));
}

namespace {

// The loop sample of each result row: the latest sample at or before it
// (-1 before the first).
std::vector<int> SampleOfRow(const SampledLoop& loop, const SimulationResult& result) {
  std::vector<int> of(result.times.size(), -1);
  int k = -1;
  const int count = static_cast<int>(loop.samples().size());
  for (size_t i = 0; i < result.times.size(); ++i) {
    if (i < result.is_sample.size() && result.is_sample[i] && k + 1 < count) ++k;
    of[i] = k;
  }
  return of;
}

}  // namespace

ExtraColumns SampledLoopColumns(const SampledLoop& loop, const Plant& plant,
                                const SimulationResult& result, bool with_meas) {
  ExtraColumns columns;
  const SampledLoopOptions& o = loop.options();
  const int nm = static_cast<int>(o.measured.size());
  const int nx = plant.num_states();
  if (with_meas)
    for (int i : o.measured) columns.names.push_back("meas_" + plant.state_names()[i]);
  if (o.ekf)
    for (const auto& n : plant.state_names()) columns.names.push_back("est_" + n);
  const Eigen::Index rows = static_cast<Eigen::Index>(result.times.size());
  columns.values.setConstant(rows, static_cast<Eigen::Index>(columns.names.size()),
                             std::numeric_limits<double>::quiet_NaN());
  const std::vector<int> of = SampleOfRow(loop, result);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const int k = of[r];
    if (k < 0) continue;
    const LoopSample& s = loop.samples()[k];
    const bool at_sample = r < static_cast<Eigen::Index>(result.is_sample.size()) &&
                           result.is_sample[r] && (r == 0 || of[r - 1] != k);
    int c = 0;
    if (with_meas) {
      if (at_sample && s.measured)
        for (int j = 0; j < nm; ++j) columns.values(r, c + j) = s.y(j);
      c += nm;
    }
    if (o.ekf)
      for (int j = 0; j < nx; ++j) columns.values(r, c + j) = s.estimate(j);
  }
  return columns;
}

nlohmann::ordered_json SampledLoopSummary(const SampledLoop& loop, const Plant& plant,
                                          const SimulationResult& result) {
  const SampledLoopOptions& o = loop.options();
  const auto& names = plant.state_names();
  nlohmann::ordered_json j;
  nlohmann::ordered_json measured = nlohmann::ordered_json::array();
  nlohmann::ordered_json noise = nlohmann::ordered_json::object();
  for (size_t m = 0; m < o.measured.size(); ++m) {
    measured.push_back(names[o.measured[m]]);
    noise[names[o.measured[m]]] = o.noise_std(static_cast<Eigen::Index>(m));
  }
  j["measured_states"] = measured;
  j["noise_std"] = noise;
  j["measurement_period_s"] = o.measurement_every * loop.sample_period();
  int measurements = 0;
  for (const LoopSample& s : loop.samples()) measurements += s.measured ? 1 : 0;
  j["measurements"] = measurements;
  j["seed"] = o.seed;
  j["estimator"] = o.ekf ? "ekf" : "none";
  if (o.ekf) {
    // RMS of estimate - truth over the sample rows.
    const std::vector<int> of = SampleOfRow(loop, result);
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(plant.num_states());
    int count = 0;
    for (size_t r = 0; r < result.times.size(); ++r) {
      const int k = of[r];
      const bool at_sample = k >= 0 && r < result.is_sample.size() && result.is_sample[r] &&
                             (r == 0 || of[r - 1] != k);
      if (!at_sample) continue;
      sum += (loop.samples()[k].estimate - result.states[r]).array().square().matrix();
      ++count;
    }
    nlohmann::ordered_json rms = nlohmann::ordered_json::object();
    for (int i = 0; i < plant.num_states(); ++i)
      rms[names[i]] = count ? std::sqrt(sum(i) / count) : 0.0;
    j["estimate_error_rms"] = rms;
    nlohmann::ordered_json units = nlohmann::ordered_json::object();
    for (int i = 0; i < plant.num_states(); ++i) units[names[i]] = plant.state_units()[i];
    j["estimate_error_rms_units"] = units;
  }
  j["delay_samples"] = o.delay;
  if (o.u_rate_max.size() && o.u_rate_max.array().isFinite().any()) {
    nlohmann::ordered_json rate = nlohmann::ordered_json::object();
    nlohmann::ordered_json per = nlohmann::ordered_json::object();
    const auto& controls = plant.control_names();
    std::vector<int> limited(controls.size(), 0);
    int limited_samples = 0;
    double first = std::numeric_limits<double>::quiet_NaN();
    for (const LoopSample& s : loop.samples()) {
      if (s.rate_limited && limited_samples++ == 0) first = s.t;
      for (size_t i = 0; i < s.rate_limited_controls.size() && i < limited.size(); ++i)
        limited[i] += s.rate_limited_controls[i] ? 1 : 0;
    }
    for (size_t i = 0; i < controls.size(); ++i) {
      const double r = o.u_rate_max(static_cast<Eigen::Index>(i));
      rate[controls[i]] = std::isfinite(r) ? nlohmann::ordered_json(r) : nlohmann::ordered_json();
      per[controls[i]] = limited[i];
    }
    nlohmann::ordered_json limit;
    limit["u_rate_max"] = rate;
    limit["samples"] = loop.samples().size();
    limit["limited_samples"] = limited_samples;
    limit["first_limited_t"] =
        std::isnan(first) ? nlohmann::ordered_json() : nlohmann::ordered_json(first);
    limit["limited_per_control"] = per;
    j["rate_limit"] = limit;
  }
  return j;
}

}  // namespace nmpc
