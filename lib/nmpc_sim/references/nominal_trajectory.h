#pragma once
// A nominal trajectory x0(t), u0(t) through knots (t_k, x_k, u_k), k = 0..N.
//
// Interpolation on [t_k, t_{k+1}], h = t_{k+1} - t_k, s = (t - t_k) / h:
//   linear:  x(t) = (1 - s) x_k + s x_{k+1},  xdot(t) = (x_{k+1} - x_k) / h.
//            The derivative jumps at interior knots; there the right segment's
//            slope is used (xdot is right-continuous), and at t_N the last
//            segment's slope (the only one in range).
//   cubic:   cubic Hermite in the states with the knot derivatives f_k:
//              x(t) = h00(s) x_k + h h10(s) f_k + h01(s) x_{k+1} + h h11(s) f_{k+1},
//              h00 = 2s^3 - 3s^2 + 1, h10 = s^3 - 2s^2 + s, h01 = -2s^3 + 3s^2,
//              h11 = s^3 - s^2,
//            which is C^1 and the interpolant Hermite-Simpson collocation
//            implies (Betts, Practical Methods for Optimal Control, 2nd ed.,
//            2010, sec. 4.6.6; Kelly, SIAM Review 59, 2017, sec. 4.4); its
//            value at the midpoint is (x_k + x_{k+1})/2 + h (f_k - f_{k+1})/8.
//            With one-sided knot derivatives (a zero-order-hold plan, below)
//            segment k uses f_k from the right and f_{k+1} from the left.
// Controls (the plan's own control parameterisation):
//   linear:     u(t) = (1 - s) u_k + s u_{k+1} (Hermite-Simpson's default,
//               u_c = (u_k + u_{k+1}) / 2);
//   zero_order: u(t) = u_k on [t_k, t_{k+1}) and u_N at t_N (right-continuous;
//               the left limit at t_k is u_{k-1}), as direct transcription,
//               direct shooting and Hermite-Simpson with control_hold:
//               zero_order hold the control over each interval. The true
//               trajectory's derivative then jumps at the knots: from the
//               left it is f(x_k, u_{k-1}, t_k), from the right
//               f(x_k, u_k, t_k), and the cubic interpolant uses both
//               (FromCollocation computes them).
// Outside the knots the trajectory is held: for t > t_N, x = x_N, u = u_N and
// xdot = 0; for t < t_0, x = x_0, u = u_0 and xdot = 0 (as the acrobot
// notebook's nominal, spec section 6). A single knot gives a constant
// trajectory (xdot = 0).
//
// It is also a Reference (State / Control), so it can serve as the desired
// trajectory of a controller.

#include <string>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/references/reference.h"

namespace nmpc {

enum class NominalInterpolation {
  kLinear,  ///< piecewise linear states and controls
  kCubic,   ///< cubic Hermite states (needs knot derivatives)
};

/// How the controls vary between knots.
enum class NominalControl {
  kLinear,     ///< piecewise linear
  kZeroOrder,  ///< u_k held over [t_k, t_{k+1})
};

/// "linear" / "cubic" and back; ParseNominalInterpolation throws
/// std::invalid_argument for another name.
const char* NominalInterpolationName(NominalInterpolation interpolation);
NominalInterpolation ParseNominalInterpolation(const std::string& name);
/// "linear" / "zero_order".
const char* NominalControlName(NominalControl control);

class NominalTrajectory final : public Reference {
 public:
  /// times: N+1 strictly increasing finite knot times (N >= 0); states:
  /// (N+1) x nx; controls: (N+1) x nu (nu may be 0); state_derivatives:
  /// (N+1) x nx knot derivatives from the right, required for kCubic and
  /// ignored (may be empty) for kLinear; left_state_derivatives: the same
  /// from the left (row 0 unused), empty meaning equal to the right ones.
  /// Throws std::invalid_argument on bad input.
  NominalTrajectory(const Eigen::VectorXd& times, const Eigen::MatrixXd& states,
                    const Eigen::MatrixXd& controls,
                    NominalInterpolation interpolation = NominalInterpolation::kLinear,
                    const Eigen::MatrixXd& state_derivatives = Eigen::MatrixXd(),
                    NominalControl control = NominalControl::kLinear,
                    const Eigen::MatrixXd& left_state_derivatives = Eigen::MatrixXd());

  /// A cubic-Hermite trajectory whose knot derivatives are the plant's:
  /// f(x_k, u_k, t_k) (and, for a zero-order control, f(x_k, u_{k-1}, t_k)
  /// from the left), e.g. for a collocation or RK4 solution.
  static NominalTrajectory FromCollocation(const Plant& plant, const Eigen::VectorXd& times,
                                           const Eigen::MatrixXd& states,
                                           const Eigen::MatrixXd& controls,
                                           NominalControl control = NominalControl::kLinear);

  int num_states() const override { return static_cast<int>(states_.cols()); }
  int num_controls() const override { return static_cast<int>(controls_.cols()); }
  bool has_state() const override { return true; }
  bool has_control() const override { return controls_.cols() > 0; }
  void State(double t, Eigen::VectorXd* x) const override;
  void Control(double t, Eigen::VectorXd* u) const override;
  /// d/dt of State(t) (see the knot conventions above).
  void StateDerivative(double t, Eigen::VectorXd* xdot) const;
  /// State, derivative and control in one lookup (any pointer may be null).
  /// With left_limit, xdot at a knot t_k is the limit from t < t_k (the left
  /// segment's slope for a linear trajectory, 0 at t_0), as an integration
  /// backward in time from t_k needs; x and u are continuous either way.
  void Evaluate(double t, Eigen::VectorXd* x, Eigen::VectorXd* xdot, Eigen::VectorXd* u,
                bool left_limit = false) const;

  int num_knots() const { return static_cast<int>(times_.size()); }
  double start_time() const { return times_(0); }
  double end_time() const { return times_(times_.size() - 1); }
  NominalInterpolation interpolation() const { return interpolation_; }
  NominalControl control() const { return control_; }
  const Eigen::VectorXd& times() const { return times_; }
  const Eigen::MatrixXd& states() const { return states_; }
  const Eigen::MatrixXd& controls() const { return controls_; }
  /// Knot derivatives from the right (empty for a linear trajectory built
  /// without them) and from the left.
  const Eigen::MatrixXd& state_derivatives() const { return state_derivatives_; }
  const Eigen::MatrixXd& left_state_derivatives() const { return left_state_derivatives_; }

 private:
  // Segment k and local coordinate s in [0, 1] for t in [t_0, t_N]; returns
  // false (hold) outside, with k = 0 or N. At an interior knot the right
  // segment is used, or the left one with left_limit (then t_0 is a hold).
  bool Locate(double t, bool left_limit, int* k, double* s) const;

  Eigen::VectorXd times_;
  Eigen::MatrixXd states_, controls_, state_derivatives_, left_state_derivatives_;
  NominalInterpolation interpolation_;
  NominalControl control_;
};

}  // namespace nmpc
