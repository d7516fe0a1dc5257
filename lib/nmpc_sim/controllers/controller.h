#pragma once
// The controller interface the closed-loop simulator drives.
//
// A controller is either *sampled* (sample_period() > 0): the simulator calls
// Compute at t0, t0 + dt, ..., and at t_end, and holds the result constant
// (zero-order hold) until the next sample; or *continuous*
// (sample_period() == 0): Compute is called at every evaluation of the plant's
// right-hand side, so it must be a pure function of (t, x) (feedthrough).
//
// A continuous controller whose law jumps in t (one tracking a nominal with
// a zero-order-hold control) names those times in break_times(): the
// simulator ends its integration steps there and restarts, and reads the law
// on a step ending at a break at the largest double below it (its left
// limit), so no stage of a step sees the next interval's control.
//
// Controllers that clip their law to control bounds (the LQR controllers)
// return the bounds from control_bounds() and the law before the clip from
// ComputeUnclipped, which the runner uses to count saturated samples.
//
// Controllers that solve optimisation problems record one SolveRecord per
// solve; a failed solve is recorded and a fallback control returned, never
// thrown (a thrown exception means a fault that ends the run).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/controllers/control_bounds.h"

namespace nmpc {

/// One optimisation solve inside a controller.
struct SolveRecord {
  double t = 0.0;              ///< sample time of the solve, s
  std::string status;          ///< solver status, e.g. "Solve_Succeeded"
  bool success = false;        ///< Solve_Succeeded or Solved_To_Acceptable_Level
  bool fallback_used = false;  ///< the applied control came from the fallback
  bool used_iterate = false;   ///< a failed solve's feasible iterate was applied
  /// What the solve started from: "cold" (the cold guess, no multipliers),
  /// "zeros" (warm_start: none), "plan" (the last applied plan, shifted),
  /// "iterate" (a limit-stopped solve's last iterate, shifted); empty for
  /// controllers without warm starts.
  std::string start;
  int iterations = 0;
  double objective = 0.0;
  double constraint_violation = 0.0;
  double solve_wall_s = 0.0;  ///< wall time of the whole solve
  double eval_wall_s = 0.0;   ///< wall time inside our derivative callbacks
  /// SQP with real-time iterations: the preparation (linearisation before
  /// the state is known) and feedback (one QP) phases; 0 otherwise.
  double prepare_wall_s = 0.0;
  double feedback_wall_s = 0.0;
  int qp_iterations = 0;  ///< SQP: interior-point iterations over all QPs; 0 for Ipopt
};

/// The predicted trajectory of one solve (for plans.csv).
struct PlanRecord {
  double t_solve = 0.0;
  Eigen::VectorXd times;     ///< knot times, size K
  Eigen::MatrixXd states;    ///< K x nx (rows beyond the predicted states are NaN)
  Eigen::MatrixXd controls;  ///< K x nu (NaN where the method has no control)
};

class Controller {
 public:
  virtual ~Controller() = default;

  virtual const std::string& type_name() const = 0;
  virtual int num_controls() const = 0;

  /// Seconds between samples; 0 for a continuous (feedthrough) controller.
  virtual double sample_period() const = 0;

  /// Called once before a simulation starts; clears any memory (warm starts,
  /// records) so that the same controller object can run again identically.
  virtual void Reset() {}

  /// The control to apply at (t, x). Throws only on a fault that must end
  /// the run (for example a non-finite state).
  virtual void Compute(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) = 0;

  /// Ascending times inside which a continuous controller's law is smooth in
  /// t and across which it may jump (see above); empty by default.
  virtual std::vector<double> break_times() const { return {}; }

  /// The bounds the law is clipped to; null when it is not clipped.
  virtual const ControlBounds* control_bounds() const { return nullptr; }
  /// The law at (t, x) before the clip (Compute for unclipped controllers).
  virtual void ComputeUnclipped(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) {
    Compute(t, x, u);
  }

  /// Solves recorded since Reset(); null for controllers that do not solve.
  virtual const std::vector<SolveRecord>* solve_records() const { return nullptr; }

  /// Plans recorded since Reset() if recording was asked for; else null.
  virtual const std::vector<PlanRecord>* plan_records() const { return nullptr; }
};

}  // namespace nmpc
