#include "nmpc_sim/ocp/direct_shooting.h"

#include <stdexcept>

namespace nmpc {

DirectShooting::DirectShooting(const OptimalControlProblem& problem)
    : Transcription(problem, problem.N, 0) {
  if (problem.terminal_state_constraint || problem.terminal_control_constraint)
    throw std::invalid_argument("direct_shooting has no constraints; terminal constraints must be off");
  const int n = num_variables(), nv = nx_ + nu_;
  for (int k = 0; k < N_; ++k) steps_.push_back(std::make_unique<Rk4Step>(plant_, dt_, problem.nh));
  const std::vector<int> all = IndexRange(0, n);
  hess_block_ = hessian_.AddBlock(all, all);
  FinalizeStructures(0);

  xs_.assign(N_ + 1, Eigen::VectorXd::Zero(nx_));
  p_.assign(N_ + 1, Eigen::VectorXd::Zero(nx_));
  A_.assign(N_, Eigen::MatrixXd::Zero(nx_, nx_));
  B_.assign(N_, Eigen::MatrixXd::Zero(nx_, nu_));
  Dx_.assign(N_ + 1, Eigen::MatrixXd::Zero(nx_, n));
  u_.setZero(nu_);
  e_.setZero(nx_);
  H_.setZero(n, n);
  H_step_.setZero(nv, nv);
  M_.setZero(nv, n);
  T_.setZero(nv, n);
}

void DirectShooting::Rollout(const ConstVectorRef& z, bool linearize) {
  xs_[0] = x0_;
  for (int k = 0; k < N_; ++k) {
    u_ = z.segment(control_offset(k), nu_);
    if (linearize)
      steps_[k]->Linearize(xs_[k], u_, t0_ + k * dt_, &xs_[k + 1], &A_[k], &B_[k]);
    else
      steps_[k]->Evaluate(xs_[k], u_, t0_ + k * dt_, &xs_[k + 1]);
  }
}

double DirectShooting::Cost(const ConstVectorRef& z) {
  double J = 0.0;
  for (int k = 0; k <= N_; ++k) J += StateCost(k, xs_[k]);
  for (int k = 0; k < N_; ++k) J += ControlCost(k, z.segment(control_offset(k), nu_));
  return J;
}

void DirectShooting::Adjoint(const ConstVectorRef& /*z*/, double scale) {
  e_ = xs_[N_] - X_ref_.row(N_).transpose();
  p_[N_].noalias() = (2.0 * scale) * QN_ * e_;
  for (int k = N_ - 1; k >= 1; --k) {
    e_ = xs_[k] - X_ref_.row(k).transpose();
    p_[k].noalias() = (2.0 * scale * StateStageWeight(k)) * Q_ * e_;
    p_[k].noalias() += A_[k].transpose() * p_[k + 1];
  }
}

double DirectShooting::Objective(const ConstVectorRef& z) {
  Rollout(z, false);
  return Cost(z);
}

void DirectShooting::Gradient(const ConstVectorRef& z, VectorRef gradient) {
  Rollout(z, true);
  Adjoint(z, 1.0);
  for (int k = 0; k < N_; ++k) {
    auto g = gradient.segment(control_offset(k), nu_);
    ControlCostGradient(k, z.segment(control_offset(k), nu_), g);
    g.noalias() += B_[k].transpose() * p_[k + 1];
  }
}

void DirectShooting::Constraints(const ConstVectorRef&, VectorRef) {}
void DirectShooting::JacobianValues(const ConstVectorRef&, VectorRef) {}

void DirectShooting::HessianValues(const ConstVectorRef& z, double sigma_f, const ConstVectorRef&,
                                   VectorRef values) {
  Rollout(z, true);
  Adjoint(z, sigma_f);
  // Forward sensitivities: Dx_k only has nonzero columns for u_0..u_{k-1}.
  for (int k = 0; k < N_; ++k) {
    const int c = k * nu_;
    if (c > 0) Dx_[k + 1].leftCols(c).noalias() = A_[k] * Dx_[k].leftCols(c);
    Dx_[k + 1].middleCols(c, nu_) = B_[k];
  }
  // One product per interval: M_k' (Hess(p_{k+1}' Phi_k) + 2 w blockdiag(Q, R)) M_k
  // (the k = 0 state term is constant: Dx_0 = 0), then the terminal term.
  H_.setZero();
  for (int k = 0; k < N_; ++k) {
    const int c = (k + 1) * nu_;
    if (p_[k + 1].isZero(0.0))
      H_step_.setZero();
    else
      steps_[k]->WeightedHessian(p_[k + 1], &H_step_);
    if (k > 0) H_step_.topLeftCorner(nx_, nx_) += (2.0 * sigma_f * StateStageWeight(k)) * Q_;
    H_step_.bottomRightCorner(nu_, nu_) += (2.0 * sigma_f * ControlStageWeight()) * R_;
    M_.topRows(nx_).leftCols(c) = Dx_[k].leftCols(c);
    M_.bottomRows(nu_).leftCols(c).setZero();
    M_.bottomRows(nu_).middleCols(k * nu_, nu_).setIdentity();
    auto T = T_.leftCols(c);
    T.noalias() = H_step_ * M_.leftCols(c);
    H_.topLeftCorner(c, c).noalias() += M_.leftCols(c).transpose() * T;
  }
  {
    const int c = N_ * nu_;
    auto Tq = T_.topRows(nx_).leftCols(c);
    Tq.noalias() = QN_ * Dx_[N_].leftCols(c);
    H_.topLeftCorner(c, c).noalias() += (2.0 * sigma_f) * Dx_[N_].leftCols(c).transpose() * Tq;
  }
  values.setZero();
  hessian_.Add(hess_block_, H_, 1.0, values.data());
}

void DirectShooting::Extract(const Eigen::VectorXd& z, Eigen::MatrixXd* X, Eigen::MatrixXd* U) {
  Rollout(z, false);
  X->resize(N_ + 1, nx_);
  for (int k = 0; k <= N_; ++k) X->row(k) = xs_[k].transpose();
  U->resize(N_, nu_);
  for (int k = 0; k < N_; ++k) U->row(k) = z.segment(control_offset(k), nu_).transpose();
}

}  // namespace nmpc
