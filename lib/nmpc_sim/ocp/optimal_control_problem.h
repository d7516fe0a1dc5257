#pragma once
// OptimalControlProblem: the immutable description of one receding-horizon
// tracking problem, shared by every transcription (direct transcription,
// direct shooting, Hermite-Simpson collocation).
//
// Continuous problem (project spec, section 3.0):
//
//   minimise   sum_{k=0}^{N-1} w_x,k (x_k - xr_k)' Q (x_k - xr_k)
//            + (x_N - xr_N)' QN (x_N - xr_N)
//            + sum_{k in K_u} w_u,k (u_k - ur_k)' R (u_k - ur_k)
//   subject to x_0 = x_measured, the discretised dynamics xdot = f(x, u, t),
//              x_lower <= x_k <= x_upper, u_lower <= u_k <= u_upper,
//              lower_i <= g_i(x_k, u_k, t_k) <= upper_i (path constraints,
//              path_constraints.h: where they are imposed, soft slacks),
//   plus, with R_du, the rate penalty
//     sum_{k in K_u, k >= 1} w_u (u_k - u_{k-1})' R_du (u_k - u_{k-1})
//     [+ w_u (u_0 - u_prev)' R_du (u_0 - u_prev) when the control applied
//      last, u_prev, is known (Transcription::SetPreviousControl)],
//
// on the knots t_k = t0 + k dt, k = 0..N. K_u = {0..N-1} for direct
// transcription and direct shooting, {0..N} for Hermite-Simpson.
//
// Cost weights (`dt_weighted`):
//   false (default, the reference's convention): w_x,k = w_u,k = 1. There is
//         no 1/2 factor, the state sum starts at k = 0, and Hermite-Simpson
//         sums N+1 control terms.
//   true: w_x,k = w_u,k = dt for every stage term (a left-rectangle quadrature
//         of the running cost for a piecewise-constant control; for
//         Hermite-Simpson the N+1 control terms are all weighted by dt). The
//         terminal term is never weighted. Multiplying a stage term by dt only
//         changes the relative weight of the terminal term, so this form keeps
//         Q and R in "per second" units.
//
// Q, QN and R are used through their symmetric parts (x'Qx = x' sym(Q) x).
// Bounds may be +-infinity (or empty vectors, meaning unbounded); the solver
// maps infinite bounds to +-1e20, which Ipopt treats as absent.

#include <memory>
#include <string>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/ocp/path_constraints.h"

namespace nmpc {

struct OptimalControlProblem {
  /// How the control varies between Hermite-Simpson knots (ignored by the
  /// RK4-based methods, which always hold u_k over [t_k, t_{k+1})).
  enum class ControlHold {
    /// Reference Hermite-Simpson: u is linear between knots, the midpoint
    /// control is (u_k + u_{k+1}) / 2 and f_{k+1} uses u_{k+1}.
    kLinear,
    /// u_k is held over [t_k, t_{k+1}) (what a zero-order-hold plant does):
    /// the interval's midpoint control is u_k and its right-end slope is
    /// f(x_{k+1}, u_k, t_{k+1}). See hermite_simpson.h.
    kZeroOrder,
  };

  /// How direct transcription pins x_0 to the measured state.
  enum class InitialState {
    /// nx equality rows  x0_measured - x_0 = 0  (the reference's form).
    kConstraint,
    /// x_0 fixed by its bounds, x0_measured <= x_0 <= x0_measured; Ipopt
    /// then removes it from the problem (fixed_variable_treatment
    /// make_parameter), so there are nx fewer variables and rows.
    kBounds,
  };

  /// The controller's model of the plant; not owned, must outlive the problem.
  const Plant* plant = nullptr;
  /// Number of horizon intervals (N >= 1).
  int N = 10;
  /// Interval length, s (dt > 0).
  double dt = 0.1;
  /// RK4 substeps per interval (direct transcription and direct shooting).
  int nh = 2;  // the scenario default (the reference notebook's)
  /// Stage state weight (nx x nx), terminal state weight, control weight (nu x nu).
  Eigen::MatrixXd Q, QN, R;
  /// State and control bounds (size nx / nu, or empty for unbounded).
  Eigen::VectorXd x_lower, x_upper, u_lower, u_upper;
  /// Control-rate weight (nu x nu, symmetric part used), or empty for none.
  Eigen::MatrixXd R_du;
  /// Nonlinear path constraints (compiled for `plant`), or null for none.
  std::shared_ptr<const PathConstraints> path_constraints;
  /// Impose x_N = xr_N as equality rows (Hermite-Simpson and direct transcription).
  bool terminal_state_constraint = false;
  /// Impose u_N = ur_N as equality rows (Hermite-Simpson only).
  bool terminal_control_constraint = false;
  /// Weight stage terms by dt (see the header comment); false = reference.
  bool dt_weighted = false;
  /// Hermite-Simpson control interpolation.
  ControlHold control_hold = ControlHold::kLinear;
  /// Direct transcription: x_0 by equality rows or by bounds.
  InitialState initial_state = InitialState::kConstraint;

  int num_states() const { return plant ? plant->num_states() : 0; }
  int num_controls() const { return plant ? plant->num_controls() : 0; }

  /// Checks sizes, finiteness and signs; on failure writes a message.
  bool IsValid(std::string* error) const;
};

/// "constraint" / "bounds".
const char* InitialStateName(OptimalControlProblem::InitialState form);
/// Parses "constraint" or "bounds"; returns false for anything else.
[[nodiscard]] bool ParseInitialState(const std::string& name,
                                     OptimalControlProblem::InitialState* form);

/// "linear" / "zero_order".
const char* ControlHoldName(OptimalControlProblem::ControlHold hold);
/// Parses "linear" or "zero_order"; returns false for anything else.
[[nodiscard]] bool ParseControlHold(const std::string& name,
                                    OptimalControlProblem::ControlHold* hold);

}  // namespace nmpc
