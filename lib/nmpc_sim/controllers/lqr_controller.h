#pragma once
// Infinite-horizon LQR about an equilibrium (x_eq, u_eq) of xdot = f(x, u, t).
//
// A = df/dx, B = df/du at (x_eq, u_eq, linearization_time), by the plant's
// automatic differentiation (Plant::Linearize). Then
//   continuous (sample_period == 0): S, K from the CARE
//     A'S + SA - (SB + N) R^-1 (B'S + N') + Q = 0,  K = R^-1 (B'S + N'),
//     minimizing int (dx'Q dx + du'R du + 2 dx'N du) dt; a feedthrough
//     controller (Controller::sample_period() == 0);
//   discrete (sample_period == dt > 0): (Ad, Bd) = ZOH discretization of
//     (A, B) with period dt, S, K from the DARE
//     Ad'S Ad - S - (Ad'S Bd + N)(R + Bd'S Bd)^-1 (Bd'S Ad + N') + Q = 0,
//     K = (R + Bd'S Bd)^-1 (Bd'S Ad + N'), minimizing sum (dx'Q dx + du'R du +
//     2 dx'N du); sampled every dt with zero-order hold (python-control's
//     dlqr on ss(A, B).sample(dt), as in the spec's section 7.2);
// and in both cases  u = u_eq - K (x - x_eq),  dx = x - x_eq, du = u - u_eq,
// then clipped to the control bounds, if any (control_bounds.h): the applied
// control is min(max(u, u_lower), u_upper); the gain ignores the bounds.
// Sources: Underactuated Robotics (Tedrake), ch. 8 (LQR); Anderson & Moore,
// Optimal Control: Linear Quadratic Methods (1990); the solvers are described
// in nmpc_sim/lqr/riccati.h.

#include <string>

#include <Eigen/Core>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/lqr/riccati.h"
#include "nmpc_sim/models/plant.h"

namespace nmpc {

struct LqrControllerOptions {
  /// 0: continuous-time LQR (CARE); > 0: discrete-time LQR (DARE) on the
  /// zero-order-hold discretization with this sample period, in seconds.
  double sample_period = 0.0;
  /// Time at which the plant is linearized (matters only for
  /// time-varying plants).
  double linearization_time = 0.0;
  /// The constructor throws std::invalid_argument if
  /// ||f(x_eq, u_eq, linearization_time)||_inf exceeds this (the point is not
  /// an equilibrium); +infinity disables the check.
  double equilibrium_tolerance = 1e-6;
  /// Options of the CARE / DARE solver.
  RiccatiOptions riccati;
  /// Bounds the control is clipped to (empty: none).
  ControlBounds u_bounds;

  bool IsValid(std::string* error) const;
};

class LqrController final : public Controller {
 public:
  /// N may be empty (no cross term). Throws std::invalid_argument for
  /// inconsistent sizes, invalid options or a non-equilibrium, and
  /// std::runtime_error if the Riccati equation has no stabilizing solution
  /// or R is not positive definite. The plant is used only here.
  LqrController(const Plant& plant, const Eigen::VectorXd& x_equilibrium,
                const Eigen::VectorXd& u_equilibrium, const Eigen::MatrixXd& Q,
                const Eigen::MatrixXd& R, const Eigen::MatrixXd& N = Eigen::MatrixXd(),
                const LqrControllerOptions& options = LqrControllerOptions());

  /// controller.type of a scenario (runner/controllers/lqr_entry.cc).
  static constexpr const char kTypeName[] = "lqr";
  /// kTypeName (continuous) or "discrete_lqr".
  const std::string& type_name() const override { return type_name_; }
  int num_controls() const override { return static_cast<int>(u_equilibrium_.size()); }
  double sample_period() const override { return options_.sample_period; }
  /// u = clip(u_eq - K (x - x_eq)); throws std::runtime_error for a
  /// non-finite or wrongly sized x.
  void Compute(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override;
  void ComputeUnclipped(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override;
  const ControlBounds* control_bounds() const override {
    return options_.u_bounds.empty() ? nullptr : &options_.u_bounds;
  }

  bool is_discrete() const { return options_.sample_period > 0.0; }
  /// The gain K (nu x nx) and the Riccati solution S (nx x nx).
  const Eigen::MatrixXd& K() const { return solution_.K; }
  const Eigen::MatrixXd& S() const { return solution_.S; }
  const RiccatiSolution& riccati_solution() const { return solution_; }
  /// The continuous linearization at the equilibrium.
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  /// The ZOH discretization (discrete mode only; empty otherwise).
  const Eigen::MatrixXd& A_discrete() const { return A_discrete_; }
  const Eigen::MatrixXd& B_discrete() const { return B_discrete_; }
  const Eigen::VectorXd& x_equilibrium() const { return x_equilibrium_; }
  const Eigen::VectorXd& u_equilibrium() const { return u_equilibrium_; }
  const LqrControllerOptions& options() const { return options_; }

 private:
  std::string type_name_;
  LqrControllerOptions options_;
  Eigen::VectorXd x_equilibrium_, u_equilibrium_;
  Eigen::MatrixXd A_, B_, A_discrete_, B_discrete_;
  RiccatiSolution solution_;
};

}  // namespace nmpc
