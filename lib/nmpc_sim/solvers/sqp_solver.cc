#include "nmpc_sim/solvers/sqp_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "nmpc_sim/ocp/hermite_simpson.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/solvers/collocation_sqp.h"

namespace nmpc {

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}
constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::VectorXd Filled(const Eigen::VectorXd& v, int n, double value) {
  return v.size() ? v : Eigen::VectorXd::Constant(n, value);
}

// block <- V max(Lambda, floor) V' (its eigen-decomposition V Lambda V').
// Fixed-size matrices on the stack for the shipped plants' nx + nu (3, 5,
// 8, 16): no heap. Other sizes use the caller's preallocated dynamic solver,
// whose Householder back-transformation allocates a workspace per call.
template <int n>
bool ProjectFixed(Eigen::MatrixXd* block, double floor) {
  const Eigen::Matrix<double, n, n> H = *block;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, n, n>> es(H);
  if (es.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, n, n> VL =
      es.eigenvectors() * es.eigenvalues().cwiseMax(floor).asDiagonal();
  block->noalias() = VL * es.eigenvectors().transpose();
  return true;
}

bool ProjectEigenvalues(Eigen::MatrixXd* block, double floor,
                        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>* eig, Eigen::MatrixXd* tmp) {
  switch (block->rows()) {
    case 3:
      return ProjectFixed<3>(block, floor);
    case 5:
      return ProjectFixed<5>(block, floor);
    case 8:
      return ProjectFixed<8>(block, floor);
    case 16:
      return ProjectFixed<16>(block, floor);
    default:
      break;
  }
  eig->compute(*block);
  if (eig->info() != Eigen::Success) return false;
  *tmp = eig->eigenvectors() * eig->eigenvalues().cwiseMax(floor).asDiagonal();
  block->noalias() = *tmp * eig->eigenvectors().transpose();
  return true;
}

}  // namespace

bool SqpSolver::Options::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_iter < 1) return fail(fmt::format("max_iter must be >= 1, got {}", max_iter));
  if (!(tol > 0.0) || !std::isfinite(tol))
    return fail(fmt::format("tol must be positive, got {}", tol));
  if (!(qp_tol > 0.0) || !std::isfinite(qp_tol))
    return fail(fmt::format("qp_tol must be positive, got {}", qp_tol));
  if (qp_max_iter < 1) return fail(fmt::format("qp_max_iter must be >= 1, got {}", qp_max_iter));
  if (!(max_wall_time >= 0.0) || !std::isfinite(max_wall_time))
    return fail(fmt::format("max_wall_time must be >= 0, got {}", max_wall_time));
  if (!(armijo > 0.0 && armijo < 0.5))
    return fail(fmt::format("armijo must be in (0, 0.5), got {}", armijo));
  if (!(min_step > 0.0 && min_step < 1.0))
    return fail(fmt::format("min_step must be in (0, 1), got {}", min_step));
  if (!(hessian_floor > 0.0) || !std::isfinite(hessian_floor))
    return fail(fmt::format("hessian_floor must be positive, got {}", hessian_floor));
  if (num_threads < 1 || num_threads > IntervalWorkers::kMaxThreads)
    return fail(fmt::format("num_threads must be in 1..{}, got {}", IntervalWorkers::kMaxThreads,
                            num_threads));
  return true;
}

bool InexactQpStepUsable(StagewiseQpSolution::Status status, const StagewiseQpSolution& qp,
                         double nlp_kkt) {
  if (status != StagewiseQpSolution::Status::kNumericalFailure &&
      status != StagewiseQpSolution::Status::kMaxIterations)
    return false;
  return std::isfinite(nlp_kkt) && qp.kkt_residual <= kInexactQpFactor * nlp_kkt;
}

const char* ToString(SqpSolver::Status status) {
  switch (status) {
    case SqpSolver::Status::kNotSolved:
      return "Not_Solved";
    case SqpSolver::Status::kConverged:
      return "Solve_Succeeded";
    case SqpSolver::Status::kMaxIterations:
      return "Maximum_Iterations_Exceeded";
    case SqpSolver::Status::kMaxWallTime:
      return "Maximum_WallTime_Exceeded";
    case SqpSolver::Status::kRtiStep:
      return "RTI_Step";
    case SqpSolver::Status::kQpInfeasible:
      return "Infeasible_QP";
    case SqpSolver::Status::kQpFailure:
      return "QP_Failure";
    case SqpSolver::Status::kLineSearchFailure:
      return "Line_Search_Failure";
    case SqpSolver::Status::kInvalidInput:
      return "Invalid_Input";
  }
  return "Unknown";
}

const char* HessianName(SqpSolver::Hessian hessian) {
  return hessian == SqpSolver::Hessian::kExact ? "exact" : "gauss_newton";
}

bool ParseHessian(const std::string& name, SqpSolver::Hessian* hessian) {
  if (name == "exact") *hessian = SqpSolver::Hessian::kExact;
  else if (name == "gauss_newton") *hessian = SqpSolver::Hessian::kGaussNewton;
  else return false;
  return true;
}

SqpSolver::SqpSolver(Transcription* transcription, const Options& options)
    : tr_(transcription), options_(options) {
  if (!tr_) throw std::invalid_argument("SqpSolver: null transcription");
  const TranscriptionCapabilities* caps = CapabilitiesOf(tr_->method_name());
  if (!caps || !caps->sqp)
    throw std::invalid_argument(fmt::format("SqpSolver supports {} only, not {}",
                                            MethodsWith(&TranscriptionCapabilities::sqp),
                                            tr_->method_name()));
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("invalid SQP options: " + error);
  const OptimalControlProblem& p = tr_->problem();
  // Not (yet) in the stagewise QP: path-constraint rows and their slacks,
  // and the rate penalty (it couples u_k with u_{k-1}).
  if (p.path_constraints)
    throw std::invalid_argument(
        "SqpSolver: path constraints (and soft state bounds) are not "
        "supported; use Ipopt");
  if (p.R_du.size() > 0 && !p.R_du.isZero(0.0))
    throw std::invalid_argument(
        "SqpSolver: the control-rate weight R_du is not supported; use Ipopt");
  if (dynamic_cast<HermiteSimpson*>(tr_)) {
    collocation_ = std::make_unique<CollocationSqp>(tr_, options_);
    return;
  }
  nx_ = tr_->num_states();
  nu_ = tr_->num_controls();
  N_ = tr_->horizon();
  terminal_ = p.terminal_state_constraint;
  defect_row0_ = p.initial_state == OptimalControlProblem::InitialState::kConstraint ? nx_ : 0;
  terminal_row_ = terminal_ ? defect_row0_ + N_ * nx_ : -1;
  w_ = p.dt_weighted ? p.dt : 1.0;
  Q_ = 0.5 * (p.Q + p.Q.transpose());
  QN_ = 0.5 * (p.QN + p.QN.transpose());
  R_ = 0.5 * (p.R + p.R.transpose());
  xl_ = Filled(p.x_lower, nx_, -kInf);
  xu_ = Filled(p.x_upper, nx_, kInf);
  ul_ = Filled(p.u_lower, nu_, -kInf);
  uu_ = Filled(p.u_upper, nu_, kInf);
  const Plant& plant = *p.plant;
  workers_ = std::make_unique<IntervalWorkers>(options_.num_threads);
  for (int s = 0; s < options_.num_threads; ++s) workspaces_.push_back(plant.MakeWorkspace());
  for (int k = 0; k < N_; ++k) steps_.push_back(std::make_unique<Rk4Step>(plant, p.dt, p.nh));
  const int nv = nx_ + nu_;
  work_.resize(N_);
  for (Interval& w : work_) {
    w.x.setZero(nx_);
    w.u.setZero(nu_);
    w.x_next.setZero(nx_);
    w.lambda.setZero(nx_);
    w.trial_next.setZero(nx_);
    w.A.setZero(nx_, nx_);
    w.B.setZero(nx_, nu_);
    w.H.setZero(nv, nv);
    w.block.setZero(nv, nv);
    w.tmp.setZero(nv, nv);
    // Sized by one decomposition (of I): move-assigning a sized solver reads
    // Eigen's uninitialised info field (UBSan).
    w.eig.compute(Eigen::MatrixXd::Identity(nv, nv));
  }
  dims_.nx = nx_;
  dims_.nu = nu_;
  dims_.N = N_;
  dims_.x0_fixed = true;
  qp_ = StagewiseQp(dims_);
  qp_sol_ = StagewiseQpSolution(dims_);
  StagewiseQpSolver::Options qo;
  qo.tol = options_.qp_tol;
  qo.max_iter = options_.qp_max_iter;
  qp_solver_ = std::make_unique<StagewiseQpSolver>(dims_, qo);

  const int n = tr_->num_variables();
  z_.setZero(n);
  z_trial_.setZero(n);
  d_.setZero(n);
  Eigen::VectorXd lower, upper;
  tr_->VariableBounds(&lower, &upper);
  zl_ = lower;
  zu_ = upper;
  ex_.setZero(nx_);
  gx_.setZero(nx_);
  eu_.setZero(nu_);
  gu_.setZero(nu_);
  xN_lo_ = xl_;
  xN_hi_ = xu_;
  pi_.assign(N_, Eigen::VectorXd::Zero(nx_));
  lam_lx_.assign(N_ + 1, Eigen::VectorXd::Zero(nx_));
  lam_ux_.assign(N_ + 1, Eigen::VectorXd::Zero(nx_));
  lam_lu_.assign(N_, Eigen::VectorXd::Zero(nu_));
  lam_uu_.assign(N_, Eigen::VectorXd::Zero(nu_));
  lambda_x0_.setZero(nx_);
  multipliers_.bound_lower.setZero(n);
  multipliers_.bound_upper.setZero(n);
  multipliers_.constraints.setZero(tr_->num_constraints());
}

SqpSolver::~SqpSolver() = default;

const Eigen::VectorXd& SqpSolver::solution() const {
  return collocation_ ? collocation_->solution() : z_;
}

const IpoptSolver::Multipliers& SqpSolver::multipliers() const {
  return collocation_ ? collocation_->multipliers() : multipliers_;
}

void SqpSolver::Load(const Eigen::VectorXd& z0, const IpoptSolver::Multipliers* warm, bool pin_x0) {
  if (z0.size() != tr_->num_variables())
    throw std::invalid_argument(
        fmt::format("SqpSolver: z0 has {} entries, expected {}", z0.size(), tr_->num_variables()));
  // The problem's bounds (not the transcription's x_0 = x0 bounds: x_0 is
  // handled by dx_0 = x0 - x_0).
  for (int k = 0; k < N_; ++k) {
    const int o = tr_->control_offset(k);
    z_.segment(o, nu_) = z0.segment(o, nu_).cwiseMax(ul_).cwiseMin(uu_);
  }
  for (int k = 0; k <= N_; ++k) {
    const int o = tr_->state_offset(k);
    z_.segment(o, nx_) = z0.segment(o, nx_).cwiseMax(xl_).cwiseMin(xu_);
  }
  if (pin_x0) z_.segment(tr_->state_offset(0), nx_) = tr_->x0();
  // x_N's bounds: the terminal state constraint intersected with the state bounds.
  xN_lo_ = xl_;
  xN_hi_ = xu_;
  if (terminal_) {
    xN_lo_ = tr_->X_ref().row(N_).transpose().cwiseMax(xl_);
    xN_hi_ = tr_->X_ref().row(N_).transpose().cwiseMin(xu_);
  }

  const bool ok = warm && warm->bound_lower.size() == tr_->num_variables() &&
                  warm->bound_upper.size() == tr_->num_variables() &&
                  warm->constraints.size() == tr_->num_constraints() &&
                  warm->bound_lower.allFinite() && warm->bound_upper.allFinite() &&
                  warm->constraints.allFinite();
  if (!ok) {
    for (auto& v : pi_) v.setZero();
    for (auto& v : lam_lx_) v.setZero();
    for (auto& v : lam_ux_) v.setZero();
    for (auto& v : lam_lu_) v.setZero();
    for (auto& v : lam_uu_) v.setZero();
    lambda_x0_.setZero();
    return;
  }
  const Eigen::VectorXd& lambda = warm->constraints;
  if (defect_row0_ > 0) lambda_x0_ = lambda.head(nx_);
  else
    lambda_x0_ = warm->bound_lower.segment(tr_->state_offset(0), nx_) -
                 warm->bound_upper.segment(tr_->state_offset(0), nx_);
  for (int k = 0; k < N_; ++k) pi_[k] = -lambda.segment(defect_row0_ + k * nx_, nx_);
  for (int k = 0; k < N_; ++k) {
    lam_lu_[k] = warm->bound_lower.segment(tr_->control_offset(k), nu_).cwiseMax(0.0);
    lam_uu_[k] = warm->bound_upper.segment(tr_->control_offset(k), nu_).cwiseMax(0.0);
  }
  for (int k = 0; k <= N_; ++k) {
    lam_lx_[k] = warm->bound_lower.segment(tr_->state_offset(k), nx_).cwiseMax(0.0);
    lam_ux_[k] = warm->bound_upper.segment(tr_->state_offset(k), nx_).cwiseMax(0.0);
  }
  lam_lx_[0].setZero();
  lam_ux_[0].setZero();
  if (terminal_) {
    lam_lx_[N_] += lambda.segment(terminal_row_, nx_).cwiseMax(0.0);
    lam_ux_[N_] += (-lambda.segment(terminal_row_, nx_)).cwiseMax(0.0);
  }
}

void SqpSolver::StoreMultipliers() {
  Eigen::VectorXd& lambda = multipliers_.constraints;
  lambda.setZero();
  if (defect_row0_ > 0) lambda.head(nx_) = lambda_x0_;
  for (int k = 0; k < N_; ++k) lambda.segment(defect_row0_ + k * nx_, nx_) = -pi_[k];
  multipliers_.bound_lower.setZero();
  multipliers_.bound_upper.setZero();
  for (int k = 0; k < N_; ++k) {
    multipliers_.bound_lower.segment(tr_->control_offset(k), nu_) = lam_lu_[k];
    multipliers_.bound_upper.segment(tr_->control_offset(k), nu_) = lam_uu_[k];
  }
  for (int k = 1; k <= N_; ++k) {
    if (k == N_ && terminal_) continue;
    multipliers_.bound_lower.segment(tr_->state_offset(k), nx_) = lam_lx_[k];
    multipliers_.bound_upper.segment(tr_->state_offset(k), nx_) = lam_ux_[k];
  }
  if (terminal_) lambda.segment(terminal_row_, nx_) = lam_lx_[N_] - lam_ux_[N_];
  // initial_state bounds: x_0's bound multipliers carry x_0 = x0's
  // (zL - zU = lambda_x0, as the x_0 row's multiplier in the constraint form).
  if (defect_row0_ == 0) {
    multipliers_.bound_lower.segment(tr_->state_offset(0), nx_) = lambda_x0_.cwiseMax(0.0);
    multipliers_.bound_upper.segment(tr_->state_offset(0), nx_) = (-lambda_x0_).cwiseMax(0.0);
  }
}

bool SqpSolver::Linearize() {
  const auto start = Clock::now();
  const bool exact = options_.hessian == Hessian::kExact;
  const double t0 = tr_->t0(), dt = tr_->dt();
  workers_->ForEach(N_, [&](int k, int slot) {
    Interval& w = work_[k];
    w.x = z_.segment(tr_->state_offset(k), nx_);
    w.u = z_.segment(tr_->control_offset(k), nu_);
    steps_[k]->Linearize(*workspaces_[slot], w.x, w.u, t0 + k * dt, &w.x_next, &qp_.A[k],
                         &qp_.B[k]);
    w.finite = w.x_next.allFinite() && qp_.A[k].allFinite() && qp_.B[k].allFinite();
    if (exact && w.finite) {
      w.lambda = pi_[k];
      if (w.lambda.isZero(0.0)) {
        w.H.setZero();
      } else {
        steps_[k]->WeightedHessian(*workspaces_[slot], w.x, w.u, t0 + k * dt, w.lambda, &w.H);
        w.finite = w.H.allFinite();
      }
    }
  });
  eval_s_ += Seconds(start);
  for (const Interval& w : work_)
    if (!w.finite) return false;
  return true;
}

bool SqpSolver::BuildQp() {
  const bool exact = options_.hessian == Hessian::kExact;
  const Eigen::MatrixXd& Xr = tr_->X_ref();
  const Eigen::MatrixXd& Ur = tr_->U_ref();
  for (int k = 0; k < N_; ++k) {
    Interval& w = work_[k];
    const auto x = z_.segment(tr_->state_offset(k), nx_);
    const auto u = z_.segment(tr_->control_offset(k), nu_);
    if (exact) {
      // Cost plus curvature over [x; u], each eigenvalue floored.
      w.block = w.H;
      w.block.topLeftCorner(nx_, nx_) += (2.0 * w_) * Q_;
      w.block.bottomRightCorner(nu_, nu_) += (2.0 * w_) * R_;
      if (!ProjectEigenvalues(&w.block, options_.hessian_floor, &w.eig, &w.tmp)) return false;
      qp_.Q[k] = w.block.topLeftCorner(nx_, nx_);
      qp_.R[k] = w.block.bottomRightCorner(nu_, nu_);
      qp_.S[k] = w.block.bottomLeftCorner(nu_, nx_);
    } else {
      qp_.Q[k] = (2.0 * w_) * Q_;
      qp_.R[k] = (2.0 * w_) * R_;
      qp_.S[k].setZero();
    }
    ex_ = x - Xr.row(k).transpose();
    qp_.q[k].noalias() = (2.0 * w_) * Q_ * ex_;
    eu_ = u - Ur.row(k).transpose();
    qp_.r[k].noalias() = (2.0 * w_) * R_ * eu_;
    qp_.b[k] = w.x_next - z_.segment(tr_->state_offset(k + 1), nx_);
    qp_.lx[k] = xl_ - x;
    qp_.ux[k] = xu_ - x;
    qp_.lu[k] = ul_ - u;
    qp_.uu[k] = uu_ - u;
  }
  const auto xN = z_.segment(tr_->state_offset(N_), nx_);
  qp_.Q[N_] = 2.0 * QN_;
  ex_ = xN - Xr.row(N_).transpose();
  qp_.q[N_].noalias() = 2.0 * QN_ * ex_;
  qp_.lx[N_] = xN_lo_ - xN;
  qp_.ux[N_] = xN_hi_ - xN;
  return true;
}

double SqpSolver::KktResidual() {
  const Eigen::MatrixXd& Xr = tr_->X_ref();
  const Eigen::MatrixXd& Ur = tr_->U_ref();
  double r = 0.0;
  const auto upd = [&r](double v) {
    if (!(v <= r)) r = std::isnan(v) ? kInf : std::max(r, v);
  };
  // Complementarity of one bound pair (and sign of its multipliers).
  const auto bounds = [&](const auto& v, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                          const Eigen::VectorXd& ll, const Eigen::VectorXd& lu) {
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      upd(std::max({lo(i) - v(i), v(i) - hi(i), 0.0}));
      upd(-ll(i));
      upd(-lu(i));
      upd(std::isfinite(lo(i)) ? std::abs(ll(i) * (v(i) - lo(i))) : std::abs(ll(i)));
      upd(std::isfinite(hi(i)) ? std::abs(lu(i) * (hi(i) - v(i))) : std::abs(lu(i)));
    }
  };
  for (int k = 0; k < N_; ++k) {
    const auto u = z_.segment(tr_->control_offset(k), nu_);
    eu_ = u - Ur.row(k).transpose();
    gu_.noalias() = (2.0 * w_) * R_ * eu_;
    gu_.noalias() += qp_.B[k].transpose() * pi_[k];
    gu_ += lam_uu_[k] - lam_lu_[k];
    upd(gu_.lpNorm<Eigen::Infinity>());
    bounds(u, ul_, uu_, lam_lu_[k], lam_uu_[k]);
  }
  for (int k = 1; k <= N_; ++k) {
    const auto x = z_.segment(tr_->state_offset(k), nx_);
    ex_ = x - Xr.row(k).transpose();
    if (k < N_) {
      gx_.noalias() = (2.0 * w_) * Q_ * ex_;
      gx_.noalias() += qp_.A[k].transpose() * pi_[k];
    } else {
      gx_.noalias() = 2.0 * QN_ * ex_;
    }
    gx_ += lam_ux_[k] - lam_lx_[k] - pi_[k - 1];
    upd(gx_.lpNorm<Eigen::Infinity>());
    if (k < N_) bounds(x, xl_, xu_, lam_lx_[k], lam_ux_[k]);
    else bounds(x, xN_lo_, xN_hi_, lam_lx_[k], lam_ux_[k]);
  }
  upd((z_.segment(tr_->state_offset(0), nx_) - tr_->x0()).lpNorm<Eigen::Infinity>());
  for (int k = 0; k < N_; ++k)
    upd((work_[k].x_next - z_.segment(tr_->state_offset(k + 1), nx_)).lpNorm<Eigen::Infinity>());
  return r;
}

// J(z), and ||c(z)||_1 over the equalities (x_0 row, defects, terminal),
// with the defects from the intervals' trial_next (filled by the caller).
double SqpSolver::Merit(const Eigen::VectorXd& z, double nu, double* objective, double* l1) {
  const Eigen::MatrixXd& Xr = tr_->X_ref();
  const Eigen::MatrixXd& Ur = tr_->U_ref();
  double J = 0.0, c = 0.0;
  for (int k = 0; k <= N_; ++k) {
    ex_ = z.segment(tr_->state_offset(k), nx_) - Xr.row(k).transpose();
    gx_.noalias() = (k < N_ ? Q_ : QN_) * ex_;
    J += (k < N_ ? w_ : 1.0) * ex_.dot(gx_);
  }
  for (int k = 0; k < N_; ++k) {
    eu_ = z.segment(tr_->control_offset(k), nu_) - Ur.row(k).transpose();
    gu_.noalias() = R_ * eu_;
    J += w_ * eu_.dot(gu_);
  }
  c += (z.segment(tr_->state_offset(0), nx_) - tr_->x0()).lpNorm<1>();
  for (int k = 0; k < N_; ++k)
    c += (work_[k].trial_next - z.segment(tr_->state_offset(k + 1), nx_)).lpNorm<1>();
  if (terminal_) c += (z.segment(tr_->state_offset(N_), nx_) - Xr.row(N_).transpose()).lpNorm<1>();
  *objective = J;
  *l1 = c;
  const double phi = J + nu * c;
  return std::isfinite(phi) ? phi : kInf;
}

// Phi at z into every interval's trial_next.
namespace {
template <class Steps, class Work, class Workers, class Tr, class Workspaces>
void EvaluateIntervals(const Eigen::VectorXd& z, Steps& steps, Work& work, Workers& workers,
                       const Tr& tr, int N, int nx, int nu, Workspaces& workspaces) {
  const double t0 = tr.t0(), dt = tr.dt();
  workers.ForEach(N, [&](int k, int slot) {
    auto& w = work[k];
    w.x = z.segment(tr.state_offset(k), nx);
    w.u = z.segment(tr.control_offset(k), nu);
    steps[k]->Evaluate(*workspaces[slot], w.x, w.u, t0 + k * dt, &w.trial_next);
  });
}
}  // namespace

void SqpSolver::Measure(const Eigen::VectorXd& z, double* equality, double* bounds) {
  double e = (z.segment(tr_->state_offset(0), nx_) - tr_->x0()).lpNorm<Eigen::Infinity>();
  for (int k = 0; k < N_; ++k)
    e = std::max(
        e,
        (work_[k].trial_next - z.segment(tr_->state_offset(k + 1), nx_)).lpNorm<Eigen::Infinity>());
  if (terminal_)
    e = std::max(e, (z.segment(tr_->state_offset(N_), nx_) - tr_->X_ref().row(N_).transpose())
                        .lpNorm<Eigen::Infinity>());
  double b = 0.0;
  for (int k = 0; k < N_; ++k) {
    const auto u = z.segment(tr_->control_offset(k), nu_);
    b = std::max({b, (ul_ - u).maxCoeff(), (u - uu_).maxCoeff()});
  }
  for (int k = 1; k <= N_; ++k) {
    const auto x = z.segment(tr_->state_offset(k), nx_);
    b = std::max({b, (xl_ - x).maxCoeff(), (x - xu_).maxCoeff()});
  }
  *equality = e;
  *bounds = b;
}

SqpSolver::Summary SqpSolver::Finish(Summary s, Status status, const char* message) {
  s.status = status;
  s.success = status == Status::kConverged || status == Status::kRtiStep;
  s.message = message;
  s.has_iterate = z_.allFinite();
  if (s.has_iterate) {
    const auto start = Clock::now();
    EvaluateIntervals(z_, steps_, work_, *workers_, *tr_, N_, nx_, nu_, workspaces_);
    eval_s_ += Seconds(start);
    double l1 = 0.0;
    Merit(z_, 0.0, &s.objective, &l1);
    Measure(z_, &s.constraint_violation, &s.bound_violation);
  }
  StoreMultipliers();
  s.eval_wall_s = eval_s_;
  return s;
}

SqpSolver::Summary SqpSolver::Solve(const Eigen::VectorXd& z0,
                                    const IpoptSolver::Multipliers* warm) {
  if (collocation_) return collocation_->Solve(z0, warm);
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
    if (z0.size() != tr_->num_variables()) Load(z0, nullptr, true);  // throws
    z_ = z0;
    return done(Status::kInvalidInput, "the initial guess is not finite");
  }
  Load(z0, warm, true);
  nu_merit_ = 0.0;
  const int n = tr_->num_variables();
  while (true) {
    if (!Linearize())
      return done(Status::kInvalidInput, "a model value or derivative is not finite");
    s.kkt_residual = KktResidual();
    if (s.kkt_residual <= options_.tol) return done(Status::kConverged, "");
    if (s.iterations >= options_.max_iter) return done(Status::kMaxIterations, "iteration limit");
    if (options_.max_wall_time > 0.0 && Seconds(start) > options_.max_wall_time)
      return done(Status::kMaxWallTime, "wall-time limit");
    if (!BuildQp()) return done(Status::kQpFailure, "Hessian regularisation failed");
    qp_.x0.setZero();  // x_0 = x0 already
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

    // Step and merit.
    double dual = 0.0;
    for (int k = 0; k < N_; ++k) {
      d_.segment(tr_->control_offset(k), nu_) = qp_sol_.u[k];
      dual = std::max(dual, qp_sol_.pi[k].lpNorm<Eigen::Infinity>());
    }
    for (int k = 0; k <= N_; ++k) d_.segment(tr_->state_offset(k), nx_) = qp_sol_.x[k];
    dual = std::max(dual, qp_sol_.lambda_x0.lpNorm<Eigen::Infinity>());
    if (terminal_)
      dual = std::max(dual, (qp_sol_.lam_lx[N_] - qp_sol_.lam_ux[N_]).lpNorm<Eigen::Infinity>());
    if (nu_merit_ < dual) nu_merit_ = 1.1 * dual + 1e-4;
    // phi and D at z from the linearisation (trial_next <- Phi(z)).
    double grad_d = 0.0;
    for (int k = 0; k < N_; ++k) {
      work_[k].trial_next = work_[k].x_next;
      grad_d += qp_.q[k].dot(qp_sol_.x[k]) + qp_.r[k].dot(qp_sol_.u[k]);
    }
    grad_d += qp_.q[N_].dot(qp_sol_.x[N_]);
    double J0 = 0.0, c0 = 0.0;
    const double phi0 = Merit(z_, nu_merit_, &J0, &c0);
    const double D = grad_d - nu_merit_ * c0;
    double alpha = 1.0;
    bool accepted = false;
    while (alpha >= options_.min_step) {
      z_trial_ = z_ + alpha * d_;
      const auto t_eval = Clock::now();
      EvaluateIntervals(z_trial_, steps_, work_, *workers_, *tr_, N_, nx_, nu_, workspaces_);
      eval_s_ += Seconds(t_eval);
      double J = 0.0, c = 0.0;
      const double phi = Merit(z_trial_, nu_merit_, &J, &c);
      if (phi <= phi0 + options_.armijo * alpha * std::min(D, 0.0) + 1e-12 * std::abs(phi0)) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) return done(Status::kLineSearchFailure, "no step length decreases the l1 merit");
    z_.swap(z_trial_);
    (void)n;
    const double a = alpha;
    for (int k = 0; k < N_; ++k) {
      pi_[k] += a * (qp_sol_.pi[k] - pi_[k]);
      lam_lu_[k] += a * (qp_sol_.lam_lu[k] - lam_lu_[k]);
      lam_uu_[k] += a * (qp_sol_.lam_uu[k] - lam_uu_[k]);
    }
    for (int k = 0; k <= N_; ++k) {
      lam_lx_[k] += a * (qp_sol_.lam_lx[k] - lam_lx_[k]);
      lam_ux_[k] += a * (qp_sol_.lam_ux[k] - lam_ux_[k]);
    }
    lam_lx_[0].setZero();
    lam_ux_[0].setZero();
    lambda_x0_ += a * (qp_sol_.lambda_x0 - lambda_x0_);
  }
}

void SqpSolver::Prepare(const Eigen::VectorXd& z0, const IpoptSolver::Multipliers* warm) {
  if (collocation_) return collocation_->Prepare(z0, warm);
  const auto start = Clock::now();
  eval_s_ = 0.0;
  prepared_ = true;
  prepare_status_ = Status::kNotSolved;
  if (!z0.allFinite()) {
    if (z0.size() != tr_->num_variables()) Load(z0, nullptr, false);  // throws
    z_ = z0;
    prepare_status_ = Status::kInvalidInput;
  } else {
    Load(z0, warm, false);
    if (!Linearize() || !BuildQp()) prepare_status_ = Status::kInvalidInput;
  }
  prepare_s_ = Seconds(start);
}

SqpSolver::Summary SqpSolver::Feedback() {
  if (collocation_) return collocation_->Feedback();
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
  qp_.x0 = tr_->x0() - z_.segment(tr_->state_offset(0), nx_);
  // The x_0 bounds against the measured state (the NLP's feasibility).
  qp_.lx[0] = xl_ - z_.segment(tr_->state_offset(0), nx_);
  qp_.ux[0] = xu_ - z_.segment(tr_->state_offset(0), nx_);
  const auto status = qp_solver_->Solve(qp_, &qp_sol_);
  s.iterations = 1;
  s.qp_iterations = qp_sol_.iterations;
  if (status == StagewiseQpSolution::Status::kInfeasible)
    return done(Status::kQpInfeasible, qp_sol_.message);
  if (status == StagewiseQpSolution::Status::kInvalidInput)
    return done(Status::kInvalidInput, qp_sol_.message);
  if (status != StagewiseQpSolution::Status::kConverged)
    return done(Status::kQpFailure, qp_sol_.message);
  for (int k = 0; k < N_; ++k) {
    z_.segment(tr_->control_offset(k), nu_) += qp_sol_.u[k];
    pi_[k] = qp_sol_.pi[k];
    lam_lu_[k] = qp_sol_.lam_lu[k];
    lam_uu_[k] = qp_sol_.lam_uu[k];
  }
  for (int k = 0; k <= N_; ++k) {
    z_.segment(tr_->state_offset(k), nx_) += qp_sol_.x[k];
    lam_lx_[k] = qp_sol_.lam_lx[k];
    lam_ux_[k] = qp_sol_.lam_ux[k];
  }
  lambda_x0_ = qp_sol_.lambda_x0;
  return done(Status::kRtiStep, "");
}

}  // namespace nmpc
