#include "nmpc_sim/ocp/direct_transcription.h"

#include <stdexcept>

namespace nmpc {

DirectTranscription::DirectTranscription(const OptimalControlProblem& problem)
    : Transcription(problem, problem.N, problem.N + 1) {
  if (problem.terminal_control_constraint)
    throw std::invalid_argument(
        "direct_transcription has no terminal control u_N; terminal_control_constraint must be "
        "false");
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
    jac_terminal_ = jacobian_.AddBlock(IndexRange(rows, nx_), IndexRange(state_offset(N_), nx_), diag);
    rows += nx_;
  }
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
  FinalizeStructures(rows);

  x_.setZero(nx_);
  u_.setZero(nu_);
  x_next_.setZero(nx_);
  lambda_k_.setZero(nx_);
  A_.setZero(nx_, nx_);
  B_.setZero(nx_, nu_);
  identity_ = Eigen::MatrixXd::Identity(nx_, nx_);
  H_step_.setZero(nx_ + nu_, nx_ + nu_);
  H_local_.setZero(nx_ + nu_, nx_ + nu_);
}

void DirectTranscription::LoadInterval(const ConstVectorRef& z, int k) {
  x_ = z.segment(state_offset(k), nx_);
  u_ = z.segment(control_offset(k), nu_);
}

double DirectTranscription::Objective(const ConstVectorRef& z) {
  double J = 0.0;
  for (int k = 0; k <= N_; ++k) J += StateCost(k, z.segment(state_offset(k), nx_));
  for (int k = 0; k < N_; ++k) J += ControlCost(k, z.segment(control_offset(k), nu_));
  return J;
}

void DirectTranscription::Gradient(const ConstVectorRef& z, VectorRef gradient) {
  for (int k = 0; k <= N_; ++k)
    StateCostGradient(k, z.segment(state_offset(k), nx_), gradient.segment(state_offset(k), nx_));
  for (int k = 0; k < N_; ++k)
    ControlCostGradient(k, z.segment(control_offset(k), nu_),
                        gradient.segment(control_offset(k), nu_));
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
    LoadInterval(z, k);
    steps_[k]->Evaluate(x_, u_, t0_ + k * dt_, &x_next_);
    c.segment(defect_row0_ + k * nx_, nx_) = z.segment(state_offset(k + 1), nx_) - x_next_;
  }
  if (terminal_row_ >= 0)
    c.segment(terminal_row_, nx_) = X_ref_.row(N_).transpose() - z.segment(state_offset(N_), nx_);
}

void DirectTranscription::JacobianValues(const ConstVectorRef& z, VectorRef values) {
  values.setZero();
  double* v = values.data();
  if (jac_x0_ >= 0) jacobian_.Add(jac_x0_, identity_, -1.0, v);
  for (int k = 0; k < N_; ++k) {
    LoadInterval(z, k);
    steps_[k]->Linearize(x_, u_, t0_ + k * dt_, &x_next_, &A_, &B_);
    jacobian_.Add(jac_next_[k], identity_, 1.0, v);
    jacobian_.Add(jac_x_[k], A_, -1.0, v);
    jacobian_.Add(jac_u_[k], B_, -1.0, v);
  }
  if (jac_terminal_ >= 0) jacobian_.Add(jac_terminal_, identity_, -1.0, v);
}

void DirectTranscription::HessianValues(const ConstVectorRef& z, double sigma_f,
                                        const ConstVectorRef& lambda, VectorRef values) {
  values.setZero();
  double* v = values.data();
  for (int k = 0; k <= N_; ++k)
    hessian_.Add(hess_state_[k], StateWeight(k), 2.0 * sigma_f * StateStageWeight(k), v);
  for (int k = 0; k < N_; ++k)
    hessian_.Add(hess_control_[k], R_, 2.0 * sigma_f * ControlStageWeight(), v);
  for (int k = 0; k < N_; ++k) {
    lambda_k_ = lambda.segment(defect_row0_ + k * nx_, nx_);
    if (lambda_k_.isZero(0.0)) continue;
    LoadInterval(z, k);
    steps_[k]->Linearize(x_, u_, t0_ + k * dt_, &x_next_, &A_, &B_);
    steps_[k]->WeightedHessian(lambda_k_, &H_step_);  // over [x_k; u_k]
    // Reorder to the block's variable order [u_k; x_k].
    H_local_.topLeftCorner(nu_, nu_) = H_step_.bottomRightCorner(nu_, nu_);
    H_local_.bottomRightCorner(nx_, nx_) = H_step_.topLeftCorner(nx_, nx_);
    H_local_.bottomLeftCorner(nx_, nu_) = H_step_.topRightCorner(nx_, nu_);
    H_local_.topRightCorner(nu_, nx_) = H_step_.bottomLeftCorner(nu_, nx_);
    hessian_.Add(hess_interval_[k], H_local_, -1.0, v);
  }
}

Eigen::VectorXd DirectTranscription::ShiftConstraintMultipliers(const Eigen::VectorXd& lambda) const {
  Eigen::VectorXd out = lambda;
  if (x0_by_bounds_) {  // rows k = 0..N-1 are the defects c_{k+1}
    for (int k = 0; k + 1 < N_; ++k) out.segment(k * nx_, nx_) = lambda.segment((k + 1) * nx_, nx_);
    return out;
  }
  if (N_ >= 1) out.head(nx_) = -lambda.segment(nx_, nx_);
  for (int k = 1; k < N_; ++k) out.segment(k * nx_, nx_) = lambda.segment((k + 1) * nx_, nx_);
  return out;
}

}  // namespace nmpc
