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
  Dx_.assign(N_ + 1, Eigen::MatrixXd::Zero(nx_, n));
  work_.resize(N_);
  for (int k = 0; k < N_; ++k) {
    IntervalWork& w = work_[k];
    w.u.setZero(nu_);
    w.x_next.setZero(nx_);
    w.A.setZero(nx_, nx_);
    w.B.setZero(nx_, nu_);
    w.H_step.setZero(nv, nv);
    w.T.setZero(nx_, k * nu_);
    w.C.setZero((k + 1) * nu_, (k + 1) * nu_);
  }
  e_.setZero(nx_);
  rollout_z_.setZero(n);
  rollout_x0_.setZero(nx_);
  H_.setZero(n, n);
  Tq_.setZero(nx_, n);
}

void DirectShooting::Rollout(const ConstVectorRef& z) {
  if (have_rollout_ && rollout_t0_ == t0_ && z == rollout_z_ && x0_ == rollout_x0_) return;
  rollout_z_ = z;
  rollout_x0_ = x0_;
  rollout_t0_ = t0_;
  have_rollout_ = true;
  have_linearization_ = false;
  xs_[0] = x0_;
  for (int k = 0; k < N_; ++k) {
    work_[k].u = z.segment(control_offset(k), nu_);
    steps_[k]->Evaluate(xs_[k], work_[k].u, t0_ + k * dt_, &xs_[k + 1]);
  }
}

void DirectShooting::Linearize() {
  if (have_linearization_) return;
  have_linearization_ = true;
  workers_->ForEach(N_, [this](int k) {
    IntervalWork& w = work_[k];
    steps_[k]->Linearize(xs_[k], w.u, t0_ + k * dt_, &w.x_next, &w.A, &w.B);
  });
}

double DirectShooting::Cost(const ConstVectorRef& z) {
  double J = 0.0;
  for (int k = 0; k <= N_; ++k) J += StateCost(k, xs_[k]);
  for (int k = 0; k < N_; ++k) J += ControlCost(k, z.segment(control_offset(k), nu_));
  return J;
}

void DirectShooting::Adjoint(double scale) {
  e_ = xs_[N_] - X_ref_.row(N_).transpose();
  p_[N_].noalias() = (2.0 * scale) * QN_ * e_;
  for (int k = N_ - 1; k >= 1; --k) {
    e_ = xs_[k] - X_ref_.row(k).transpose();
    p_[k].noalias() = (2.0 * scale * StateStageWeight(k)) * Q_ * e_;
    p_[k].noalias() += work_[k].A.transpose() * p_[k + 1];
  }
}

double DirectShooting::Objective(const ConstVectorRef& z) {
  Rollout(z);
  return Cost(z);
}

void DirectShooting::Gradient(const ConstVectorRef& z, VectorRef gradient) {
  Rollout(z);
  Linearize();
  Adjoint(1.0);
  for (int k = 0; k < N_; ++k) {
    auto g = gradient.segment(control_offset(k), nu_);
    ControlCostGradient(k, z.segment(control_offset(k), nu_), g);
    g.noalias() += work_[k].B.transpose() * p_[k + 1];
  }
}

void DirectShooting::Constraints(const ConstVectorRef&, VectorRef) {}
void DirectShooting::JacobianValues(const ConstVectorRef&, VectorRef) {}

// C_k = M_k' (Hess(p_{k+1}' Phi_k) + 2 w blockdiag(Q [k > 0], R)) M_k over
// the first (k + 1) nu controls (the k = 0 state term is constant: Dx_0 = 0).
void DirectShooting::IntervalHessian(int k, double sigma_f) {
  IntervalWork& w = work_[k];
  if (p_[k + 1].isZero(0.0))
    w.H_step.setZero();
  else
    steps_[k]->WeightedHessian(p_[k + 1], &w.H_step);
  if (k > 0) w.H_step.topLeftCorner(nx_, nx_) += (2.0 * sigma_f * StateStageWeight(k)) * Q_;
  w.H_step.bottomRightCorner(nu_, nu_) += (2.0 * sigma_f * ControlStageWeight()) * R_;
  const int c = k * nu_;
  const auto D = Dx_[k].leftCols(c);
  w.T.noalias() = w.H_step.topLeftCorner(nx_, nx_) * D;
  w.C.topLeftCorner(c, c).noalias() = D.transpose() * w.T;
  w.C.bottomLeftCorner(nu_, c).noalias() = w.H_step.bottomLeftCorner(nu_, nx_) * D;
  w.C.topRightCorner(c, nu_) = w.C.bottomLeftCorner(nu_, c).transpose();
  w.C.bottomRightCorner(nu_, nu_) = w.H_step.bottomRightCorner(nu_, nu_);
}

void DirectShooting::HessianValues(const ConstVectorRef& z, double sigma_f, const ConstVectorRef&,
                                   VectorRef values) {
  Rollout(z);
  Linearize();  // usually done already, by the gradient at this iterate
  Adjoint(sigma_f);
  // Forward sensitivities: Dx_k only has nonzero columns for u_0..u_{k-1}.
  for (int k = 0; k < N_; ++k) {
    const int c = k * nu_;
    if (c > 0) Dx_[k + 1].leftCols(c).noalias() = work_[k].A * Dx_[k].leftCols(c);
    Dx_[k + 1].middleCols(c, nu_) = work_[k].B;
  }
  workers_->ForEach(N_, [this, sigma_f](int k) { IntervalHessian(k, sigma_f); });
  H_.setZero();
  for (int k = 0; k < N_; ++k) {
    const int c = (k + 1) * nu_;
    H_.topLeftCorner(c, c) += work_[k].C;
  }
  {
    const int c = N_ * nu_;
    auto Tq = Tq_.leftCols(c);
    Tq.noalias() = QN_ * Dx_[N_].leftCols(c);
    H_.topLeftCorner(c, c).noalias() += (2.0 * sigma_f) * Dx_[N_].leftCols(c).transpose() * Tq;
  }
  values.setZero();
  hessian_.Add(hess_block_, H_, 1.0, values.data());
}

void DirectShooting::Extract(const Eigen::VectorXd& z, Eigen::MatrixXd* X, Eigen::MatrixXd* U) {
  Rollout(z);
  X->resize(N_ + 1, nx_);
  for (int k = 0; k <= N_; ++k) X->row(k) = xs_[k].transpose();
  U->resize(N_, nu_);
  for (int k = 0; k < N_; ++k) U->row(k) = z.segment(control_offset(k), nu_).transpose();
}

}  // namespace nmpc
