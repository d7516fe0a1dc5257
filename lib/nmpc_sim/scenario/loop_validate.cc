#include "nmpc_sim/scenario/loop_validate.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/scenario_validate.h"

namespace nmpc {

bool SampledLoopRequested(const Scenario& s) {
  if (s.measurement || s.estimator) return true;
  return s.controller && (s.controller->delay != 0 || s.controller->u_rate_max.is_set);
}

std::vector<int> MeasuredStateIndices(const Scenario& s, const std::vector<std::string>& names) {
  std::vector<int> indices;
  if (!s.measurement || s.measurement->states.empty()) {
    for (int i = 0; i < static_cast<int>(names.size()); ++i) indices.push_back(i);
    return indices;
  }
  for (const std::string& n : s.measurement->states) {
    const auto it = std::find(names.begin(), names.end(), n);
    if (it != names.end()) indices.push_back(static_cast<int>(it - names.begin()));
  }
  return indices;
}

bool UsesEkf(const Scenario& s, const std::vector<std::string>& names) {
  const std::string type = s.estimator ? s.estimator->type : "auto";
  if (type == "ekf") return true;
  if (type == "none") return false;
  return MeasuredStateIndices(s, names).size() < names.size();
}

double ControllerSamplePeriod(const Scenario& s) {
  return s.controller ? SamplePeriodOf(*s.controller) : 0.0;
}

int MeasurementEvery(double rate, double dt) {
  if (rate == 0) return 1;
  if (!(rate > 0) || !std::isfinite(rate) || !(dt > 0)) return 0;
  const double ratio = 1.0 / (rate * dt);
  const double n = std::round(ratio);
  if (n < 1 || n > 1e9 || std::abs(ratio - n) > 1e-9 * n) return 0;
  return static_cast<int>(n);
}

namespace {

std::string List(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

}  // namespace

void CheckSampledLoopKeys(const Scenario& s, const std::vector<std::string>& names, int nu,
                          int max_substeps, const LoopErrorFn& error) {
  if (!SampledLoopRequested(s)) return;
  const int nx = static_cast<int>(names.size());
  // Where the request is written: the first of the keys that asks for it.
  const std::string asked = s.measurement                              ? "measurement"
                            : s.estimator                              ? "estimator"
                            : s.controller && s.controller->delay != 0 ? "controller.delay"
                                                                       : "controller.u_rate_max";
  const double dt = ControllerSamplePeriod(s);
  if (s.trajopt && !s.controller) {
    error(asked,
          "applies to a run's sampled controller; a trajopt has none (its replays see "
          "the exact state); remove it");
    return;
  }
  const bool sampled_type = s.controller && IsSampled(*s.controller);
  if (sampled_type && !(dt > 0)) return;  // its dt is reported already
  if (s.controller && !(dt > 0)) {
    error(asked, fmt::format("needs a sampled controller ({}); controller.type {} is continuous",
                             SampledControllerTypesText(), QualifiedTypeOf(*s.controller)));
    return;
  }
  if (s.controller) {
    const ControllerSpec& c = *s.controller;
    if (c.delay != 0 && c.delay != 1)
      error("controller.delay", fmt::format("expected 0 or 1 (samples), found {}", c.delay));
    if (c.u_rate_max.is_set) {
      if (c.u_rate_max.values.size() != 1 && c.u_rate_max.values.size() != nu)
        error("controller.u_rate_max",
              fmt::format("expected a scalar or {} numbers (one per control), found {}", nu,
                          c.u_rate_max.values.size()));
      else if (!(c.u_rate_max.values.array() > 0).all())
        error("controller.u_rate_max", fmt::format("expected rates > 0 (.inf = none), found {}",
                                                   c.u_rate_max.values.minCoeff()));
    }
  }
  if (nx == 0) return;

  // measurement
  std::vector<int> measured;
  bool measured_ok = true;
  if (s.measurement) {
    const MeasurementSpec& m = *s.measurement;
    for (size_t i = 0; i < m.states.size(); ++i) {
      const std::string path = fmt::format("measurement.states[{}]", i);
      const auto it = std::find(names.begin(), names.end(), m.states[i]);
      if (it == names.end()) {
        error(path, fmt::format("unknown state '{}'{}; expected one of {}", ShownText(m.states[i]),
                                DidYouMean(m.states[i], names), List(names)));
        measured_ok = false;
        continue;
      }
      if (std::find(m.states.begin(), m.states.begin() + i, m.states[i]) != m.states.begin() + i) {
        error(path, fmt::format("state '{}' is measured twice", m.states[i]));
        measured_ok = false;
      }
    }
  }
  measured = MeasuredStateIndices(s, names);
  const int nm = static_cast<int>(measured.size());
  Eigen::VectorXd noise = Eigen::VectorXd::Zero(nm);
  if (s.measurement) {
    const MeasurementSpec& m = *s.measurement;
    if (m.noise_std.is_set) {
      const Eigen::Index n = m.noise_std.values.size();
      if (n != 1 && measured_ok && n != nm) {
        error("measurement.noise_std",
              fmt::format("expected a scalar or {} numbers (one per measured state), found {}", nm,
                          n));
        measured_ok = false;
      } else if (!m.noise_std.values.allFinite() || !(m.noise_std.values.array() >= 0).all()) {
        error("measurement.noise_std",
              fmt::format("expected finite standard deviations >= 0, found {}",
                          !m.noise_std.values.allFinite()
                              ? "an infinite value"
                              : fmt::format("{}", m.noise_std.values.minCoeff())));
        measured_ok = false;
      } else if (n == 1 || n == nm) {
        noise = m.noise_std.Resolve(nm, 0.0);
      }
    }
    if (!(m.rate >= 0) || !std::isfinite(m.rate)) {
      error("measurement.rate",
            fmt::format("expected a finite rate >= 0 (0 = every sample), found {}", m.rate));
    } else if (m.rate > 0 && dt > 0 && MeasurementEvery(m.rate, dt) == 0) {
      error("measurement.rate",
            fmt::format("expected a rate whose period 1/rate is an integer multiple of the "
                        "controller's sample period {} s (1/rate = {:.6g} s is {:.6g} periods; "
                        "e.g. rate {:.6g} or {:.6g} Hz), found {}",
                        dt, 1.0 / m.rate, 1.0 / (m.rate * dt), 1.0 / dt, 1.0 / (2 * dt), m.rate));
    }
  }

  // estimator (not judged when the measured states or the type could not be
  // read: which states the filter must estimate is then unknown)
  const EstimatorSpec e = s.estimator ? *s.estimator : EstimatorSpec();
  if (!measured_ok || e.type.empty()) return;
  const bool ekf = UsesEkf(s, names);
  if (e.type == "none" && nm < nx) {
    std::vector<std::string> left;
    for (int i = 0; i < nx; ++i)
      if (std::find(measured.begin(), measured.end(), i) == measured.end())
        left.push_back(names[i]);
    error("estimator.type",
          fmt::format("none: the controller needs the whole state, but measurement.states leaves "
                      "out {} (use ekf, or measure every state)",
                      List(left)));
  }
  if (!ekf) {
    for (const auto& [key, v] :
         {std::pair<const char*, const VectorSpec*>{"process_std", &e.process_std},
          {"P0_std", &e.P0_std},
          {"x0", &e.x0}})
      if (v->is_set)
        error(std::string("estimator.") + key,
              "not used: there is no EKF (estimator.type resolves to none: every state is "
              "measured); set estimator.type: ekf, or remove it");
    return;
  }
  if (e.rk4_steps <= 0 || e.rk4_steps > max_substeps)
    error("estimator.rk4_steps",
          fmt::format("expected an integer in [1, {}], found {}", max_substeps, e.rk4_steps));
  auto per_state = [&](const char* key, const VectorSpec& v, bool nonnegative) -> bool {
    const std::string path = std::string("estimator.") + key;
    if (!v.is_set) return true;
    if (v.values.size() != 1 && v.values.size() != nx) {
      error(path, fmt::format("expected a scalar or {} numbers (one per state), found {}", nx,
                              v.values.size()));
      return false;
    }
    if (!v.values.allFinite()) {
      error(path, "expected finite numbers, found an infinite value");
      return false;
    }
    if (nonnegative && !(v.values.array() >= 0).all()) {
      error(path, fmt::format("expected standard deviations >= 0, found {}", v.values.minCoeff()));
      return false;
    }
    return true;
  };
  const std::string why = s.estimator && s.estimator->type == "ekf"
                              ? "estimator.type is ekf"
                              : "the EKF estimates the states measurement.states leaves out";
  bool ok = true;
  if (!e.process_std.is_set) {
    // Located where the filter is asked for: the estimator section, or the
    // measured states that leave a state out.
    error(s.estimator ? "estimator.process_std" : "measurement.states",
          fmt::format("{}the EKF needs estimator.process_std (the model's error per sample, "
                      "scalar or per state; e.g. estimator: {{process_std: 0.01}}) ({})",
                      s.estimator ? "required key is missing: " : "", why));
    ok = false;
  }
  ok = per_state("process_std", e.process_std, true) && ok;
  ok = per_state("P0_std", e.P0_std, true) && ok;
  per_state("x0", e.x0, false);
  if (!ok || !measured_ok) return;
  const Eigen::VectorXd q = e.process_std.Resolve(nx, 0.0), p0 = e.P0_std.Resolve(nx, 0.0);
  for (int j = 0; j < nm; ++j) {
    const int i = measured[j];
    if (noise(j) > 0 || (q(i) > 0 && p0(i) > 0)) continue;
    error("measurement.noise_std",
          fmt::format("state '{}' is measured without noise and the EKF would be certain of it "
                      "(H P H' + R singular): give it noise_std > 0, or both estimator.P0_std "
                      "and estimator.process_std > 0",
                      names[i]));
    break;
  }
}

}  // namespace nmpc
