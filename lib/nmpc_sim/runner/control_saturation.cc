#include "nmpc_sim/runner/control_saturation.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "nmpc_sim/io/result_writers.h"

namespace nmpc {

nlohmann::ordered_json Saturation::ToJson() const {
  nlohmann::ordered_json j;
  j["samples"] = samples;
  j["saturated_samples"] = saturated_samples;
  j["first_saturated_t"] = std::isnan(first_saturated_t)
                               ? nlohmann::ordered_json()
                               : nlohmann::ordered_json(first_saturated_t);
  nlohmann::ordered_json excess = nlohmann::ordered_json::object();
  for (const auto& [name, value] : max_excess) excess[name] = value;
  j["max_excess"] = excess;
  return j;
}

std::string Saturation::Brief() const {
  if (saturated_samples == 0) return fmt::format("control never saturated ({} samples)", samples);
  return fmt::format("control saturated at {} of {} samples (first at t = {} s)", saturated_samples,
                     samples, FormatNumber(first_saturated_t));
}

bool CountSaturation(Controller& controller, const std::vector<std::string>& control_names,
                     const SimulationResult& result, Saturation* s) {
  const ControlBounds* bounds = controller.control_bounds();
  if (!bounds || bounds->empty()) return false;
  *s = Saturation();
  const bool sampled = controller.sample_period() > 0;
  std::vector<double> excess(control_names.size(), 0.0);
  Eigen::VectorXd u;
  for (size_t row = 0; row < result.times.size(); ++row) {
    if (sampled && !(row < result.is_sample.size() && result.is_sample[row])) continue;
    ++s->samples;
    controller.ComputeUnclipped(result.times[row], result.states[row], &u);
    const Eigen::VectorXd e = bounds->Excess(u);
    bool saturated = false;
    for (Eigen::Index i = 0; i < e.size() && i < static_cast<Eigen::Index>(excess.size()); ++i) {
      const double bound = u(i) < bounds->lower(i) ? bounds->lower(i) : bounds->upper(i);
      if (e(i) > kSaturationTolerance * (1.0 + std::abs(bound))) {
        saturated = true;
        excess[i] = std::max(excess[i], e(i));
      }
    }
    if (saturated && s->saturated_samples++ == 0) s->first_saturated_t = result.times[row];
  }
  for (size_t i = 0; i < excess.size(); ++i)
    if (excess[i] > 0.0) s->max_excess.emplace_back(control_names[i], excess[i]);
  return true;
}

}  // namespace nmpc
