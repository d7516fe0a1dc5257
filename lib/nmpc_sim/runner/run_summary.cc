#include "nmpc_sim/runner/run_summary.h"

#include <algorithm>
#include <cmath>
#include <exception>

namespace nmpc {

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

nlohmann::ordered_json SolveStatistics(const std::vector<SolveRecord>& solves) {
  std::vector<double> wall, iterations;
  int failures = 0, fallbacks = 0, iterates_used = 0;
  double total = 0.0, eval_total = 0.0;
  for (const auto& s : solves) {
    wall.push_back(s.solve_wall_s);
    iterations.push_back(s.iterations);
    failures += s.success ? 0 : 1;
    fallbacks += s.fallback_used ? 1 : 0;
    iterates_used += s.used_iterate ? 1 : 0;
    total += s.solve_wall_s;
    eval_total += s.eval_wall_s;
  }
  nlohmann::ordered_json j;
  j["count"] = solves.size();
  j["failures"] = failures;
  j["fallbacks"] = fallbacks;
  j["iterates_used"] = iterates_used;
  double mean_it = 0.0, max_it = 0.0;
  for (double it : iterations) {
    mean_it += it;
    max_it = std::max(max_it, it);
  }
  j["iterations"] = {{"mean", solves.empty() ? 0.0 : mean_it / solves.size()},
                     {"max", static_cast<int>(max_it)}};
  j["solve_wall_s"] = {{"median", solves.empty() ? 0.0 : Quantile(wall, 0.5)},
                       {"p95", solves.empty() ? 0.0 : Quantile(wall, 0.95)},
                       {"max", wall.empty() ? 0.0 : *std::max_element(wall.begin(), wall.end())},
                       {"total", total}};
  j["eval_wall_s"] = {{"total", eval_total}};
  return j;
}

std::map<std::string, double> TrackingRmse(const Plant& plant, const Reference& reference,
                                           const SimulationResult& result) {
  std::map<std::string, double> out;
  if (!reference.has_state() || result.times.empty()) return out;
  bool any_sample = false;
  for (bool s : result.is_sample) any_sample = any_sample || s;
  const int nx = plant.num_states();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(nx), xr;
  int count = 0;
  for (size_t i = 0; i < result.times.size(); ++i) {
    if (any_sample && !result.is_sample[i]) continue;
    try {
      reference.State(result.times[i], &xr);
    } catch (const std::exception&) {
      continue;  // a singular reference at this row (reported by the run)
    }
    sum += (result.states[i] - xr).array().square().matrix();
    ++count;
  }
  if (count == 0) return out;
  const auto& names = plant.state_names();
  for (int i = 0; i < nx; ++i) out[names[i]] = std::sqrt(sum(i) / count);
  const auto& units = plant.state_units();
  double position = 0.0;
  bool has_position = false;
  for (int i = 0; i < nx && i < static_cast<int>(units.size()); ++i)
    if (units[i] == "m") position += sum(i), has_position = true;
  if (has_position) out["position"] = std::sqrt(position / count);
  return out;
}

nlohmann::ordered_json PlantParametersJson(const Plant& plant) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const ParameterInfo& p : plant.parameters()) j[p.name] = p.value;
  return j;
}

nlohmann::ordered_json NamedVector(const std::vector<std::string>& names,
                                   const Eigen::VectorXd& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (size_t i = 0; i < names.size() && static_cast<Eigen::Index>(i) < v.size(); ++i)
    j[names[i]] = v(i);
  return j;
}

}  // namespace nmpc
