#pragma once
// HermiteSimpson: direct collocation with the compressed Hermite-Simpson
// scheme (Hargraves & Paris, "Direct trajectory optimization using nonlinear
// programming and collocation", J. Guidance 10(4), 1987; Betts 2010, 4.6.6;
// project spec, section 3.4).
//
//   z = [u_0 .. u_N, x_0 .. x_N]                         n = (N+1)(nx+nu)
//   knots t_k = t0 + k h, h = dt; on interval k (k < N), with the interval's
//   end controls u_a, u_b and midpoint control u_c:
//     f_a = f(x_k, u_a, t_k),  f_b = f(x_{k+1}, u_b, t_{k+1})
//     x_c    = (x_k + x_{k+1})/2 + h/8 (f_a - f_b)
//     xdot_c = 3/(2h) (x_{k+1} - x_k) - (f_a + f_b)/4
//     d_k    = f(x_c, u_c, t_k + h/2) - xdot_c
//   control_hold = linear (reference): u_a = u_k, u_b = u_{k+1},
//     u_c = (u_k + u_{k+1})/2.
//   control_hold = zero_order: the plant holds u_k over [t_k, t_{k+1}), so on
//     that interval the true trajectory is smooth and solves xdot = f(x, u_k, t);
//     the cubic Hermite interpolant must therefore use the interval's own
//     one-sided slopes: u_a = u_b = u_c = u_k, i.e. f_b = f(x_{k+1}, u_k, t_{k+1})
//     (the left limit of xdot at t_{k+1}), which differs from the next
//     interval's f(x_{k+1}, u_{k+1}, t_{k+1}). This keeps the scheme's
//     O(h^4) local accuracy for a ZOH plant (the linear hold incurs an O(h)
//     model mismatch). u_N then appears only in the cost and the optional
//     terminal control row.
//
// Constraints, in order (all = 0):
//   c_0 = x0_measured - x_0 (nx);  d_0 .. d_{N-1} (N nx);
//   xr_N - x_N (nx, only if terminal_state_constraint);
//   ur_N - u_N (nu, only if terminal_control_constraint).
// Unlike the reference, the terminal rows are not declared when off (no
// identically-zero rows). Then the path rows (path_rows.h): at the knots,
// and for constraints with at_midpoints at every interval's midpoint
// g(x_c, u_c, t_k + h/2), with x_c above: its Jacobian is g_[x,u] Dy_c, its
// Hessian Dy_c' Hess(mu' g) Dy_c plus the curvature of x_c, which enters as
// +-h/8 g_x' mu in the end points' adjoints (as the defect's does).
// Cost: sum_{k<N} w (x_k-xr_k)'Q(.) + (x_N-xr_N)'QN(.) + sum_{k<=N} w (u_k-ur_k)'R(.)
//
// Derivatives: each defect depends on the interval's local variables
// v = [x_k, x_{k+1}, u_k, (u_{k+1})]. With J_a = [fx fu](a) etc.,
//   dx_c/dv, dxdot_c/dv are linear in J_a, J_b; dd/dv = J_c [dx_c; du_c]/dv - dxdot_c/dv,
// and the Hessian of lambda' d_k is exactly
//   Dy_c' W_c(lambda) Dy_c + P_a' W_a(mu_a) P_a + P_b' W_b(mu_b) P_b,
//   mu_a = lambda/4 + h/8 fx_c' lambda,  mu_b = lambda/4 - h/8 fx_c' lambda,
// where W(mu) = Plant::WeightedHessian and P_a, P_b select the end points.
//
// Evaluation (exact, fewer plant calls): the end-point evaluations are
// "points" p = (x, u, t). With the linear hold the N+1 knots are the points
// (f_b of interval k is f_a of interval k+1), so their first-order data is
// computed once per knot, and their second-order terms once per knot with the
// summed weight mu_p = mu_a(k = p) + mu_b(k = p-1) (the Hessian is linear in
// mu): 2N+1 second-order calls per Hessian instead of 3N. With the zero-order
// hold interval k has its own points (x_k, u_k) and (x_{k+1}, u_k).
// JacobianValues keeps the points' and midpoints' f and Jacobians for the z
// and t0 it was called with; HessianValues at the same z (Ipopt's next call)
// reuses them. Only the rows/columns of W for the variables the plant is
// nonlinear in are used in the products (NonlinearVariables).

#include <vector>

#include "nmpc_sim/ocp/transcription.h"

namespace nmpc {

class HermiteSimpson final : public Transcription {
 public:
  explicit HermiteSimpson(const OptimalControlProblem& problem);

  /// The name it is registered under (transcription_registry.cc).
  static constexpr const char* kMethodName = "hermite_simpson";
  const char* method_name() const override { return kMethodName; }
  double Objective(const ConstVectorRef& z) override;
  void Gradient(const ConstVectorRef& z, VectorRef gradient) override;
  void Constraints(const ConstVectorRef& z, VectorRef constraints) override;
  void JacobianValues(const ConstVectorRef& z, VectorRef values) override;
  void HessianValues(const ConstVectorRef& z, double sigma_f, const ConstVectorRef& lambda,
                     VectorRef values) override;
  /// Defect multipliers shifted one interval (last repeated); the x_0 and
  /// terminal multipliers kept.
  Eigen::VectorXd ShiftConstraintMultipliers(const Eigen::VectorXd& lambda) const override;

 private:
  void Load(const ConstVectorRef& z, int k);  // xa_, xb_, ua_, ub_, uc_ and times
  void Midpoint();                            // xc_, xdc_ from fa_, fb_
  void BuildLocalJacobians();                 // Dyc_ (top rows), Dxdc_ from fxa_.. fub_
  /// Point p's (x, u, t) from z (p < num_points_).
  void LoadPoint(const ConstVectorRef& z, int p, Eigen::VectorXd* x, Eigen::VectorXd* u,
                 double* t) const;
  int PointA(int k) const { return linear_ ? k : 2 * k; }
  int PointB(int k) const { return linear_ ? k + 1 : 2 * k + 1; }
  /// f and [fx fu] at every point and every midpoint for z (cached per z, t0).
  void FirstOrder(const ConstVectorRef& z);
  /// xc_, uc_, tc_ of interval k from the cached first-order data, and Dyc_.
  void MidpointFromCache(const ConstVectorRef& z, int k);
  /// fxa_.. fub_ from the cached point Jacobians of interval k.
  void LoadEndJacobians(int k);

  bool linear_;
  int nl_, lu0_, lub_;
  double h_;
  int terminal_x_row_ = -1, terminal_u_row_ = -1;
  int jac_x0_ = -1, jac_terminal_x_ = -1, jac_terminal_u_ = -1;
  std::vector<int> jac_defect_, hess_interval_, hess_state_, hess_control_;
  std::vector<int> ia_, ib_;    // local indices of the end points' (x, u)
  std::vector<int> nonlinear_;  // plant variables (indices into [x; u]) f is nonlinear in
  double ta_ = 0, tb_ = 0, tc_ = 0;
  Eigen::VectorXd xa_, xb_, ua_, ub_, uc_, xc_, xdc_, fa_, fb_, fc_, we_, lam_, mua_, mub_, xp_,
      up_;
  Eigen::MatrixXd fxa_, fua_, fxb_, fub_, fxc_, fuc_, Ja_, Jb_, Jc_, Wa_, Wb_, Wc_;
  Eigen::MatrixXd Dyc_, Dxdc_, Ddef_, Hl_, T_, identity_x_, identity_u_, Ws_, Ds_;
  // First-order cache (FirstOrder): per point and per interval's midpoint.
  int num_points_ = 0;
  bool cache_valid_ = false;
  double cache_t0_ = 0.0;
  Eigen::VectorXd cache_z_;
  std::vector<Eigen::VectorXd> fp_, fmid_, mup_;
  std::vector<Eigen::MatrixXd> Jp_, Jmid_;
  // Path constraints at the midpoints.
  std::vector<int> jac_path_mid_;        // per path entry (-1 for knot entries)
  std::vector<Eigen::VectorXd> path_w_;  // per interval: g_x' mu of its midpoint rows
  Eigen::MatrixXd path_local_, path_T_, path_Hl_;
};

}  // namespace nmpc
