#include "nmpc_sim/ocp/hermite_simpson.h"

#include "nmpc_sim/ocp/transcription_registry.h"

#include "nmpc_sim/models/hessian_structure.h"

namespace nmpc {

HermiteSimpson::HermiteSimpson(const OptimalControlProblem& problem)
    : Transcription(problem, problem.N + 1, problem.N + 1, true),
      linear_(problem.control_hold == OptimalControlProblem::ControlHold::kLinear),
      h_(problem.dt) {
  RequireSupported(kMethodName, problem);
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
    const int nuk = linear_ ? 2 * nu_ : nu_;                       // u_k (, u_{k+1}) adjacent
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
  RegisterSlackBlocks(rows);
  RegisterKnotPathBlocks();
  int max_mid_rows = 0;
  if (path_) {
    for (const PathRows::Entry& e : path_->entries()) {
      if (!e.midpoint) {
        jac_path_mid_.push_back(-1);
        continue;
      }
      std::vector<int> vars = IndexRange(state_offset(e.knot), 2 * nx_);
      const std::vector<int> us = IndexRange(control_offset(e.knot), linear_ ? 2 * nu_ : nu_);
      vars.insert(vars.end(), us.begin(), us.end());
      jac_path_mid_.push_back(jacobian_.AddBlock(IndexRange(rows + e.row0, e.count), vars));
      max_mid_rows = std::max(max_mid_rows, e.count);
    }
  }
  rows += num_path_rows();
  for (int k = 0; k <= N_; ++k) {
    const std::vector<int> xs = IndexRange(state_offset(k), nx_);
    hess_state_.push_back(hessian_.AddBlock(xs, xs, NonzeroMask(StateWeight(k))));
    const std::vector<int> us = IndexRange(control_offset(k), nu_);
    hess_control_.push_back(hessian_.AddBlock(us, us, NonzeroMask(R_)));
  }
  RegisterRateBlocks();
  FinalizeStructures(rows);

  for (Eigen::VectorXd* v : {&xa_, &xb_, &xc_, &xdc_, &fa_, &fb_, &fc_, &we_, &lam_, &mua_, &mub_})
    v->setZero(nx_);
  for (Eigen::VectorXd* v : {&ua_, &ub_, &uc_}) v->setZero(nu_);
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

  nonlinear_ = NonlinearVariables(plant_);
  const int m = static_cast<int>(nonlinear_.size());
  Ws_.setZero(m, m);
  Ds_.setZero(m, nl_);
  T_.setZero(m, nl_);
  xp_.setZero(nx_);
  up_.setZero(nu_);
  num_points_ = linear_ ? N_ + 1 : 2 * N_;
  fp_.assign(num_points_, Eigen::VectorXd::Zero(nx_));
  mup_.assign(num_points_, Eigen::VectorXd::Zero(nx_));
  Jp_.assign(num_points_, Eigen::MatrixXd::Zero(nx_, nv));
  fmid_.assign(N_, Eigen::VectorXd::Zero(nx_));
  Jmid_.assign(N_, Eigen::MatrixXd::Zero(nx_, nv));
  cache_z_.setZero(num_variables());
  path_w_.assign(N_, Eigen::VectorXd::Zero(nx_));
  path_local_.setZero(max_mid_rows, nl_);
  path_T_.setZero(nv, nl_);
  path_Hl_.setZero(nl_, nl_);
}

void HermiteSimpson::MidpointFromCache(const ConstVectorRef& z, int k) {
  Load(z, k);
  fa_ = fp_[PointA(k)];
  fb_ = fp_[PointB(k)];
  Midpoint();
  LoadEndJacobians(k);
  BuildLocalJacobians();
}

void HermiteSimpson::LoadPoint(const ConstVectorRef& z, int p, Eigen::VectorXd* x,
                               Eigen::VectorXd* u, double* t) const {
  int knot = p, control = p;  // linear hold: the knots
  if (!linear_) {             // zero-order hold: (x_k, u_k), (x_{k+1}, u_k)
    control = p / 2;
    knot = control + p % 2;
  }
  *x = z.segment(state_offset(knot), nx_);
  *u = z.segment(control_offset(control), nu_);
  *t = t0_ + knot * h_;
}

void HermiteSimpson::FirstOrder(const ConstVectorRef& z) {
  if (cache_valid_ && cache_t0_ == t0_ && (z.array() == cache_z_.array()).all()) return;
  cache_valid_ = false;
  double t = 0.0;
  for (int p = 0; p < num_points_; ++p) {
    LoadPoint(z, p, &xp_, &up_, &t);
    plant_.Linearize(*workspaces_[0], xp_, up_, t, &fp_[p], &fxa_, &fua_);
    Jp_[p].leftCols(nx_) = fxa_;
    Jp_[p].rightCols(nu_) = fua_;
  }
  for (int k = 0; k < N_; ++k) {
    Load(z, k);
    fa_ = fp_[PointA(k)];
    fb_ = fp_[PointB(k)];
    Midpoint();
    plant_.Linearize(*workspaces_[0], xc_, uc_, tc_, &fmid_[k], &fxc_, &fuc_);
    Jmid_[k].leftCols(nx_) = fxc_;
    Jmid_[k].rightCols(nu_) = fuc_;
  }
  cache_z_ = z;
  cache_t0_ = t0_;
  cache_valid_ = true;
}

void HermiteSimpson::LoadEndJacobians(int k) {
  const Eigen::MatrixXd& Ja = Jp_[PointA(k)];
  const Eigen::MatrixXd& Jb = Jp_[PointB(k)];
  fxa_ = Ja.leftCols(nx_);
  fua_ = Ja.rightCols(nu_);
  fxb_ = Jb.leftCols(nx_);
  fub_ = Jb.rightCols(nu_);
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
  for (int k = 0; k <= N_; ++k)
    J += StateCost(k, z.segment(state_offset(k), nx_)) +
         ControlCost(k, z.segment(control_offset(k), nu_));
  return J + ExtraObjective(z);
}

void HermiteSimpson::Gradient(const ConstVectorRef& z, VectorRef gradient) {
  for (int k = 0; k <= N_; ++k) {
    StateCostGradient(k, z.segment(state_offset(k), nx_), gradient.segment(state_offset(k), nx_));
    ControlCostGradient(k, z.segment(control_offset(k), nu_),
                        gradient.segment(control_offset(k), nu_));
  }
  ExtraGradient(z, gradient);
}

void HermiteSimpson::Constraints(const ConstVectorRef& z, VectorRef c) {
  c.head(nx_) = x0_ - z.segment(state_offset(0), nx_);
  if (path_) {  // midpoint rows first: KnotPathConstraints adds every row's slack terms
    for (const PathRows::Entry& e : path_->entries()) {
      if (!e.midpoint) continue;
      Load(z, e.knot);
      plant_.Dynamics(*workspaces_[0], xa_, ua_, ta_, &fa_);
      plant_.Dynamics(*workspaces_[0], xb_, ub_, tb_, &fb_);
      Midpoint();
      c.segment(path_row_offset() + e.row0, e.count) =
          path_->Evaluate(e, xc_.data(), uc_.data(), tc_);
    }
  }
  for (int k = 0; k < N_; ++k) {
    Load(z, k);
    plant_.Dynamics(*workspaces_[0], xa_, ua_, ta_, &fa_);
    plant_.Dynamics(*workspaces_[0], xb_, ub_, tb_, &fb_);
    Midpoint();
    plant_.Dynamics(*workspaces_[0], xc_, uc_, tc_, &fc_);
    c.segment(nx_ + k * nx_, nx_) = fc_ - xdc_;
  }
  if (terminal_x_row_ >= 0)
    c.segment(terminal_x_row_, nx_) = X_ref_.row(N_).transpose() - z.segment(state_offset(N_), nx_);
  if (terminal_u_row_ >= 0)
    c.segment(terminal_u_row_, nu_) =
        U_ref_.row(N_).transpose() - z.segment(control_offset(N_), nu_);
  KnotPathConstraints(z, c);
}

void HermiteSimpson::JacobianValues(const ConstVectorRef& z, VectorRef values) {
  values.setZero();
  double* v = values.data();
  jacobian_.Add(jac_x0_, identity_x_, -1.0, v);
  FirstOrder(z);
  for (int k = 0; k < N_; ++k) {
    LoadEndJacobians(k);
    BuildLocalJacobians();
    const Eigen::MatrixXd& Jc = Jmid_[k];
    Ddef_.noalias() = Jc.leftCols(nx_) * Dyc_.topRows(nx_);
    Ddef_.noalias() += Jc.rightCols(nu_) * Dyc_.bottomRows(nu_);
    Ddef_ -= Dxdc_;
    jacobian_.Add(jac_defect_[k], Ddef_, 1.0, v);
  }
  if (jac_terminal_x_ >= 0) jacobian_.Add(jac_terminal_x_, identity_x_, -1.0, v);
  if (jac_terminal_u_ >= 0) jacobian_.Add(jac_terminal_u_, identity_u_, -1.0, v);
  KnotPathJacobian(z, v);
  if (!path_) return;
  const auto& entries = path_->entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const PathRows::Entry& e = entries[i];
    if (!e.midpoint) continue;
    MidpointFromCache(z, e.knot);
    const Eigen::MatrixXd& J = path_->Jacobian(e, xc_.data(), uc_.data(), tc_);
    auto local = path_local_.topRows(e.count);
    local.noalias() = J * Dyc_;
    jacobian_.Add(jac_path_mid_[i], local, 1.0, v);
  }
}

void HermiteSimpson::HessianValues(const ConstVectorRef& z, double sigma_f,
                                   const ConstVectorRef& lambda, VectorRef values) {
  values.setZero();
  double* v = values.data();
  for (int k = 0; k <= N_; ++k) {
    hessian_.Add(hess_state_[k], StateWeight(k), 2.0 * sigma_f * StateStageWeight(k), v);
    hessian_.Add(hess_control_[k], R_, 2.0 * sigma_f * ControlStageWeight(), v);
  }
  RateHessian(sigma_f, v);
  SlackHessian(sigma_f, v);
  KnotPathHessian(z, lambda, v);
  // Midpoint path rows: Dy_c' Hess(mu' g) Dy_c on the interval's block, and
  // g_x' mu for the end points' adjoints below.
  for (Eigen::VectorXd& w : path_w_) w.setZero();
  if (path_ && path_->num_rows() > 0) {
    FirstOrder(z);
    for (const PathRows::Entry& e : path_->entries()) {
      if (!e.midpoint) continue;
      const auto mu = lambda.segment(path_row_offset() + e.row0, e.count);
      if (mu.isZero(0.0)) continue;
      MidpointFromCache(z, e.knot);
      const Eigen::MatrixXd& J = path_->Jacobian(e, xc_.data(), uc_.data(), tc_);
      path_w_[e.knot].noalias() += J.leftCols(nx_).transpose() * mu;
      if (!path_->HasCurvature(e.group)) continue;
      const Eigen::MatrixXd& Hg = path_->Hessian(e, xc_.data(), uc_.data(), tc_, mu.data());
      path_T_.noalias() = Hg * Dyc_;
      path_Hl_.noalias() = Dyc_.transpose() * path_T_;
      hessian_.Add(hess_interval_[e.knot], path_Hl_, 1.0, v);
    }
  }
  const int m = static_cast<int>(nonlinear_.size());
  if (m == 0) return;  // f affine: the defects have no curvature
  FirstOrder(z);
  // Adjoints of the end points' f: d_k enters through x_c (+-h/8) and
  // -xdot_c (+1/4); a point shared by two intervals sums both.
  for (Eigen::VectorXd& mu : mup_) mu.setZero();
  for (int k = 0; k < N_; ++k) {
    lam_ = lambda.segment(nx_ + k * nx_, nx_);
    we_.noalias() = Jmid_[k].leftCols(nx_).transpose() * lam_;
    mup_[PointA(k)] += 0.25 * lam_ + (h_ / 8.0) * we_;
    mup_[PointB(k)] += 0.25 * lam_ - (h_ / 8.0) * we_;
    mup_[PointA(k)] += (h_ / 8.0) * path_w_[k];  // midpoint path rows through x_c
    mup_[PointB(k)] -= (h_ / 8.0) * path_w_[k];
  }
  double t = 0.0;
  for (int k = 0; k < N_; ++k) {
    lam_ = lambda.segment(nx_ + k * nx_, nx_);
    bool any = false;
    Hl_.setZero();
    if (!lam_.isZero(0.0)) {
      // Midpoint: Dy_c' W_c(lambda) Dy_c over the nonlinear rows of Dy_c.
      Load(z, k);
      fa_ = fp_[PointA(k)];
      fb_ = fp_[PointB(k)];
      Midpoint();
      plant_.WeightedHessian(*workspaces_[0], xc_, uc_, tc_, lam_, &fc_, &Jc_, &Wc_);
      LoadEndJacobians(k);
      BuildLocalJacobians();
      for (int a = 0; a < m; ++a) {
        Ds_.row(a) = Dyc_.row(nonlinear_[a]);
        for (int b = 0; b < m; ++b) Ws_(a, b) = Wc_(nonlinear_[a], nonlinear_[b]);
      }
      T_.noalias() = Ws_.lazyProduct(Ds_);
      Hl_.noalias() = Ds_.transpose().lazyProduct(T_);
      any = true;
    }
    // End points owned by this interval: its own two (zero-order hold), or
    // knot k (linear hold; the last interval also owns knot N).
    const int points[2] = {PointA(k), PointB(k)};
    for (int side = 0; side < 2; ++side) {
      const int p = points[side];
      if (linear_ && side == 1 && k != N_ - 1) continue;
      if (mup_[p].isZero(0.0)) continue;
      LoadPoint(z, p, &xp_, &up_, &t);
      plant_.WeightedHessian(*workspaces_[0], xp_, up_, t, mup_[p], &fc_, &Ja_, &Wa_);
      const std::vector<int>& local = side == 0 ? ia_ : ib_;
      for (int a : nonlinear_)
        for (int b : nonlinear_) Hl_(local[a], local[b]) += Wa_(a, b);
      any = true;
    }
    if (any) hessian_.Add(hess_interval_[k], Hl_, 1.0, v);
  }
}

Eigen::VectorXd HermiteSimpson::ShiftConstraintMultipliers(const Eigen::VectorXd& lambda) const {
  Eigen::VectorXd out = lambda;
  for (int k = 0; k + 1 < N_; ++k)
    out.segment(nx_ + k * nx_, nx_) = lambda.segment(nx_ + (k + 1) * nx_, nx_);
  ShiftPathMultipliers(lambda, &out);
  return out;
}

}  // namespace nmpc
