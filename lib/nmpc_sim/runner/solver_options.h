#pragma once
// Scenario Ipopt and OCP sections -> library option structs.

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "nmpc_sim/ocp/optimal_control_problem.h"
#include "nmpc_sim/ocp/path_constraints.h"
#include "nmpc_sim/scenario/scenario.h"
#include "nmpc_sim/solvers/ipopt_solver.h"
#include "nmpc_sim/solvers/sqp_solver.h"

namespace nmpc {

/// A scenario that skipped validation can still hold a name no parser
/// knows: that is the caller's error, reported, never ignored.
inline void RequireParsed(bool parsed, const char* key, const std::string& value) {
  if (!parsed)
    throw std::invalid_argument(std::string("unknown ") + key + " '" + value +
                                "' (the scenario was not validated)");
}

IpoptSolver::Options MakeIpoptOptions(const IpoptSpec& spec);
/// controller.sqp -> SqpSolver::Options (max_wall_time and num_threads are
/// the controller's max_solve_time and threads, set by NmpcController).
SqpSolver::Options MakeSqpOptions(const SqpSpec& spec);

/// A scenario constraint entry as the library's spec (soft: weight, penalty).
inline PathConstraintSpec ToPathConstraintSpec(const ConstraintSpec& c) {
  PathConstraintSpec p;
  p.expr = c.expr;
  if (c.lower) p.lower = *c.lower;
  if (c.upper) p.upper = *c.upper;
  p.at_midpoints = c.at == "knots_and_midpoints";
  if (c.soft) {
    p.soft = true;
    p.weight = c.soft->weight;
    RequireParsed(ParsePenalty(c.soft->penalty, &p.penalty), "penalty", c.soft->penalty);
  }
  return p;
}

/// The path constraints of an NmpcSpec or TrajoptSpec: its `constraints`
/// in order, then (with x_bounds_soft) one per state with a finite bound.
template <class Spec>
std::vector<PathConstraintSpec> MakePathConstraintSpecs(const Spec& spec, int nx) {
  std::vector<PathConstraintSpec> out;
  for (const ConstraintSpec& c : spec.constraints) out.push_back(ToPathConstraintSpec(c));
  if (!spec.x_bounds_soft) return out;
  const Eigen::VectorXd lo = spec.x_lower.Resolve(nx, -std::numeric_limits<double>::infinity());
  const Eigen::VectorXd hi = spec.x_upper.Resolve(nx, std::numeric_limits<double>::infinity());
  for (int i = 0; i < nx; ++i) {
    if (!std::isfinite(lo(i)) && !std::isfinite(hi(i))) continue;
    ConstraintSpec c;
    c.lower = lo(i);
    c.upper = hi(i);
    c.soft = spec.x_bounds_soft;
    PathConstraintSpec p = ToPathConstraintSpec(c);
    p.state_index = i;
    out.push_back(p);
  }
  return out;
}

/// The optimal control problem of an NmpcSpec or a TrajoptSpec (the two share
/// these keys) for `plant` with horizon step `dt`; QN defaults to Q and
/// missing bounds are infinite.
template <class Spec>
OptimalControlProblem MakeOptimalControlProblem(const Spec& spec, const Plant& plant, double dt) {
  const int nx = plant.num_states(), nu = plant.num_controls();
  OptimalControlProblem problem;
  problem.plant = &plant;
  problem.N = spec.N;
  problem.dt = dt;
  problem.nh = spec.nh;
  problem.Q = spec.Q.Resolve(nx);
  problem.QN = spec.QN.is_set ? spec.QN.Resolve(nx) : problem.Q;
  problem.R = spec.R.Resolve(nu);
  if (spec.R_du.is_set) problem.R_du = spec.R_du.Resolve(nu);
  const std::vector<PathConstraintSpec> path = MakePathConstraintSpecs(spec, nx);
  if (!path.empty())
    problem.path_constraints = std::make_shared<const PathConstraints>(path, plant);
  if (!spec.x_bounds_soft) {  // soft bounds are path constraints instead
    problem.x_lower = spec.x_lower.Resolve(nx, -std::numeric_limits<double>::infinity());
    problem.x_upper = spec.x_upper.Resolve(nx, std::numeric_limits<double>::infinity());
  }
  problem.u_lower = spec.u_lower.Resolve(nu, -std::numeric_limits<double>::infinity());
  problem.u_upper = spec.u_upper.Resolve(nu, std::numeric_limits<double>::infinity());
  problem.terminal_state_constraint = spec.terminal_state_constraint;
  problem.terminal_control_constraint = spec.terminal_control_constraint;
  problem.dt_weighted = spec.dt_weighted;
  RequireParsed(ParseControlHold(spec.control_hold, &problem.control_hold), "control_hold",
                spec.control_hold);
  return problem;
}

}  // namespace nmpc
