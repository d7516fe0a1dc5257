#include "nmpc_sim/ocp/rk4_step.h"

namespace nmpc {

Rk4Step::Rk4Step(const Plant& plant, double dt, int num_substeps)
    : plant_(plant),
      nx_(plant.num_states()),
      nu_(plant.num_controls()),
      nv_(nx_ + nu_),
      nh_(num_substeps),
      dt_(dt),
      h_(dt / num_substeps),
      nonlinear_(NonlinearVariables(plant)) {
  stages_.resize(4 * nh_);
  for (Stage& st : stages_) {
    st.y.setZero(nx_);
    st.Jy.setZero(nv_, nv_);
    st.Jy.bottomRightCorner(nu_, nu_).setIdentity();
    st.k.setZero(nx_);
    st.fx.setZero(nx_, nx_);
    st.fu.setZero(nx_, nu_);
    st.K.setZero(nx_, nv_);
    st.mu.setZero(nx_);
  }
  u_.setZero(nu_);
  eu_.setZero(nu_);
  s_.setZero(nx_);
  es_.setZero(nx_);
  ey_.setZero(nx_);
  for (Eigen::VectorXd& k : ek_) k.setZero(nx_);
  a_.setZero(nx_);
  g_.setZero(nx_);
  f_scratch_.setZero(nx_);
  S_.setZero(nx_, nv_);
  jac_scratch_.setZero(nx_, nv_);
  W_.setZero(nv_, nv_);
  const int m = static_cast<int>(nonlinear_.size());
  T_.setZero(m, nv_);
  Ws_.setZero(m, m);
  Js_.setZero(m, nv_);
  x_point_.setZero(nx_);
  x_next_.setZero(nx_);
}

void Rk4Step::Evaluate(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t0,
                       Eigen::VectorXd* x_next) {
  // Uses its own scratch so that a recorded Linearize point stays valid.
  eu_ = u;
  es_ = x;
  for (int i = 0; i < nh_; ++i) {
    const double ti = t0 + i * h_;
    plant_.Dynamics(es_, eu_, ti, &ek_[0]);
    ey_ = es_ + 0.5 * h_ * ek_[0];
    plant_.Dynamics(ey_, eu_, ti + 0.5 * h_, &ek_[1]);
    ey_ = es_ + 0.5 * h_ * ek_[1];
    plant_.Dynamics(ey_, eu_, ti + 0.5 * h_, &ek_[2]);
    ey_ = es_ + h_ * ek_[2];
    plant_.Dynamics(ey_, eu_, ti + h_, &ek_[3]);
    es_ += (h_ / 6.0) * (ek_[0] + 2.0 * ek_[1] + 2.0 * ek_[2] + ek_[3]);
  }
  *x_next = es_;
}

void Rk4Step::StageDerivatives(Stage* st) {
  plant_.Linearize(st->y, u_, st->t, &st->k, &st->fx, &st->fu);
  st->K.noalias() = st->fx * st->Jy.topRows(nx_);
  st->K.rightCols(nu_) += st->fu;
}

void Rk4Step::Linearize(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t0,
                        Eigen::VectorXd* x_next, Eigen::MatrixXd* A, Eigen::MatrixXd* B) {
  if (have_point_ && t0 == t0_point_ && x == x_point_ && u == u_) {
    *x_next = x_next_;
    *A = S_.leftCols(nx_);
    *B = S_.rightCols(nu_);
    return;
  }
  have_point_ = false;
  u_ = u;
  x_point_ = x;
  t0_point_ = t0;
  s_ = x;
  S_.setZero();
  S_.leftCols(nx_).setIdentity();
  for (int i = 0; i < nh_; ++i) {
    Stage* st = stages_.data() + 4 * i;
    const double ti = t0 + i * h_;
    const double c[4] = {0.0, 0.5 * h_, 0.5 * h_, h_};  // stage input = s + c_j k_{j-1}
    for (int j = 0; j < 4; ++j) {
      st[j].t = ti + (j == 0 ? 0.0 : (j == 3 ? h_ : 0.5 * h_));
      if (j == 0) {
        st[j].y = s_;
        st[j].Jy.topRows(nx_) = S_;
      } else {
        st[j].y = s_ + c[j] * st[j - 1].k;
        st[j].Jy.topRows(nx_) = S_ + c[j] * st[j - 1].K;
      }
      StageDerivatives(&st[j]);
    }
    s_ += (h_ / 6.0) * (st[0].k + 2.0 * st[1].k + 2.0 * st[2].k + st[3].k);
    S_ += (h_ / 6.0) * (st[0].K + 2.0 * st[1].K + 2.0 * st[2].K + st[3].K);
  }
  x_next_ = s_;
  have_point_ = true;
  *x_next = s_;
  *A = S_.leftCols(nx_);
  *B = S_.rightCols(nu_);
}

void Rk4Step::WeightedHessian(const Eigen::VectorXd& lambda, Eigen::MatrixXd* hessian) {
  // Reverse sweep over the substeps; a_ is the adjoint of the substep's
  // output state s+ = s + h/6 (k1 + 2 k2 + 2 k3 + k4), with stage inputs
  // y2 = s + h/2 k1, y3 = s + h/2 k2, y4 = s + h k3. The adjoint of the
  // substep's input state is a_ + sum_j fx_j' mu_j (accumulated in s_).
  a_ = lambda;
  for (int i = nh_ - 1; i >= 0; --i) {
    Stage* st = stages_.data() + 4 * i;
    s_ = a_;
    st[3].mu = (h_ / 6.0) * a_;
    g_.noalias() = st[3].fx.transpose() * st[3].mu;  // adjoint of y4
    s_ += g_;
    st[2].mu = (h_ / 3.0) * a_ + h_ * g_;
    g_.noalias() = st[2].fx.transpose() * st[2].mu;  // adjoint of y3
    s_ += g_;
    st[1].mu = (h_ / 3.0) * a_ + (0.5 * h_) * g_;
    g_.noalias() = st[1].fx.transpose() * st[1].mu;  // adjoint of y2
    s_ += g_;
    st[0].mu = (h_ / 6.0) * a_ + (0.5 * h_) * g_;
    g_.noalias() = st[0].fx.transpose() * st[0].mu;  // adjoint of y1 = s
    s_ += g_;
    a_ = s_;
  }
  hessian->setZero(nv_, nv_);
  const int m = static_cast<int>(nonlinear_.size());
  if (m == 0) return;
  for (Stage& st : stages_) {
    plant_.WeightedHessian(st.y, u_, st.t, st.mu, &f_scratch_, &jac_scratch_, &W_);
    for (int a = 0; a < m; ++a) {
      Js_.row(a) = st.Jy.row(nonlinear_[a]);
      for (int b = 0; b < m; ++b) Ws_(a, b) = W_(nonlinear_[a], nonlinear_[b]);
    }
    T_.noalias() = Ws_.lazyProduct(Js_);
    hessian->noalias() += Js_.transpose().lazyProduct(T_);
  }
}

}  // namespace nmpc
