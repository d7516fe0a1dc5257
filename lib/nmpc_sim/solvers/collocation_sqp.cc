#include "nmpc_sim/solvers/collocation_sqp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "nmpc_sim/ocp/hermite_simpson.h"

namespace nmpc {

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

CollocationSqp::CollocationSqp(Transcription* transcription, const Options& options)
    : tr_(transcription), options_(options) {
  if (!dynamic_cast<HermiteSimpson*>(tr_))
    throw std::invalid_argument("CollocationSqp: the transcription is not Hermite-Simpson");
  const OptimalControlProblem& p = tr_->problem();
  nx_ = tr_->num_states();
  nu_ = tr_->num_controls();
  N_ = tr_->horizon();
  linear_ = p.control_hold == OptimalControlProblem::ControlHold::kLinear;
  exact_ = options_.hessian == SqpSolver::Hessian::kExact;
  nl_ = 2 * nx_ + (linear_ ? 2 : 1) * nu_;
  ns_ = nx_ + nu_;
  n_ = tr_->num_variables();
  m_ = tr_->num_constraints();
  int rows = nx_ + N_ * nx_;
  if (p.terminal_state_constraint) {
    term_x_row_ = rows;
    rows += nx_;
  }
  if (p.terminal_control_constraint) {
    term_u_row_ = rows;
    rows += nu_;
  }
  if (rows != m_ || tr_->num_slacks() != 0 || n_ != (N_ + 1) * (nx_ + nu_))
    throw std::invalid_argument("CollocationSqp: unexpected Hermite-Simpson layout");

  // Which interval (and local entry) each Jacobian / Hessian nonzero belongs to.
  const auto knot_of = [&](int col) {
    const int so = tr_->state_offset(0);
    return col >= so ? (col - so) / nx_ : col / nu_;
  };
  const auto knot_index = [&](int col) {  // index in the knot's [x; u]
    const int so = tr_->state_offset(0);
    return col >= so ? (col - so) % nx_ : nx_ + col % nu_;
  };
  const std::vector<int>& jr = tr_->jacobian_rows();
  const std::vector<int>& jc = tr_->jacobian_cols();
  jac_slot_.resize(jr.size());
  for (std::size_t i = 0; i < jr.size(); ++i) {
    const int r = jr[i];
    if (r < nx_ || r >= nx_ + N_ * nx_) continue;
    Slot& s = jac_slot_[i];
    s.k = (r - nx_) / nx_;
    s.a = (r - nx_) % nx_;
    s.b = Local(jc[i], s.k);
    if (s.b < 0)
      throw std::invalid_argument(
          "CollocationSqp: a defect depends on a variable outside its interval");
  }
  const std::vector<int>& hr = tr_->hessian_rows();
  const std::vector<int>& hc = tr_->hessian_cols();
  for (auto& slots : hess_slot_) slots.resize(hr.size());
  cost_slot_.resize(hr.size());
  for (std::size_t i = 0; i < hr.size(); ++i) {
    const int ka = knot_of(hr[i]), kb = knot_of(hc[i]);
    if (ka == kb) cost_slot_[i] = Slot{ka, knot_index(hr[i]), knot_index(hc[i])};
    const int lo = std::min(ka, kb), hi = std::max(ka, kb);
    if (hi - lo > 1) continue;
    for (const int k : {lo - 1, lo}) {  // the intervals holding knot lo (and hi = lo + 1)
      if (k < 0 || k >= N_ || (lo != hi && k != lo)) continue;
      const int a = Local(hr[i], k), b = Local(hc[i], k);
      if (a < 0 || b < 0) continue;
      hess_slot_[k % 2][i] = Slot{k, a, b};
    }
  }

  Eigen::VectorXd lower, upper;
  tr_->VariableBounds(&lower, &upper);
  zl_ = lower;
  zu_ = upper;
  cost_.assign(N_ + 1, Eigen::MatrixXd::Zero(ns_, ns_));
  piece_.assign(N_, Eigen::MatrixXd::Zero(nl_, nl_));
  cost_piece_.assign(N_, Eigen::MatrixXd::Zero(nl_, nl_));
  Ddef_.assign(N_, Eigen::MatrixXd::Zero(nx_, nl_));
  AB_.assign(N_, Eigen::MatrixXd::Zero(nx_, nl_));
  bk_.assign(N_, Eigen::VectorXd::Zero(nx_));
  lu_.assign(N_, Eigen::PartialPivLU<Eigen::MatrixXd>(nx_));
  T_.setZero(nl_, ns_ + nu_);
  HT_.setZero(nl_, ns_ + nu_);
  block_.setZero(ns_ + nu_, ns_ + nu_);
  terminal_cost_.setZero(ns_, ns_);
  P_.setZero(nl_, nl_);
  lv_.setZero(nl_);
  hv_.setZero(nl_);
  lin_.setZero(ns_ + nu_);
  pi1_.setZero(nx_);
  y_.setZero(nx_);
  eig_.compute(Eigen::MatrixXd::Identity(nl_, nl_));

  dims_.nx = ns_;
  dims_.nu = nu_;
  dims_.N = N_ + 1;
  dims_.x0_fixed = true;
  qp_ = StagewiseQp(dims_);
  qp_sol_ = StagewiseQpSolution(dims_);
  StagewiseQpSolver::Options qo;
  qo.tol = options_.qp_tol;
  qo.max_iter = options_.qp_max_iter;
  qp_solver_ = std::make_unique<StagewiseQpSolver>(dims_, qo);
  qp_.x0.setZero();
  qp_.A[0].setZero();
  qp_.B[0].setZero();
  qp_.B[0].bottomRows(nu_).setIdentity();
  for (int j = 1; j <= N_; ++j) {
    qp_.A[j].setZero();
    qp_.B[j].setZero();
    qp_.B[j].bottomRows(nu_).setIdentity();
  }
  T_.topLeftCorner(nx_, nx_).setIdentity();
  T_.block(2 * nx_, nx_, nu_, nu_).setIdentity();
  if (linear_) T_.block(2 * nx_ + nu_, ns_, nu_, nu_).setIdentity();

  z_.setZero(n_);
  z_trial_.setZero(n_);
  d_.setZero(n_);
  grad_.setZero(n_);
  c_.setZero(m_);
  c_trial_.setZero(m_);
  jac_.setZero(tr_->num_jacobian_nonzeros());
  hess_.setZero(tr_->num_hessian_nonzeros());
  lam_par_.setZero(m_);
  lambda_qp_.setZero(m_);
  zl_qp_.setZero(n_);
  zu_qp_.setZero(n_);
  mult_.constraints.setZero(m_);
  mult_.bound_lower.setZero(n_);
  mult_.bound_upper.setZero(n_);
}

int CollocationSqp::Local(int col, int k) const {
  const int so = tr_->state_offset(0);
  if (col >= so) {
    const int knot = (col - so) / nx_, i = (col - so) % nx_;
    if (knot == k) return i;
    if (knot == k + 1) return nx_ + i;
    return -1;
  }
  const int knot = col / nu_, i = col % nu_;
  if (knot == k) return 2 * nx_ + i;
  if (linear_ && knot == k + 1) return 2 * nx_ + nu_ + i;
  return -1;
}

void CollocationSqp::Load(const Eigen::VectorXd& z0, const IpoptSolver::Multipliers* warm,
                          bool pin_x0) {
  if (z0.size() != n_)
    throw std::invalid_argument(
        fmt::format("SqpSolver: z0 has {} entries, expected {}", z0.size(), n_));
  Eigen::VectorXd lower, upper;
  tr_->VariableBounds(&lower, &upper);
  zl_ = lower;
  zu_ = upper;
  z_ = z0.cwiseMax(zl_).cwiseMin(zu_);
  if (pin_x0) z_.segment(tr_->state_offset(0), nx_) = tr_->x0();
  const bool ok = warm && warm->bound_lower.size() == n_ && warm->bound_upper.size() == n_ &&
                  warm->constraints.size() == m_ && warm->bound_lower.allFinite() &&
                  warm->bound_upper.allFinite() && warm->constraints.allFinite();
  if (ok) {
    mult_.constraints = warm->constraints;
    mult_.bound_lower = warm->bound_lower.cwiseMax(0.0);
    mult_.bound_upper = warm->bound_upper.cwiseMax(0.0);
  } else {
    mult_.constraints.setZero();
    mult_.bound_lower.setZero();
    mult_.bound_upper.setZero();
  }
}

bool CollocationSqp::Linearize() {
  const auto start = Clock::now();
  tr_->Gradient(z_, grad_);
  tr_->Constraints(z_, c_);
  tr_->JacobianValues(z_, jac_);
  const auto add = [&](Eigen::MatrixXd& M, int a, int b, double v, bool diagonal) {
    M(a, b) += v;
    if (!diagonal) M(b, a) += v;
  };
  const std::vector<int>& hr = tr_->hessian_rows();
  const std::vector<int>& hc = tr_->hessian_cols();
  if (!have_cost_) {
    // The cost Hessian (constant: the cost is quadratic), split among the
    // intervals holding each entry; the rest (zero-order hold's u_N) to the
    // terminal stage.
    lam_par_.setZero();
    tr_->HessianValues(z_, 1.0, lam_par_, hess_);
    for (std::size_t i = 0; i < hr.size(); ++i)
      if (cost_slot_[i].k >= 0 && hess_(i) != 0.0)
        add(cost_[cost_slot_[i].k], cost_slot_[i].a, cost_slot_[i].b, hess_(i), hr[i] == hc[i]);
    const auto col_of = [&](int knot, int a) {
      return a < nx_ ? tr_->state_offset(knot) + a : tr_->control_offset(knot) + a - nx_;
    };
    for (int knot = 0; knot <= N_; ++knot)
      for (int a = 0; a < ns_; ++a)
        for (int b = 0; b < ns_; ++b) {
          const double v = cost_[knot](a, b);
          if (v == 0.0) continue;
          int count = 0;
          for (const int k : {knot - 1, knot})
            if (k >= 0 && k < N_ && Local(col_of(knot, a), k) >= 0 &&
                Local(col_of(knot, b), k) >= 0)
              ++count;
          if (count == 0) {
            terminal_cost_(a, b) += v;  // only knot N can be in no interval
            continue;
          }
          for (const int k : {knot - 1, knot})
            if (k >= 0 && k < N_ && Local(col_of(knot, a), k) >= 0 &&
                Local(col_of(knot, b), k) >= 0)
              cost_piece_[k](Local(col_of(knot, a), k), Local(col_of(knot, b), k)) += v / count;
        }
    have_cost_ = true;
  }
  for (Eigen::MatrixXd& D : Ddef_) D.setZero();
  for (std::size_t i = 0; i < jac_slot_.size(); ++i) {
    const Slot& s = jac_slot_[i];
    if (s.k >= 0) Ddef_[s.k](s.a, s.b) += jac_(i);
  }
  for (int k = 0; k < N_; ++k) piece_[k] = cost_piece_[k];
  bool finite = grad_.allFinite() && c_.allFinite() && jac_.allFinite();
  if (exact_ && finite) {
    for (int parity = 0; parity < 2; ++parity) {
      lam_par_.setZero();
      for (int k = parity; k < N_; k += 2)
        lam_par_.segment(nx_ + k * nx_, nx_) = mult_.constraints.segment(nx_ + k * nx_, nx_);
      if (lam_par_.isZero(0.0)) continue;
      tr_->HessianValues(z_, 0.0, lam_par_, hess_);
      finite = finite && hess_.allFinite();
      for (std::size_t i = 0; i < hr.size(); ++i) {
        const Slot& s = hess_slot_[parity][i];
        if (s.k >= 0 && hess_(i) != 0.0) add(piece_[s.k], s.a, s.b, hess_(i), hr[i] == hc[i]);
      }
    }
  }
  eval_s_ += Seconds(start);
  return finite;
}

bool CollocationSqp::BuildQp() {
  failure_ = nullptr;
  // Stage 0: s_1 = [0; I] w_0 + [c_0; 0] (c_0 = x0 - x_0).
  qp_.b[0].setZero();
  qp_.b[0].head(nx_) = c_.head(nx_);
  for (int k = 0; k < N_; ++k) {
    const int j = k + 1;
    lu_[k].compute(Ddef_[k].middleCols(nx_, nx_));
    if (!(lu_[k].rcond() > 1e-14)) {
      failure_ = "the defect Jacobian in x_{k+1} is singular";
      return false;
    }
    AB_[k].noalias() = -lu_[k].solve(Ddef_[k]);
    bk_[k].noalias() = -lu_[k].solve(c_.segment(nx_ + k * nx_, nx_));
    qp_.A[j].topLeftCorner(nx_, nx_) = AB_[k].leftCols(nx_);
    qp_.A[j].block(0, nx_, nx_, nu_) = AB_[k].middleCols(2 * nx_, nu_);
    if (linear_) qp_.B[j].topRows(nx_) = AB_[k].middleCols(2 * nx_ + nu_, nu_);
    qp_.b[j].head(nx_) = bk_[k];
    qp_.b[j].tail(nu_).setZero();
    // v_k = T [s; w] + t: the x_{k+1} rows are the linearised dynamics.
    T_.block(nx_, 0, nx_, nx_) = AB_[k].leftCols(nx_);
    T_.block(nx_, nx_, nx_, nu_) = AB_[k].middleCols(2 * nx_, nu_);
    if (linear_) T_.block(nx_, ns_, nx_, nu_) = AB_[k].middleCols(2 * nx_ + nu_, nu_);
    Eigen::MatrixXd& H = piece_[k];
    if (exact_) {
      eig_.compute(H);
      if (eig_.info() != Eigen::Success) {
        failure_ = "Hessian regularisation failed";
        return false;
      }
      P_.noalias() =
          eig_.eigenvectors() * eig_.eigenvalues().cwiseMax(options_.hessian_floor).asDiagonal();
      H.noalias() = P_ * eig_.eigenvectors().transpose();
    }
    HT_.noalias() = H * T_;
    block_.noalias() = T_.transpose() * HT_;
    hv_.noalias() = H.middleCols(nx_, nx_) * bk_[k];
    lin_.noalias() = T_.transpose() * hv_;
    qp_.Q[j] = block_.topLeftCorner(ns_, ns_);
    qp_.S[j] = block_.bottomLeftCorner(nu_, ns_);
    qp_.R[j] = block_.bottomRightCorner(nu_, nu_);
    qp_.q[j].head(nx_) = grad_.segment(tr_->state_offset(k), nx_);
    qp_.q[j].tail(nu_) = grad_.segment(tr_->control_offset(k), nu_);
    qp_.q[j] += lin_.head(ns_);
    qp_.r[j] = lin_.tail(nu_);
  }
  // Bounds of s_{k+1} = (x_k, u_k).
  for (int k = 0; k <= N_; ++k) {
    const int j = k + 1, xo = tr_->state_offset(k), uo = tr_->control_offset(k);
    qp_.lx[j].head(nx_) = zl_.segment(xo, nx_) - z_.segment(xo, nx_);
    qp_.ux[j].head(nx_) = zu_.segment(xo, nx_) - z_.segment(xo, nx_);
    qp_.lx[j].tail(nu_) = zl_.segment(uo, nu_) - z_.segment(uo, nu_);
    qp_.ux[j].tail(nu_) = zu_.segment(uo, nu_) - z_.segment(uo, nu_);
  }
  const int J = N_ + 1, xo = tr_->state_offset(N_), uo = tr_->control_offset(N_);
  if (term_x_row_ >= 0) {
    const Eigen::VectorXd xr = tr_->X_ref().row(N_).transpose();
    qp_.lx[J].head(nx_) = xr.cwiseMax(zl_.segment(xo, nx_)) - z_.segment(xo, nx_);
    qp_.ux[J].head(nx_) = xr.cwiseMin(zu_.segment(xo, nx_)) - z_.segment(xo, nx_);
  }
  if (term_u_row_ >= 0) {
    const Eigen::VectorXd ur = tr_->U_ref().row(N_).transpose();
    qp_.lx[J].tail(nu_) = ur.cwiseMax(zl_.segment(uo, nu_)) - z_.segment(uo, nu_);
    qp_.ux[J].tail(nu_) = ur.cwiseMin(zu_.segment(uo, nu_)) - z_.segment(uo, nu_);
  }
  qp_.Q[J] = terminal_cost_;
  qp_.q[J].head(nx_) = grad_.segment(xo, nx_);
  qp_.q[J].tail(nu_) = grad_.segment(uo, nu_);
  return true;
}

void CollocationSqp::ReadQpSolution() {
  for (int k = 0; k <= N_; ++k) {
    d_.segment(tr_->state_offset(k), nx_) = qp_sol_.x[k + 1].head(nx_);
    d_.segment(tr_->control_offset(k), nu_) = qp_sol_.x[k + 1].tail(nu_);
  }
  lambda_qp_.setZero();
  lambda_qp_.head(nx_) = qp_sol_.pi[0].head(nx_);
  for (int k = 0; k < N_; ++k) {
    lv_.head(nx_) = d_.segment(tr_->state_offset(k), nx_);
    lv_.segment(nx_, nx_) = d_.segment(tr_->state_offset(k + 1), nx_);
    lv_.segment(2 * nx_, nu_) = d_.segment(tr_->control_offset(k), nu_);
    if (linear_) lv_.tail(nu_) = d_.segment(tr_->control_offset(k + 1), nu_);
    hv_.noalias() = piece_[k] * lv_;
    pi1_ = qp_sol_.pi[k + 1].head(nx_) + hv_.segment(nx_, nx_);
    y_ = lu_[k].transpose().solve(pi1_);
    lambda_qp_.segment(nx_ + k * nx_, nx_) = -y_;
  }
  for (int k = 0; k <= N_; ++k) {
    const int j = k + 1;
    zl_qp_.segment(tr_->state_offset(k), nx_) = qp_sol_.lam_lx[j].head(nx_);
    zu_qp_.segment(tr_->state_offset(k), nx_) = qp_sol_.lam_ux[j].head(nx_);
    zl_qp_.segment(tr_->control_offset(k), nu_) = qp_sol_.lam_lx[j].tail(nu_);
    zu_qp_.segment(tr_->control_offset(k), nu_) = qp_sol_.lam_ux[j].tail(nu_);
  }
  const int J = N_ + 1;
  if (term_x_row_ >= 0) {
    lambda_qp_.segment(term_x_row_, nx_) =
        qp_sol_.lam_lx[J].head(nx_) - qp_sol_.lam_ux[J].head(nx_);
    zl_qp_.segment(tr_->state_offset(N_), nx_).setZero();
    zu_qp_.segment(tr_->state_offset(N_), nx_).setZero();
  }
  if (term_u_row_ >= 0) {
    lambda_qp_.segment(term_u_row_, nu_) =
        qp_sol_.lam_lx[J].tail(nu_) - qp_sol_.lam_ux[J].tail(nu_);
    zl_qp_.segment(tr_->control_offset(N_), nu_).setZero();
    zu_qp_.segment(tr_->control_offset(N_), nu_).setZero();
  }
}

double CollocationSqp::KktResidual() {
  st_ = grad_ - mult_.bound_lower + mult_.bound_upper;
  const std::vector<int>& jr = tr_->jacobian_rows();
  const std::vector<int>& jc = tr_->jacobian_cols();
  for (std::size_t i = 0; i < jr.size(); ++i) st_(jc[i]) += jac_(i) * mult_.constraints(jr[i]);
  double r = 0.0;
  const auto upd = [&r](double v) {
    if (!(v <= r)) r = std::isnan(v) ? kInf : std::max(r, v);
  };
  upd(st_.lpNorm<Eigen::Infinity>());
  upd(c_.lpNorm<Eigen::Infinity>());
  for (int i = 0; i < n_; ++i) {
    const double v = z_(i), ll = mult_.bound_lower(i), lu = mult_.bound_upper(i);
    upd(std::max({zl_(i) - v, v - zu_(i), 0.0}));
    upd(std::isfinite(zl_(i)) ? std::abs(ll * (v - zl_(i))) : std::abs(ll));
    upd(std::isfinite(zu_(i)) ? std::abs(lu * (zu_(i) - v)) : std::abs(lu));
  }
  return r;
}

double CollocationSqp::Evaluate(const Eigen::VectorXd& z, double nu, double* objective,
                                double* l1) {
  const auto start = Clock::now();
  *objective = tr_->Objective(z);
  tr_->Constraints(z, c_trial_);
  *l1 = c_trial_.lpNorm<1>();
  eval_s_ += Seconds(start);
  const double phi = *objective + nu * *l1;
  return std::isfinite(phi) ? phi : kInf;
}

CollocationSqp::Summary CollocationSqp::Finish(Summary s, Status status, const char* message) {
  s.status = status;
  s.success = status == Status::kConverged || status == Status::kRtiStep;
  s.message = message ? message : "";
  s.has_iterate = z_.allFinite();
  if (s.has_iterate) {
    double l1 = 0.0;
    Evaluate(z_, 0.0, &s.objective, &l1);
    s.constraint_violation = c_trial_.lpNorm<Eigen::Infinity>();
    s.bound_violation = std::max({0.0, (zl_ - z_).maxCoeff(), (z_ - zu_).maxCoeff()});
  }
  s.eval_wall_s = eval_s_;
  return s;
}

CollocationSqp::Summary CollocationSqp::Solve(const Eigen::VectorXd& z0,
                                              const IpoptSolver::Multipliers* warm) {
  const auto start = Clock::now();
  eval_s_ = 0.0;
  Summary s;
  s.kkt_residual = NAN;
  const auto done = [&](Status status, const char* message) {
    Summary out = Finish(s, status, message);
    out.solve_wall_s = Seconds(start);
    return out;
  };
  if (!z0.allFinite()) {
    if (z0.size() != n_) Load(z0, nullptr, true);  // throws
    z_ = z0;
    return done(Status::kInvalidInput, "the initial guess is not finite");
  }
  Load(z0, warm, true);
  nu_merit_ = 0.0;
  while (true) {
    if (!Linearize())
      return done(Status::kInvalidInput, "a model value or derivative is not finite");
    s.kkt_residual = KktResidual();
    if (s.kkt_residual <= options_.tol) return done(Status::kConverged, "");
    if (s.iterations >= options_.max_iter) return done(Status::kMaxIterations, "iteration limit");
    if (options_.max_wall_time > 0.0 && Seconds(start) > options_.max_wall_time)
      return done(Status::kMaxWallTime, "wall-time limit");
    if (!BuildQp()) return done(Status::kQpFailure, failure_);
    const auto status = qp_solver_->Solve(qp_, &qp_sol_);
    ++s.iterations;
    s.qp_iterations += qp_sol_.iterations;
    if (status == StagewiseQpSolution::Status::kInfeasible)
      return done(Status::kQpInfeasible, qp_sol_.message);
    if (status == StagewiseQpSolution::Status::kInvalidInput)
      return done(Status::kInvalidInput, qp_sol_.message);
    if (status != StagewiseQpSolution::Status::kConverged &&
        !InexactQpStepUsable(status, qp_sol_, s.kkt_residual))
      return done(Status::kQpFailure, qp_sol_.message);
    ReadQpSolution();
    const double dual = lambda_qp_.lpNorm<Eigen::Infinity>();
    if (nu_merit_ < dual) nu_merit_ = 1.1 * dual + 1e-4;
    const double J0 = tr_->Objective(z_);
    const double c0 = c_.lpNorm<1>();
    const double phi0 = J0 + nu_merit_ * c0;
    const double D = grad_.dot(d_) - nu_merit_ * c0;
    double alpha = 1.0;
    bool accepted = false;
    while (alpha >= options_.min_step) {
      z_trial_ = z_ + alpha * d_;
      double J = 0.0, c = 0.0;
      const double phi = Evaluate(z_trial_, nu_merit_, &J, &c);
      if (phi <= phi0 + options_.armijo * alpha * std::min(D, 0.0) + 1e-12 * std::abs(phi0)) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) return done(Status::kLineSearchFailure, "no step length decreases the l1 merit");
    z_.swap(z_trial_);
    mult_.constraints += alpha * (lambda_qp_ - mult_.constraints);
    mult_.bound_lower += alpha * (zl_qp_ - mult_.bound_lower);
    mult_.bound_upper += alpha * (zu_qp_ - mult_.bound_upper);
  }
}

void CollocationSqp::Prepare(const Eigen::VectorXd& z0, const IpoptSolver::Multipliers* warm) {
  const auto start = Clock::now();
  eval_s_ = 0.0;
  prepared_ = true;
  prepare_status_ = Status::kNotSolved;
  if (!z0.allFinite()) {
    if (z0.size() != n_) Load(z0, nullptr, false);  // throws
    z_ = z0;
    prepare_status_ = Status::kInvalidInput;
  } else {
    Load(z0, warm, false);
    if (!Linearize() || !BuildQp()) prepare_status_ = Status::kInvalidInput;
  }
  prepare_s_ = Seconds(start);
}

CollocationSqp::Summary CollocationSqp::Feedback() {
  const auto start = Clock::now();
  Summary s;
  s.kkt_residual = NAN;
  s.prepare_wall_s = prepare_s_;
  const auto done = [&](Status status, const char* message) {
    Summary out = Finish(s, status, message);
    out.feedback_wall_s = Seconds(start);
    out.solve_wall_s = out.prepare_wall_s + out.feedback_wall_s;
    return out;
  };
  if (!prepared_) return done(Status::kInvalidInput, "Feedback without Prepare");
  prepared_ = false;
  if (prepare_status_ == Status::kInvalidInput)
    return done(Status::kInvalidInput, "a guess, model value or derivative is not finite");
  qp_.b[0].head(nx_) = tr_->x0() - z_.segment(tr_->state_offset(0), nx_);
  const auto status = qp_solver_->Solve(qp_, &qp_sol_);
  s.iterations = 1;
  s.qp_iterations = qp_sol_.iterations;
  if (status == StagewiseQpSolution::Status::kInfeasible)
    return done(Status::kQpInfeasible, qp_sol_.message);
  if (status == StagewiseQpSolution::Status::kInvalidInput)
    return done(Status::kInvalidInput, qp_sol_.message);
  if (status != StagewiseQpSolution::Status::kConverged)
    return done(Status::kQpFailure, qp_sol_.message);
  ReadQpSolution();
  z_ += d_;
  mult_.constraints = lambda_qp_;
  mult_.bound_lower = zl_qp_;
  mult_.bound_upper = zu_qp_;
  return done(Status::kRtiStep, "");
}

}  // namespace nmpc
