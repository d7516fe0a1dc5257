#include "nmpc_sim/solvers/linear_solver_probe.h"

#include "nmpc_sim/solvers/ipopt_module.h"

// The probe runs in the Ipopt module (lib/ipopt_module/linear_solver_probe.cc),
// loaded on first use.

namespace nmpc {

bool LinearSolverLoads(const std::string& name, std::string* error) {
  std::string message;
  const ipopt_module::Api* api = ipopt_module::Load(&message);
  if (api) return api->linear_solver_loads(name, error);
  if (error) *error = message;
  return false;
}

}  // namespace nmpc
