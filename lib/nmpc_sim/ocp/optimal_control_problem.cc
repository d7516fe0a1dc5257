#include "nmpc_sim/ocp/optimal_control_problem.h"

#include <cmath>

#include <fmt/format.h>

namespace nmpc {
namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

bool CheckWeight(const Eigen::MatrixXd& m, int n, const char* name, std::string* error) {
  if (m.rows() != n || m.cols() != n)
    return Fail(error, fmt::format("{} must be {}x{}, got {}x{}", name, n, n, m.rows(), m.cols()));
  if (!m.allFinite()) return Fail(error, fmt::format("{} has non-finite entries", name));
  return true;
}

bool CheckBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int n,
                 const char* what, std::string* error) {
  if (lower.size() != 0 && lower.size() != n)
    return Fail(error, fmt::format("{}_lower must have {} entries (or none), got {}", what, n,
                                   lower.size()));
  if (upper.size() != 0 && upper.size() != n)
    return Fail(error, fmt::format("{}_upper must have {} entries (or none), got {}", what, n,
                                   upper.size()));
  for (int i = 0; i < n; ++i) {
    const double lo = lower.size() ? lower(i) : -INFINITY;
    const double hi = upper.size() ? upper(i) : INFINITY;
    if (std::isnan(lo) || std::isnan(hi))
      return Fail(error, fmt::format("{} bound {} is NaN", what, i));
    if (lo > hi)
      return Fail(error, fmt::format("{} bound {}: lower {} exceeds upper {}", what, i, lo, hi));
  }
  return true;
}

}  // namespace

bool OptimalControlProblem::IsValid(std::string* error) const {
  if (plant == nullptr) return Fail(error, "plant is null");
  const int nx = num_states(), nu = num_controls();
  if (N < 1) return Fail(error, fmt::format("N must be >= 1, got {}", N));
  if (!(dt > 0.0) || !std::isfinite(dt))
    return Fail(error, fmt::format("dt must be positive and finite, got {}", dt));
  if (nh < 1) return Fail(error, fmt::format("nh must be >= 1, got {}", nh));
  if (!CheckWeight(Q, nx, "Q", error)) return false;
  if (!CheckWeight(QN, nx, "QN", error)) return false;
  if (!CheckWeight(R, nu, "R", error)) return false;
  if (R_du.size() != 0 && !CheckWeight(R_du, nu, "R_du", error)) return false;
  if (path_constraints &&
      (path_constraints->num_states() != nx || path_constraints->num_controls() != nu))
    return Fail(error, "path_constraints were compiled for a plant of another size");
  if (!CheckBounds(x_lower, x_upper, nx, "x", error)) return false;
  if (!CheckBounds(u_lower, u_upper, nu, "u", error)) return false;
  return true;
}

const char* ControlHoldName(OptimalControlProblem::ControlHold hold) {
  return hold == OptimalControlProblem::ControlHold::kLinear ? "linear" : "zero_order";
}

const char* InitialStateName(OptimalControlProblem::InitialState form) {
  return form == OptimalControlProblem::InitialState::kConstraint ? "constraint" : "bounds";
}

bool ParseInitialState(const std::string& name, OptimalControlProblem::InitialState* form) {
  if (name == "constraint") {
    *form = OptimalControlProblem::InitialState::kConstraint;
    return true;
  }
  if (name == "bounds") {
    *form = OptimalControlProblem::InitialState::kBounds;
    return true;
  }
  return false;
}

bool ParseControlHold(const std::string& name, OptimalControlProblem::ControlHold* hold) {
  if (name == "linear") {
    *hold = OptimalControlProblem::ControlHold::kLinear;
    return true;
  }
  if (name == "zero_order") {
    *hold = OptimalControlProblem::ControlHold::kZeroOrder;
    return true;
  }
  return false;
}

}  // namespace nmpc
