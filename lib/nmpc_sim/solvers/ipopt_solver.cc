#include "nmpc_sim/solvers/ipopt_solver.h"

#include <stdexcept>

#include <fmt/format.h>

#include "nmpc_sim/solvers/ipopt_module.h"
#include "nmpc_sim/solvers/linear_solver_probe.h"

// The Ipopt side of this class is in the Ipopt module
// (lib/ipopt_module/ipopt_module.cc), loaded on first use
// (nmpc_sim/solvers/ipopt_module.h); this file checks arguments and forwards.

namespace nmpc {

bool IpoptSolver::Options::IsValid(std::string* error) const {
  std::string message;
  if (!(tol > 0.0)) message = fmt::format("tol must be positive, got {}", tol);
  else if (max_iter < 0) message = fmt::format("max_iter must be >= 0, got {}", max_iter);
  else if (!(max_cpu_time > 0.0))
    message = fmt::format("max_cpu_time must be positive, got {}", max_cpu_time);
  else if (!(max_wall_time >= 0.0) || !std::isfinite(max_wall_time))
    message = fmt::format("max_wall_time must be >= 0 (0 = none), got {}", max_wall_time);
  else if (print_level < 0 || print_level > 12)
    message = fmt::format("print_level must be in 0..12, got {}", print_level);
  else if (!(warm_start_push > 0.0))
    message = fmt::format("warm_start_push must be positive, got {}", warm_start_push);
  else if (const ipopt_module::Api* api = ipopt_module::Load(&message))
    api->application_accepts(*this, &message);
  if (message.empty()) {
    // The registry accepts every solver Ipopt knows by name; the probe tells
    // whether this build can load the one the solves will use.
    const auto it = options.find("linear_solver");
    const auto* named =
        it == options.end() ? &linear_solver : std::get_if<std::string>(&it->second);
    if (named) LinearSolverLoads(*named, &message);
  }
  if (message.empty()) return true;
  if (error) *error = message;
  return false;
}

std::string IpoptSolver::Summary::BriefReport() const {
  return fmt::format(
      "Ipopt {}: {} iterations, objective {:.9g}, max constraint violation {:.3g}, "
      "{:.3f} ms ({:.3f} ms in callbacks){}{}",
      status, iterations, objective, constraint_violation, 1e3 * solve_wall_s, 1e3 * eval_wall_s,
      warm_started ? ", warm start" : "",
      nonfinite_evaluations > 0
          ? fmt::format(", {} non-finite evaluations refused", nonfinite_evaluations)
          : std::string());
}

IpoptSolver::IpoptSolver(Transcription* transcription, const Options& options)
    : transcription_(transcription), options_(options) {
  if (transcription == nullptr) throw std::invalid_argument("IpoptSolver: null transcription");
  std::string error;
  const ipopt_module::Api* api = ipopt_module::Load(&error);
  if (!api) throw std::runtime_error(error);
  if (!options_.IsValid(&error)) throw std::invalid_argument("invalid Ipopt options: " + error);
  Eigen::VectorXd c_lower, c_upper;
  transcription->ConstraintBounds(&c_lower, &c_upper);
  impl_.reset(api->make_solver(transcription, c_lower, c_upper, options_, &error));
  if (!impl_) throw std::invalid_argument("invalid Ipopt options: " + error);
}

IpoptSolver::~IpoptSolver() = default;

IpoptSolver::Summary IpoptSolver::Solve(const Eigen::VectorXd& z0, const Multipliers* warm) {
  const int n = transcription_->num_variables(), m = transcription_->num_constraints();
  if (z0.size() != n)
    throw std::invalid_argument(
        fmt::format("IpoptSolver: z0 has {} entries, expected {}", z0.size(), n));
  if (warm && (warm->bound_lower.size() != n || warm->bound_upper.size() != n ||
               warm->constraints.size() != m))
    throw std::invalid_argument("IpoptSolver: warm-start multipliers have the wrong sizes");
  return impl_->Solve(z0, warm);
}

const Eigen::VectorXd& IpoptSolver::solution() const { return impl_->solution(); }
const IpoptSolver::Multipliers& IpoptSolver::multipliers() const { return impl_->multipliers(); }

}  // namespace nmpc
