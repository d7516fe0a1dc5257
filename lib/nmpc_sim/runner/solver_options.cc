#include "nmpc_sim/runner/solver_options.h"

#include <cstdlib>

namespace nmpc {

IpoptSolver::Options MakeIpoptOptions(const IpoptSpec& spec) {
  IpoptSolver::Options o;
  o.tol = spec.tol;
  o.mu_strategy = spec.mu_strategy;
  o.print_level = spec.print_level;
  o.max_iter = spec.max_iter;
  o.max_cpu_time = spec.max_cpu_time;
  o.linear_solver = spec.linear_solver;
  for (const auto& [name, text] : spec.options) {
    // The YAML scalar's own form decides the type: 12 -> integer, 1e-3 or
    // 2.0 -> number, anything else -> string.
    char* end = nullptr;
    const long as_int = std::strtol(text.c_str(), &end, 10);
    if (!text.empty() && *end == '\0') {
      o.options[name] = static_cast<int>(as_int);
      continue;
    }
    const double as_double = std::strtod(text.c_str(), &end);
    if (!text.empty() && *end == '\0') {
      o.options[name] = as_double;
      continue;
    }
    o.options[name] = text;
  }
  return o;
}

}  // namespace nmpc
