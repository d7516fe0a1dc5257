#include "nmpc_sim/ocp/hermite_simpson.h"

namespace nmpc {

HermiteSimpson::HermiteSimpson(const OptimalControlProblem& problem)
    : Transcription(problem, problem.N + 1, problem.N + 1),
      linear_(problem.control_hold == OptimalControlProblem::ControlHold::kLinear),
      h_(problem.dt) {
  const int nv = nx_ + nu_;
  nl_ = 2 * nx_ + (linear_ ? 2 : 1) * nu_;
  lu0_ = 2 * nx_;
  lub_ = linear_ ? lu0_ + nu_ : lu0_;
  for (int i = 0; i < nx_; ++i) {
    ia_.push_back(i);
  }
  for (int i = 0; i < nu_; ++i) ia_.push_back(lu0_ + i);
  for (int i = 0; i < nx_; ++i) ib_.push_back(nx_ + i);
  for (int i = 0; i < nu_; ++i) ib_.push_back(lub_ + i);

  const Eigen::Array<bool, -1, -1> diag_x = NonzeroMask(Eigen::MatrixXd::Identity(nx_, nx_));
  const Eigen::Array<bool, -1, -1> diag_u = NonzeroMask(Eigen::MatrixXd::Identity(nu_, nu_));
  int rows = 0;
  jac_x0_ = jacobian_.AddBlock(IndexRange(0, nx_), IndexRange(state_offset(0), nx_), diag_x);
  rows += nx_;
  for (int k = 0; k < N_; ++k) {
    std::vector<int> vars = IndexRange(state_offset(k), 2 * nx_);  // x_k, x_{k+1} are adjacent
    const int nuk = linear_ ? 2 * nu_ : nu_;                        // u_k (, u_{k+1}) adjacent
    const std::vector<int> us = IndexRange(control_offset(k), nuk);
    vars.insert(vars.end(), us.begin(), us.end());
    jac_defect_.push_back(jacobian_.AddBlock(IndexRange(rows, nx_), vars));
    hess_interval_.push_back(hessian_.AddBlock(vars, vars));
    rows += nx_;
  }
  if (problem.terminal_state_constraint) {
    terminal_x_row_ = rows;
    jac_terminal_x_ =
        jacobian_.AddBlock(IndexRange(rows, nx_), IndexRange(state_offset(N_), nx_), diag_x);
    rows += nx_;
  }
  if (problem.terminal_control_constraint) {
    terminal_u_row_ = rows;
    jac_terminal_u_ =
        jacobian_.AddBlock(IndexRange(rows, nu_), IndexRange(control_offset(N_), nu_), diag_u);
    rows += nu_;
  }
  for (int k = 0; k <= N_; ++k) {
    const std::vector<int> xs = IndexRange(state_offset(k), nx_);
    hess_state_.push_back(hessian_.AddBlock(xs, xs, NonzeroMask(StateWeight(k))));
    const std::vector<int> us = IndexRange(control_offset(k), nu_);
    hess_control_.push_back(hessian_.AddBlock(us, us, NonzeroMask(R_)));
  }
  FinalizeStructures(rows);

  for (Eigen::VectorXd* v : {&xa_, &xb_, &xc_, &xdc_, &fa_, &fb_, &fc_, &e_, &we_, &lam_, &mua_,
                             &mub_})
    v->setZero(nx_);
  for (Eigen::VectorXd* v : {&ua_, &ub_, &uc_, &wu_}) v->setZero(nu_);
  for (Eigen::MatrixXd* m : {&fxa_, &fxb_, &fxc_}) m->setZero(nx_, nx_);
  for (Eigen::MatrixXd* m : {&fua_, &fub_, &fuc_}) m->setZero(nx_, nu_);
  for (Eigen::MatrixXd* m : {&Ja_, &Jb_, &Jc_}) m->setZero(nx_, nv);
  for (Eigen::MatrixXd* m : {&Wa_, &Wb_, &Wc_}) m->setZero(nv, nv);
  Dyc_.setZero(nv, nl_);
  if (linear_) {
    Dyc_.block(nx_, lu0_, nu_, nu_).diagonal().setConstant(0.5);
    Dyc_.block(nx_, lu0_ + nu_, nu_, nu_).diagonal().setConstant(0.5);
  } else {
    Dyc_.block(nx_, lu0_, nu_, nu_).setIdentity();
  }
  Dxdc_.setZero(nx_, nl_);
  Ddef_.setZero(nx_, nl_);
  Hl_.setZero(nl_, nl_);
  T_.setZero(nv, nl_);
  identity_x_ = Eigen::MatrixXd::Identity(nx_, nx_);
  identity_u_ = Eigen::MatrixXd::Identity(nu_, nu_);
}

void HermiteSimpson::Load(const ConstVectorRef& z, int k) {
  xa_ = z.segment(state_offset(k), nx_);
  xb_ = z.segment(state_offset(k + 1), nx_);
  ua_ = z.segment(control_offset(k), nu_);
  if (linear_) {
    ub_ = z.segment(control_offset(k + 1), nu_);
    uc_ = 0.5 * (ua_ + ub_);
  } else {
    ub_ = ua_;
    uc_ = ua_;
  }
  ta_ = t0_ + k * h_;
  tb_ = ta_ + h_;
  tc_ = ta_ + 0.5 * h_;
}

void HermiteSimpson::Midpoint() {
  xc_ = 0.5 * (xa_ + xb_) + (h_ / 8.0) * (fa_ - fb_);
  xdc_ = (1.5 / h_) * (xb_ - xa_) - 0.25 * (fa_ + fb_);
}

void HermiteSimpson::BuildLocalJacobians() {
  // Top rows of Dyc_ = dx_c/dv; Dxdc_ = dxdot_c/dv; v = [x_k, x_{k+1}, u_k, (u_{k+1})].
  auto Dxc = Dyc_.topRows(nx_);
  Dxc.setZero();
  Dxc.leftCols(nx_) = (h_ / 8.0) * fxa_;
  Dxc.leftCols(nx_).diagonal().array() += 0.5;
  Dxc.middleCols(nx_, nx_) = (-h_ / 8.0) * fxb_;
  Dxc.middleCols(nx_, nx_).diagonal().array() += 0.5;
  Dxc.middleCols(lu0_, nu_) += (h_ / 8.0) * fua_;
  Dxc.middleCols(lub_, nu_) -= (h_ / 8.0) * fub_;
  Dxdc_.setZero();
  Dxdc_.leftCols(nx_) = -0.25 * fxa_;
  Dxdc_.leftCols(nx_).diagonal().array() -= 1.5 / h_;
  Dxdc_.middleCols(nx_, nx_) = -0.25 * fxb_;
  Dxdc_.middleCols(nx_, nx_).diagonal().array() += 1.5 / h_;
  Dxdc_.middleCols(lu0_, nu_) -= 0.25 * fua_;
  Dxdc_.middleCols(lub_, nu_) -= 0.25 * fub_;
}

double HermiteSimpson::Objective(const ConstVectorRef& z) {
  double J = 0.0;
  for (int k = 0; k <= N_; ++k) {
    e_ = z.segment(state_offset(k), nx_) - X_ref_.row(k).transpose();
    we_.noalias() = StateWeight(k) * e_;
    J += StateStageWeight(k) * e_.dot(we_);
    ua_ = z.segment(control_offset(k), nu_) - U_ref_.row(k).transpose();
    wu_.noalias() = R_ * ua_;
    J += ControlStageWeight() * ua_.dot(wu_);
  }
  return J;
}

void HermiteSimpson::Gradient(const ConstVectorRef& z, VectorRef gradient) {
  for (int k = 0; k <= N_; ++k) {
    e_ = z.segment(state_offset(k), nx_) - X_ref_.row(k).transpose();
    gradient.segment(state_offset(k), nx_).noalias() =
        (2.0 * StateStageWeight(k)) * StateWeight(k) * e_;
    ua_ = z.segment(control_offset(k), nu_) - U_ref_.row(k).transpose();
    gradient.segment(control_offset(k), nu_).noalias() = (2.0 * ControlStageWeight()) * R_ * ua_;
  }
}

void HermiteSimpson::Constraints(const ConstVectorRef& z, VectorRef c) {
  c.head(nx_) = x0_ - z.segment(state_offset(0), nx_);
  for (int k = 0; k < N_; ++k) {
    Load(z, k);
    plant_.Dynamics(xa_, ua_, ta_, &fa_);
    plant_.Dynamics(xb_, ub_, tb_, &fb_);
    Midpoint();
    plant_.Dynamics(xc_, uc_, tc_, &fc_);
    c.segment(nx_ + k * nx_, nx_) = fc_ - xdc_;
  }
  if (terminal_x_row_ >= 0)
    c.segment(terminal_x_row_, nx_) = X_ref_.row(N_).transpose() - z.segment(state_offset(N_), nx_);
  if (terminal_u_row_ >= 0)
    c.segment(terminal_u_row_, nu_) =
        U_ref_.row(N_).transpose() - z.segment(control_offset(N_), nu_);
}

void HermiteSimpson::JacobianValues(const ConstVectorRef& z, VectorRef values) {
  values.setZero();
  double* v = values.data();
  jacobian_.Add(jac_x0_, identity_x_, -1.0, v);
  for (int k = 0; k < N_; ++k) {
    Load(z, k);
    plant_.Linearize(xa_, ua_, ta_, &fa_, &fxa_, &fua_);
    plant_.Linearize(xb_, ub_, tb_, &fb_, &fxb_, &fub_);
    Midpoint();
    plant_.Linearize(xc_, uc_, tc_, &fc_, &fxc_, &fuc_);
    BuildLocalJacobians();
    Ddef_.noalias() = fxc_ * Dyc_.topRows(nx_);
    Ddef_.noalias() += fuc_ * Dyc_.bottomRows(nu_);
    Ddef_ -= Dxdc_;
    jacobian_.Add(jac_defect_[k], Ddef_, 1.0, v);
  }
  if (jac_terminal_x_ >= 0) jacobian_.Add(jac_terminal_x_, identity_x_, -1.0, v);
  if (jac_terminal_u_ >= 0) jacobian_.Add(jac_terminal_u_, identity_u_, -1.0, v);
}

void HermiteSimpson::HessianValues(const ConstVectorRef& z, double sigma_f,
                                   const ConstVectorRef& lambda, VectorRef values) {
  values.setZero();
  double* v = values.data();
  for (int k = 0; k <= N_; ++k) {
    hessian_.Add(hess_state_[k], StateWeight(k), 2.0 * sigma_f * StateStageWeight(k), v);
    hessian_.Add(hess_control_[k], R_, 2.0 * sigma_f * ControlStageWeight(), v);
  }
  const int nv = nx_ + nu_;
  for (int k = 0; k < N_; ++k) {
    lam_ = lambda.segment(nx_ + k * nx_, nx_);
    if (lam_.isZero(0.0)) continue;
    Load(z, k);
    plant_.Dynamics(xa_, ua_, ta_, &fa_);
    plant_.Dynamics(xb_, ub_, tb_, &fb_);
    Midpoint();
    plant_.WeightedHessian(xc_, uc_, tc_, lam_, &fc_, &Jc_, &Wc_);
    // Adjoints of f_a and f_b: d enters through x_c (+-h/8) and -xdot_c (+1/4).
    we_.noalias() = Jc_.leftCols(nx_).transpose() * lam_;
    mua_ = 0.25 * lam_ + (h_ / 8.0) * we_;
    mub_ = 0.25 * lam_ - (h_ / 8.0) * we_;
    plant_.WeightedHessian(xa_, ua_, ta_, mua_, &fa_, &Ja_, &Wa_);
    plant_.WeightedHessian(xb_, ub_, tb_, mub_, &fb_, &Jb_, &Wb_);
    fxa_ = Ja_.leftCols(nx_);
    fua_ = Ja_.rightCols(nu_);
    fxb_ = Jb_.leftCols(nx_);
    fub_ = Jb_.rightCols(nu_);
    BuildLocalJacobians();
    T_.noalias() = Wc_ * Dyc_;
    Hl_.noalias() = Dyc_.transpose() * T_;
    for (int i = 0; i < nv; ++i)
      for (int j = 0; j < nv; ++j) {
        Hl_(ia_[i], ia_[j]) += Wa_(i, j);
        Hl_(ib_[i], ib_[j]) += Wb_(i, j);
      }
    hessian_.Add(hess_interval_[k], Hl_, 1.0, v);
  }
}

Eigen::VectorXd HermiteSimpson::ShiftConstraintMultipliers(const Eigen::VectorXd& lambda) const {
  Eigen::VectorXd out = lambda;
  for (int k = 0; k + 1 < N_; ++k)
    out.segment(nx_ + k * nx_, nx_) = lambda.segment(nx_ + (k + 1) * nx_, nx_);
  return out;
}

}  // namespace nmpc
