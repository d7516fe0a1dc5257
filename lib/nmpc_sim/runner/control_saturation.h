#pragma once
// Saturation of a clipped control law over a finished simulation.
//
// For a controller with control bounds (Controller::control_bounds()), the
// law before the clip (ComputeUnclipped) is re-evaluated at every recorded
// sample: every row for a continuous controller, the sample rows for a
// sampled one (the rows in between hold the sample's control). A sample is
// saturated when that law lies beyond a bound by more than
// kSaturationTolerance (1 + |bound|); the applied control was then the
// bound. Saturation is recorded, not a degradation of the run: the run's
// status changes only through its consequences (state bounds left).

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/simulation/simulator.h"

namespace nmpc {

struct Saturation {
  int samples = 0;            ///< samples checked
  int saturated_samples = 0;  ///< samples at which the clip was active
  double first_saturated_t = std::numeric_limits<double>::quiet_NaN();  ///< s
  /// The largest amount the law exceeded a bound by, per control name (only
  /// controls that saturated).
  std::vector<std::pair<std::string, double>> max_excess;

  /// {samples, saturated_samples, first_saturated_t (null if never),
  ///  max_excess {name: value}}
  nlohmann::ordered_json ToJson() const;
  /// "control saturated at 12 of 301 samples (first at t = 0.3 s)", or
  /// "control never saturated (301 samples)".
  std::string Brief() const;
};

/// Fills *s and returns true when the controller clips to bounds; returns
/// false (and leaves *s alone) when it has none.
bool CountSaturation(Controller& controller, const std::vector<std::string>& control_names,
                     const SimulationResult& result, Saturation* s);

}  // namespace nmpc
