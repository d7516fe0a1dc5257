#pragma once
// DirectTranscription: multiple-shooting style transcription with RK4
// intervals (project spec, section 3.2; Betts 2010, section 4.5).
//
//   z = [u_0 .. u_{N-1}, x_0 .. x_N]                       n = N nu + (N+1) nx
//   c_0     = x0_measured - x_0                            (nx rows)
//   c_{k+1} = x_{k+1} - Phi(x_k, u_k, t0 + k dt), k < N     (nx rows each)
// With initial_state: bounds there is no c_0 (the defect rows start at row
// 0) and x_0 is fixed by x0_measured <= x_0 <= x0_measured instead.
//   [c_T    = xr_N - x_N  if terminal_state_constraint]    (nx rows)
//   J = sum_{k<N} w (x_k-xr_k)'Q(x_k-xr_k) + (x_N-xr_N)'QN(x_N-xr_N)
//     + sum_{k<N} w (u_k-ur_k)'R(u_k-ur_k)
//
// Phi is nh RK4 substeps (Rk4Step). Jacobian blocks per interval: +I on
// x_{k+1}, -A_k on x_k, -B_k on u_k. Hessian blocks: the dense (u_k, x_k)
// block of -lambda_{k+1}' Phi (exact, by the stage-adjoint formula of
// rk4_step.h) plus the cost's Q, QN, R blocks. terminal_control_constraint
// is rejected (DT has no u_N).
//
// The intervals' step derivatives are independent: JacobianValues and
// HessianValues evaluate them on the transcription's IntervalWorkers, each
// interval writing only its own value slots.

#include <memory>
#include <vector>

#include "nmpc_sim/ocp/rk4_step.h"
#include "nmpc_sim/ocp/transcription.h"

namespace nmpc {

// Not final: a registration may reuse it under another name and capabilities
// (tests/unit/test_registry_dummies.cc).
class DirectTranscription : public Transcription {
 public:
  explicit DirectTranscription(const OptimalControlProblem& problem);

  /// The name it is registered under (transcription_registry.cc).
  static constexpr const char* kMethodName = "direct_transcription";
  const char* method_name() const override { return kMethodName; }
  double Objective(const ConstVectorRef& z) override;
  void Gradient(const ConstVectorRef& z, VectorRef gradient) override;
  void Constraints(const ConstVectorRef& z, VectorRef constraints) override;
  void JacobianValues(const ConstVectorRef& z, VectorRef values) override;
  void HessianValues(const ConstVectorRef& z, double sigma_f, const ConstVectorRef& lambda,
                     VectorRef values) override;
  /// lambda_0 <- -lambda_1 (the x_0 row has the opposite sign of the defect
  /// rows, whose multipliers are the costates), lambda_k <- lambda_{k+1},
  /// the last defect and terminal multipliers repeated.
  Eigen::VectorXd ShiftConstraintMultipliers(const Eigen::VectorXd& lambda) const override;
  /// The problem's bounds, and x_0 = x0_measured with initial_state: bounds.
  void VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const override;

 private:
  // One interval's workspace (intervals may be evaluated concurrently).
  struct IntervalWork {
    Eigen::VectorXd x, u, x_next, lambda;
    Eigen::MatrixXd A, B, H_step, H_local;
  };
  void LoadInterval(const ConstVectorRef& z, int k);  // work_[k].x, .u <- x_k, u_k
  // Interval k's blocks, with the plant workspace of the running thread's slot.
  void IntervalJacobian(const ConstVectorRef& z, int k, PlantWorkspace& ws, double* values);
  void IntervalHessian(const ConstVectorRef& z, const ConstVectorRef& lambda, int k,
                       PlantWorkspace& ws, double* values);

  std::vector<std::unique_ptr<Rk4Step>> steps_;
  bool x0_by_bounds_ = false;
  int defect_row0_ = 0;  // row of the first defect c_1 (nx, or 0 with x_0 by bounds)
  int terminal_row_ = -1;
  // Jacobian blocks
  int jac_x0_ = -1, jac_terminal_ = -1;
  std::vector<int> jac_next_, jac_x_, jac_u_;
  // Hessian blocks
  std::vector<int> hess_interval_;  // over [u_k, x_k]
  std::vector<int> hess_state_;     // Q (or QN) on x_k, k = 0..N
  std::vector<int> hess_control_;   // R on u_k
  // workspace
  std::vector<IntervalWork> work_;  // per interval
  Eigen::MatrixXd identity_;
};

}  // namespace nmpc
