#pragma once
// Statistics that summaries report: solve statistics, tracking errors.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/references/reference.h"
#include "nmpc_sim/simulation/simulator.h"

namespace nmpc {

/// Linear-interpolated quantile (q in [0, 1]) of unsorted values; NaN if empty.
double Quantile(std::vector<double> values, double q);

/// {count, failures, fallbacks, iterations {mean, max}, solve_wall_s {median, p95, max, total},
///  eval_wall_s {total}}
nlohmann::ordered_json SolveStatistics(const std::vector<SolveRecord>& solves);

/// RMSE per state name (each in its state's unit) against the reference
/// state at the rows flagged as samples (all rows if none are); also
/// "position" [m], the RMS of the Euclidean distance over the states whose
/// unit is m, for plants that have positions — never an RMS over mixed units.
std::map<std::string, double> TrackingRmse(const Plant& plant, const Reference& reference,
                                           const SimulationResult& result);

/// {name: value} of every parameter the plant uses (defaults and overrides).
nlohmann::ordered_json PlantParametersJson(const Plant& plant);

/// {name: value} of a state vector.
nlohmann::ordered_json NamedVector(const std::vector<std::string>& names, const Eigen::VectorXd& v);

}  // namespace nmpc
