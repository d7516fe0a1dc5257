#pragma once
// Finite-horizon, time-varying LQR about a nominal trajectory
// (Underactuated Robotics, Tedrake, sec. 8.5 "finite-horizon formulations",
// sec. 8.5.1 "tracking a trajectory"; pycollimator's
// FiniteHorizonLinearQuadraticRegulator, project spec section 4).
//
// Nominal x0(t), u0(t) (a NominalTrajectory, with x0dot its derivative);
// by default the integration steps end on the nominal's knots, where x0dot
// may jump, and restart there with the one-sided derivative (the stages of a
// step then never straddle a knot);
// desired xd(t), ud(t) (default: the nominal). Deviations xb = x - x0,
// ub = u - u0 obey, to first order,
//   xb' = A(t) xb + B(t) ub + c(t),   A = df/dx, B = df/du at (x0, u0, t)
//   (by automatic differentiation), c = f(x0, u0, t) - x0dot(t),
// and the cost is
//   (x(tf) - xd(tf))' Qf (x(tf) - xd(tf))
//   + int_t0^tf [ (x - xd)' Q (x - xd) + (u - ud)' R (u - ud)
//                 + 2 (x - xd)' N (u - ud) ] dt.
// With xbd = xd - x0, ubd = ud - u0, q_x = -Q xbd - N ubd and
// r_u = -R ubd - N' xbd, the value function xb'S xb + 2 xb's + s0 satisfies
//   -dS/dt = Q - (N + SB) R^-1 (N + SB)' + SA + A'S,
//   -ds/dt = q_x - (N + SB) R^-1 (r_u + B's) + A's + S c,
//   S(tf) = Qf,  s(tf) = -Qf (xd(tf) - x0(tf)),
// integrated once, at construction, backward from tf to t0 (in tau = -t)
// with the adaptive Dormand-Prince 5(4) pair (Boost.Odeint
// runge_kutta_dopri5, controlled; error |err_i| / (atol + rtol |y_i|),
// max norm; steps capped at max_step). S is symmetrized inside the
// right-hand side (the stored S is not). For every accepted step the end
// points (tau_j, y_j, dy/dtau_j) and the Dormand-Prince continuous extension
// at the step's midpoint (Hairer, Norsett & Wanner, Solving ODEs I, sec. II.6)
// are stored; S, s are read in between from the quartic through those five
// values (cubic Hermite plus a midpoint correction), which is as accurate as
// the 4th-order continuous extension (a plain cubic Hermite would limit the
// read-out to O(h^4) and dominate the error at tight tolerances).
// The control (a continuous, feedthrough law) is
//   u(t, x) = u0(t) - R^-1 (N' + B'S)(x - x0(t)) - R^-1 (r_u + B's),
// with S, s at clip(t, t0, tf) and x0, u0, xd, ud, B, R, N at the unclipped t
// (spec section 4), then clipped to the control bounds, if any
// (control_bounds.h): the applied control is min(max(u, u_lower), u_upper).
// The Riccati solution ignores the bounds (it is the unconstrained LQR); the
// runner counts the samples at which the clip was active.
// With a zero-order-hold nominal control, u0 (hence the law) jumps at the
// nominal's knots; they are the law's break_times().
// Q, R and N may vary with t (a scenario's weights_file schedules diagonal
// entries of Q and R, linear between its rows, runner/scenario_objects.h);
// the integration does not stop at such a schedule's rows (the adaptive
// steps resolve their kinks), and R(t) must be positive definite throughout.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/references/nominal_trajectory.h"
#include "nmpc_sim/references/reference.h"

namespace nmpc {

/// A matrix-valued function of time (weights Q(t), R(t), N(t)).
using TimeVaryingMatrix = std::function<Eigen::MatrixXd(double t)>;

/// The problem data of a finite-horizon LQR.
struct FiniteHorizonLqrProblem {
  double t0 = 0.0;  ///< start of the horizon, s
  double tf = 0.0;  ///< end of the horizon, s (> t0)
  /// The nominal x0(t), u0(t) the plant is linearized along (required).
  std::shared_ptr<const NominalTrajectory> nominal;
  /// The desired xd(t), ud(t); null means the nominal. A reference without a
  /// state (control) part uses the nominal's state (control).
  std::shared_ptr<const Reference> desired;
  TimeVaryingMatrix Q;  ///< nx x nx, required
  TimeVaryingMatrix R;  ///< nu x nu, positive definite, required
  TimeVaryingMatrix N;  ///< nx x nu cross weight; empty function means 0
  Eigen::MatrixXd Qf;   ///< nx x nx terminal weight
  /// Bounds the control is clipped to (empty: none).
  ControlBounds u_bounds;

  /// A TimeVaryingMatrix that always returns M.
  static TimeVaryingMatrix Constant(const Eigen::MatrixXd& M);
  /// Structural checks (presence, horizon, Qf finite); sizes against the
  /// plant are checked by the controller.
  bool IsValid(std::string* error) const;
};

struct FiniteHorizonLqrOptions {
  /// Relative and absolute tolerances of the Riccati ODE integration
  /// (the reference uses 1e-5 for both).
  double relative_tolerance = 1e-5;
  double absolute_tolerance = 1e-5;
  /// Largest integration step, s (the reference's dtmax).
  double max_step = 0.1;
  /// First trial step, s (the reference's dt0).
  double initial_step = 1e-4;
  /// Limit on accepted + rejected steps.
  int max_steps = 100000;
  /// End integration steps exactly at the nominal's knot times inside the
  /// horizon, where the right-hand side may be non-smooth (a linear
  /// nominal's x0dot, hence c(t), jumps there); stepping across a jump
  /// costs rejected steps and accuracy.
  bool break_at_knots = true;

  bool IsValid(std::string* error) const;
};

class FiniteHorizonLqrController final : public Controller {
 public:
  /// Solves the Riccati ODEs. Throws std::invalid_argument for invalid or
  /// inconsistent problem data or options, std::runtime_error if R(t) is not
  /// positive definite or the integration fails.
  FiniteHorizonLqrController(std::shared_ptr<const Plant> plant, FiniteHorizonLqrProblem problem,
                             const FiniteHorizonLqrOptions& options = FiniteHorizonLqrOptions());

  /// controller.type of a scenario (runner/controllers/finite_horizon_lqr_entry.cc).
  static constexpr const char kTypeName[] = "finite_horizon_lqr";
  /// kTypeName.
  const std::string& type_name() const override;
  int num_controls() const override { return nu_; }
  double sample_period() const override { return 0.0; }
  /// The clipped law.
  void Compute(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override;
  void ComputeUnclipped(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override;
  const ControlBounds* control_bounds() const override {
    return problem_.u_bounds.empty() ? nullptr : &problem_.u_bounds;
  }
  /// The nominal's knots when its control is held (zero-order); else none.
  std::vector<double> break_times() const override;

  /// The cost-to-go terms S and s at clip(t, t0, tf) (S symmetrized), from
  /// the dense interpolant.
  void CostToGo(double t, Eigen::MatrixXd* S, Eigen::VectorXd* s) const;
  /// The feedback gain K(t) = R^-1 (N' + B'S) at t (S at the clipped time).
  Eigen::MatrixXd Gain(double t) const;

  const FiniteHorizonLqrProblem& problem() const { return problem_; }
  const FiniteHorizonLqrOptions& options() const { return options_; }
  /// Times of the stored (accepted) steps, ascending from t0 to tf.
  std::vector<double> solution_times() const;
  int num_accepted_steps() const { return num_accepted_; }
  int num_rejected_steps() const { return num_rejected_; }

 private:
  struct TimeData;  // everything evaluated at one t
  // left_limit: the nominal's derivative from t- at a knot (see
  // NominalTrajectory::Evaluate), for the first stage of a step that starts
  // on a break point.
  void Evaluate(double t, TimeData* data, bool left_limit = false) const;
  void RiccatiRhs(double tau, const std::vector<double>& y, std::vector<double>* dy,
                  bool left_limit = false) const;
  void Solve();

  std::shared_ptr<const Plant> plant_;
  // The plant's, for Evaluate's linearisations (the controller is used by
  // one thread at a time).
  std::unique_ptr<PlantWorkspace> workspace_;
  FiniteHorizonLqrProblem problem_;
  FiniteHorizonLqrOptions options_;
  int nx_ = 0, nu_ = 0;
  // Stored steps in tau = -t, ascending (tau_0 = -tf).
  std::vector<double> taus_;
  std::vector<std::vector<double>> values_;  // y at taus_[j]
  // Per interval j = [taus_[j], taus_[j+1]]: dy/dtau at its two ends (they
  // differ from the neighbours' at break points) and the dense output at its
  // midpoint.
  std::vector<std::vector<double>> start_slopes_, end_slopes_, midpoints_;
  int num_accepted_ = 0, num_rejected_ = 0;
};

}  // namespace nmpc
