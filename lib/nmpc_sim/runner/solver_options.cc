#include "nmpc_sim/runner/solver_options.h"

namespace nmpc {

IpoptSolver::Options MakeIpoptOptions(const IpoptSpec& spec) {
  IpoptSolver::Options o;
  o.tol = spec.tol;
  o.mu_strategy = spec.mu_strategy;
  o.print_level = spec.print_level;
  o.max_iter = spec.max_iter;
  o.max_cpu_time = spec.max_cpu_time;
  o.linear_solver = spec.linear_solver;
  // The YAML scalar's own form decides the type: 12 -> integer, 1e-3 or
  // 2.0 -> number, anything else -> string.
  for (const auto& [name, text] : spec.options) o.options[name] = IpoptOptionValueFromText(text);
  return o;
}

SqpSolver::Options MakeSqpOptions(const SqpSpec& spec) {
  SqpSolver::Options o;
  RequireParsed(ParseHessian(spec.hessian, &o.hessian), "sqp.hessian", spec.hessian);
  o.max_iter = spec.max_iter;
  o.tol = spec.tol;
  o.rti = spec.rti;
  o.qp_tol = spec.qp_tol;
  o.qp_max_iter = spec.qp_max_iter;
  return o;
}

}  // namespace nmpc
