#pragma once
// The module's side of LinearSolverLoads (nmpc_sim/solvers/linear_solver_probe.h
// documents it): the library forwards to this through ipopt_module::Api.

#include <string>

namespace nmpc {
namespace ipopt_module {

bool ProbeLinearSolver(const std::string& name, std::string* error);

}  // namespace ipopt_module
}  // namespace nmpc
