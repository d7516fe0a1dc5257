#pragma once
// Scenario Ipopt and OCP sections -> library option structs.

#include "nmpc_sim/ocp/optimal_control_problem.h"
#include "nmpc_sim/scenario/scenario.h"
#include "nmpc_sim/solvers/ipopt_solver.h"

namespace nmpc {

IpoptSolver::Options MakeIpoptOptions(const IpoptSpec& spec);

}  // namespace nmpc
