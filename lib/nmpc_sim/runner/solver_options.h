#pragma once
// Scenario Ipopt and OCP sections -> library option structs.

#include <stdexcept>
#include <limits>

#include "nmpc_sim/ocp/optimal_control_problem.h"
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
  problem.x_lower = spec.x_lower.Resolve(nx, -std::numeric_limits<double>::infinity());
  problem.x_upper = spec.x_upper.Resolve(nx, std::numeric_limits<double>::infinity());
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
