#include "nmpc_sim/ocp/direct_transcription.h"

#include "nmpc_sim/ocp/transcription_registry.h"

#include <stdexcept>

namespace nmpc {

DirectTranscription::DirectTranscription(const OptimalControlProblem& problem)
    : Transcription(problem, problem.N, problem.N + 1) {
  RequireSupported(kMethodName, problem);
  for (int k = 0; k < N_; ++k) steps_.push_back(std::make_unique<Rk4Step>(plant_, dt_, problem.nh));
  const Eigen::Array<bool, -1, -1> diag = NonzeroMask(Eigen::MatrixXd::Identity(nx_, nx_));
  x0_by_bounds_ = problem.initial_state == OptimalControlProblem::InitialState::kBounds;
  int rows = 0;
  if (!x0_by_bounds_) {
    jac_x0_ = jacobian_.AddBlock(IndexRange(0, nx_), IndexRange(state_offset(0), nx_), diag);
    rows += nx_;
  }
  defect_row0_ = rows;
  for (int k = 0; k < N_; ++k) {
    const std::vector<int> r = IndexRange(rows, nx_);
    jac_next_.push_back(jacobian_.AddBlock(r, IndexRange(state_offset(k + 1), nx_), diag));
    jac_x_.push_back(jacobian_.AddBlock(r, IndexRange(state_offset(k), nx_)));
    jac_u_.push_back(jacobian_.AddBlock(r, IndexRange(control_offset(k), nu_)));
    rows += nx_;
  }
  if (problem.terminal_state_constraint) {
    terminal_row_ = rows;
    jac_terminal_ =
        jacobian_.AddBlock(IndexRange(rows, nx_), IndexRange(state_offset(N_), nx_), diag);
    rows += nx_;
  }
  RegisterSlackBlocks(rows);
  RegisterKnotPathBlocks();
  rows += num_path_rows();
  for (int k = 0; k < N_; ++k) {
    std::vector<int> vars = IndexRange(control_offset(k), nu_);
    const std::vector<int> xs = IndexRange(state_offset(k), nx_);
    vars.insert(vars.end(), xs.begin(), xs.end());
    hess_interval_.push_back(hessian_.AddBlock(vars, vars));
  }
  for (int k = 0; k <= N_; ++k) {
    const std::vector<int> xs = IndexRange(state_offset(k), nx_);
    hess_state_.push_back(hessian_.AddBlock(xs, xs, NonzeroMask(StateWeight(k))));
  }
  for (int k = 0; k < N_; ++k) {
    const std::vector<int> us = IndexRange(control_offset(k), nu_);
    hess_control_.push_back(hessian_.AddBlock(us, us, NonzeroMask(R_)));
  }
  RegisterRateBlocks();
  FinalizeStructures(rows);

  work_.resize(N_);
  for (IntervalWork& w : work_) {
    w.x.setZero(nx_);
    w.u.setZero(nu_);
    w.x_next.setZero(nx_);
    w.lambda.setZero(nx_);
    w.A.setZero(nx_, nx_);
    w.B.setZero(nx_, nu_);
    w.H_step.setZero(nx_ + nu_, nx_ + nu_);
    w.H_local.setZero(nx_ + nu_, nx_ + nu_);
  }
  identity_ = Eigen::MatrixXd::Identity(nx_, nx_);
}

void DirectTranscription::LoadInterval(const ConstVectorRef& z, int k) {
  work_[k].x = z.segment(state_offset(k), nx_);
  work_[k].u = z.segment(control_offset(k), nu_);
}

double DirectTranscription::Objective(const ConstVectorRef& z) {
  double J = 0.0;
  for (int k = 0; k <= N_; ++k) J += StateCost(k, z.segment(state_offset(k), nx_));
  for (int k = 0; k < N_; ++k) J += ControlCost(k, z.segment(control_offset(k), nu_));
  return J + ExtraObjective(z);
}

void DirectTranscription::Gradient(const ConstVectorRef& z, VectorRef gradient) {
  for (int k = 0; k <= N_; ++k)
    StateCostGradient(k, z.segment(state_offset(k), nx_), gradient.segment(state_offset(k), nx_));
  for (int k = 0; k < N_; ++k)
    ControlCostGradient(k, z.segment(control_offset(k), nu_),
                        gradient.segment(control_offset(k), nu_));
  ExtraGradient(z, gradient);
}

void DirectTranscription::VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  Transcription::VariableBounds(lower, upper);
  if (!x0_by_bounds_) return;
  lower->segment(state_offset(0), nx_) = x0_;
  upper->segment(state_offset(0), nx_) = x0_;
}

void DirectTranscription::Constraints(const ConstVectorRef& z, VectorRef c) {
  if (!x0_by_bounds_) c.head(nx_) = x0_ - z.segment(state_offset(0), nx_);
  for (int k = 0; k < N_; ++k) {
    IntervalWork& w = work_[k];
    LoadInterval(z, k);
    steps_[k]->Evaluate(*workspaces_[0], w.x, w.u, t0_ + k * dt_, &w.x_next);
    c.segment(defect_row0_ + k * nx_, nx_) = z.segment(state_offset(k + 1), nx_) - w.x_next;
  }
  if (terminal_row_ >= 0)
    c.segment(terminal_row_, nx_) = X_ref_.row(N_).transpose() - z.segment(state_offset(N_), nx_);
  KnotPathConstraints(z, c);
}

void DirectTranscription::JacobianValues(const ConstVectorRef& z, VectorRef values) {
  values.setZero();
  double* v = values.data();
  if (jac_x0_ >= 0) jacobian_.Add(jac_x0_, identity_, -1.0, v);
  workers_->ForEach(N_, [&](int k, int slot) { IntervalJacobian(z, k, *workspaces_[slot], v); });
  if (jac_terminal_ >= 0) jacobian_.Add(jac_terminal_, identity_, -1.0, v);
  KnotPathJacobian(z, v);
}

// Interval k's blocks are the defect rows c_{k+1}: no other interval's.
void DirectTranscription::IntervalJacobian(const ConstVectorRef& z, int k, PlantWorkspace& ws,
                                           double* v) {
  IntervalWork& w = work_[k];
  LoadInterval(z, k);
  steps_[k]->Linearize(ws, w.x, w.u, t0_ + k * dt_, &w.x_next, &w.A, &w.B);
  jacobian_.Add(jac_next_[k], identity_, 1.0, v);
  jacobian_.Add(jac_x_[k], w.A, -1.0, v);
  jacobian_.Add(jac_u_[k], w.B, -1.0, v);
}

void DirectTranscription::HessianValues(const ConstVectorRef& z, double sigma_f,
                                        const ConstVectorRef& lambda, VectorRef values) {
  values.setZero();
  double* v = values.data();
  for (int k = 0; k <= N_; ++k)
    hessian_.Add(hess_state_[k], StateWeight(k), 2.0 * sigma_f * StateStageWeight(k), v);
  for (int k = 0; k < N_; ++k)
    hessian_.Add(hess_control_[k], R_, 2.0 * sigma_f * ControlStageWeight(), v);
  // After the cost blocks, as each entry's additions must keep their order.
  workers_->ForEach(N_,
                    [&](int k, int slot) { IntervalHessian(z, lambda, k, *workspaces_[slot], v); });
  RateHessian(sigma_f, v);
  SlackHessian(sigma_f, v);
  KnotPathHessian(z, lambda, v);
}

// Interval k's block is over (u_k, x_k): no other interval's variables.
void DirectTranscription::IntervalHessian(const ConstVectorRef& z, const ConstVectorRef& lambda,
                                          int k, PlantWorkspace& ws, double* v) {
  IntervalWork& w = work_[k];
  w.lambda = lambda.segment(defect_row0_ + k * nx_, nx_);
  if (w.lambda.isZero(0.0)) return;
  LoadInterval(z, k);
  steps_[k]->WeightedHessian(ws, w.x, w.u, t0_ + k * dt_, w.lambda, &w.H_step);  // over [x_k; u_k]
  // Reorder to the block's variable order [u_k; x_k].
  w.H_local.topLeftCorner(nu_, nu_) = w.H_step.bottomRightCorner(nu_, nu_);
  w.H_local.bottomRightCorner(nx_, nx_) = w.H_step.topLeftCorner(nx_, nx_);
  w.H_local.bottomLeftCorner(nx_, nu_) = w.H_step.topRightCorner(nx_, nu_);
  w.H_local.topRightCorner(nu_, nx_) = w.H_step.bottomLeftCorner(nu_, nx_);
  hessian_.Add(hess_interval_[k], w.H_local, -1.0, v);
}

Eigen::VectorXd DirectTranscription::ShiftConstraintMultipliers(
    const Eigen::VectorXd& lambda) const {
  Eigen::VectorXd out = lambda;
  if (x0_by_bounds_) {  // rows k = 0..N-1 are the defects c_{k+1}
    for (int k = 0; k + 1 < N_; ++k) out.segment(k * nx_, nx_) = lambda.segment((k + 1) * nx_, nx_);
    ShiftPathMultipliers(lambda, &out);
    return out;
  }
  if (N_ >= 1) out.head(nx_) = -lambda.segment(nx_, nx_);
  for (int k = 1; k < N_; ++k) out.segment(k * nx_, nx_) = lambda.segment((k + 1) * nx_, nx_);
  ShiftPathMultipliers(lambda, &out);
  return out;
}

}  // namespace nmpc
