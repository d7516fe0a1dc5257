#include "nmpc_sim/controllers/lqr_controller.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace nmpc {

bool LqrControllerOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(sample_period >= 0.0) || !std::isfinite(sample_period))
    return fail("sample_period must be finite and >= 0");
  if (!std::isfinite(linearization_time)) return fail("linearization_time must be finite");
  if (!(equilibrium_tolerance >= 0.0)) return fail("equilibrium_tolerance must be >= 0");
  std::string riccati_error;
  if (!riccati.IsValid(&riccati_error)) return fail("riccati: " + riccati_error);
  return true;
}

LqrController::LqrController(const Plant& plant, const Eigen::VectorXd& x_equilibrium,
                             const Eigen::VectorXd& u_equilibrium, const Eigen::MatrixXd& Q,
                             const Eigen::MatrixXd& R, const Eigen::MatrixXd& N,
                             const LqrControllerOptions& options)
    : options_(options), x_equilibrium_(x_equilibrium), u_equilibrium_(u_equilibrium) {
  std::string error;
  if (!options_.IsValid(&error))
    throw std::invalid_argument("LqrController: invalid options: " + error);
  const int nx = plant.num_states(), nu = plant.num_controls();
  if (x_equilibrium_.size() != nx || u_equilibrium_.size() != nu)
    throw std::invalid_argument(fmt::format(
        "LqrController: the equilibrium must have {} states and {} controls, got {} and {}", nx, nu,
        x_equilibrium_.size(), u_equilibrium_.size()));
  if (!x_equilibrium_.allFinite() || !u_equilibrium_.allFinite())
    throw std::invalid_argument("LqrController: the equilibrium must be finite");
  if (!options_.u_bounds.IsValid(nu, &error))
    throw std::invalid_argument("LqrController: " + error);
  type_name_ = is_discrete() ? "discrete_lqr" : kTypeName;
  Eigen::VectorXd f;
  plant.Linearize(*plant.MakeWorkspace(), x_equilibrium_, u_equilibrium_,
                  options_.linearization_time, &f, &A_, &B_);
  const double mismatch = f.size() ? f.cwiseAbs().maxCoeff() : 0.0;
  if (mismatch > options_.equilibrium_tolerance)
    throw std::invalid_argument(
        fmt::format("LqrController: (x_eq, u_eq) is not an equilibrium of the {} plant: "
                    "||f(x_eq, u_eq)||_inf = {:.6g} > equilibrium_tolerance {:.3g}",
                    plant.type_name(), mismatch, options_.equilibrium_tolerance));
  if (is_discrete()) {
    DiscretizeZeroOrderHold(A_, B_, options_.sample_period, &A_discrete_, &B_discrete_);
    solution_ =
        SolveDiscreteAlgebraicRiccatiEquation(A_discrete_, B_discrete_, Q, R, N, options_.riccati);
  } else {
    solution_ = SolveContinuousAlgebraicRiccatiEquation(A_, B_, Q, R, N, options_.riccati);
  }
}

void LqrController::Compute(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) {
  ComputeUnclipped(t, x, u);
  options_.u_bounds.Clip(u);
}

void LqrController::ComputeUnclipped(double /*t*/, const Eigen::VectorXd& x, Eigen::VectorXd* u) {
  if (x.size() != x_equilibrium_.size())
    throw std::runtime_error(fmt::format("{}: state has size {}, expected {}", type_name_, x.size(),
                                         x_equilibrium_.size()));
  if (!x.allFinite()) throw std::runtime_error(type_name_ + ": non-finite state");
  *u = u_equilibrium_ - solution_.K * (x - x_equilibrium_);
}

}  // namespace nmpc
