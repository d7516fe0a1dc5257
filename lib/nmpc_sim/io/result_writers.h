#pragma once
// Text formats of the results: trajectory CSV, solves CSV, plans CSV.
// Numbers are written in the shortest form that reads back to the same
// double, so identical runs give byte-identical files.

#include <string>
#include <utility>
#include <vector>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/references/reference.h"
#include "nmpc_sim/simulation/simulator.h"

namespace nmpc {

/// Shortest round-trip decimal; "nan", "inf", "-inf" for non-finite values.
std::string FormatNumber(double v);

/// Columns appended after the reference's (meas_<state>, est_<state> of a
/// sampled loop): values has one row per simulation row.
struct ExtraColumns {
  std::vector<std::string> names;
  Eigen::MatrixXd values;
};

/// Header t, states, controls, ref_<state> (if the reference has states),
/// ref_<control> (if it has controls: the feed-forward); one row per
/// simulation row. A reference that cannot be evaluated at a row gives nan.
/// `extra` columns (name, one value per row), if any, come last (a run's
/// dist_<name> disturbance columns).
std::string TrajectoryCsv(
    const Plant& plant, const Reference* reference, const SimulationResult& result,
    const std::vector<std::pair<std::string, std::vector<double>>>& extra = {});

/// t, status, iterations, objective, constraint_violation, solve_wall_s, eval_wall_s.
std::string SolvesCsv(const std::vector<SolveRecord>& solves);

/// t_solve, k, t, states..., controls...
std::string PlansCsv(const Plant& plant, const std::vector<PlanRecord>& plans);

}  // namespace nmpc
