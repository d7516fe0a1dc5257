#include "nmpc_sim/ocp/transcription.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace nmpc {

Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> NonzeroMask(const Eigen::MatrixXd& m) {
  return m.array() != 0.0;
}

std::vector<int> IndexRange(int first, int count) {
  std::vector<int> out(count);
  for (int i = 0; i < count; ++i) out[i] = first + i;
  return out;
}

namespace {
const OptimalControlProblem& Validated(const OptimalControlProblem& problem) {
  std::string error;
  if (!problem.IsValid(&error))
    throw std::invalid_argument("invalid optimal control problem: " + error);
  return problem;
}
}  // namespace

void Transcription::SetNumThreads(int num_threads) {
  if (num_threads == workers_->num_threads()) return;
  workers_ = std::make_unique<IntervalWorkers>(num_threads);
  // Every slot's workspace is made (and sized) here, before the first solve:
  // a worker growing its tapes in its first Hessian would keep the calling
  // thread waiting.
  workspaces_.resize(num_threads);
  for (auto& ws : workspaces_)
    if (!ws) ws = plant_.MakeWorkspace();
}

Transcription::Transcription(const OptimalControlProblem& problem, int num_control_knots,
                             int num_state_knots, bool midpoint_rows)
    : problem_(Validated(problem)),
      plant_(*problem.plant),
      nx_(problem.num_states()),
      nu_(problem.num_controls()),
      N_(problem.N),
      dt_(problem.dt),
      stage_weight_(problem.dt_weighted ? problem.dt : 1.0),
      workers_(std::make_unique<IntervalWorkers>(1)),
      num_control_knots_(num_control_knots),
      num_state_knots_(num_state_knots) {
  workspaces_.push_back(plant_.MakeWorkspace());
  Q_ = 0.5 * (problem.Q + problem.Q.transpose());
  QN_ = 0.5 * (problem.QN + problem.QN.transpose());
  R_ = 0.5 * (problem.R + problem.R.transpose());
  if (problem_.path_constraints)
    path_ = std::make_unique<PathRows>(*problem_.path_constraints, N_, num_control_knots_,
                                       midpoint_rows);
  if (problem.R_du.size() != 0) R_du_ = 0.5 * (problem.R_du + problem.R_du.transpose());
  num_variables_ = num_control_knots_ * nu_ + num_state_knots_ * nx_ + num_slacks();
  const double inf = std::numeric_limits<double>::infinity();
  z_lower_.setConstant(num_variables_, -inf);
  z_upper_.setConstant(num_variables_, inf);
  if (path_) {
    Eigen::VectorXd lo, up;
    path_->SlackBounds(&lo, &up);
    z_lower_.tail(num_slacks()) = lo;
    z_upper_.tail(num_slacks()) = up;
    knot_x_.setZero(nx_);
    knot_u_.setZero(nu_);
  }
  if (R_du_.size()) {
    rate_block_.setZero(2 * nu_, 2 * nu_);
    rate_block_.topLeftCorner(nu_, nu_) = R_du_;
    rate_block_.bottomRightCorner(nu_, nu_) = R_du_;
    rate_block_.topRightCorner(nu_, nu_) = -R_du_;
    rate_block_.bottomLeftCorner(nu_, nu_) = -R_du_;
    rate_d_.setZero(nu_);
  }
  for (int k = 0; k < num_control_knots_; ++k) {
    if (problem.u_lower.size()) z_lower_.segment(control_offset(k), nu_) = problem.u_lower;
    if (problem.u_upper.size()) z_upper_.segment(control_offset(k), nu_) = problem.u_upper;
  }
  for (int k = 0; k < num_state_knots_; ++k) {
    if (problem.x_lower.size()) z_lower_.segment(state_offset(k), nx_) = problem.x_lower;
    if (problem.x_upper.size()) z_upper_.segment(state_offset(k), nx_) = problem.x_upper;
  }
  x0_.setZero(nx_);
  X_ref_.setZero(N_ + 1, nx_);
  U_ref_.setZero(num_control_knots_, nu_);
  cost_ex_.setZero(nx_);
  cost_wx_.setZero(nx_);
  cost_eu_.setZero(nu_);
  cost_wu_.setZero(nu_);
}

double Transcription::StateCost(int k, const ConstVectorRef& x) {
  cost_ex_ = x - X_ref_.row(k).transpose();
  cost_wx_.noalias() = StateWeight(k) * cost_ex_;
  return StateStageWeight(k) * cost_ex_.dot(cost_wx_);
}

void Transcription::StateCostGradient(int k, const ConstVectorRef& x, VectorRef gradient) {
  cost_ex_ = x - X_ref_.row(k).transpose();
  gradient.noalias() = (2.0 * StateStageWeight(k)) * StateWeight(k) * cost_ex_;
}

double Transcription::ControlCost(int k, const ConstVectorRef& u) {
  cost_eu_ = u - U_ref_.row(k).transpose();
  cost_wu_.noalias() = R_ * cost_eu_;
  return ControlStageWeight() * cost_eu_.dot(cost_wu_);
}

void Transcription::ControlCostGradient(int k, const ConstVectorRef& u, VectorRef gradient) {
  cost_eu_ = u - U_ref_.row(k).transpose();
  gradient.noalias() = (2.0 * ControlStageWeight()) * R_ * cost_eu_;
}

void Transcription::FinalizeStructures(int num_constraints) {
  num_constraints_ = num_constraints;
  jacobian_.Finalize();
  hessian_.Finalize();
}

void Transcription::VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  *lower = z_lower_;
  *upper = z_upper_;
}

void Transcription::ConstraintBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  lower->setZero(num_constraints_);
  upper->setZero(num_constraints_);
  if (!path_) return;
  Eigen::VectorXd lo, up;
  path_->RowBounds(&lo, &up);
  lower->segment(path_row0_, path_->num_rows()) = lo;
  upper->segment(path_row0_, path_->num_rows()) = up;
}

void Transcription::SetPreviousControl(const Eigen::VectorXd& u_previous) {
  if (u_previous.size() != 0 && u_previous.size() != nu_)
    throw std::invalid_argument(fmt::format(
        "the previous control must have {} entries (or none), got {}", nu_, u_previous.size()));
  if (u_previous.size() != 0 && !u_previous.allFinite())
    throw std::invalid_argument("the previous control is not finite");
  u_previous_ = u_previous;
}

void Transcription::RegisterSlackBlocks(int row0) {
  path_row0_ = row0;
  if (!path_) return;
  for (int j = 0; j < num_slacks(); ++j) {
    const PathRows::Slack& s = path_->slacks()[static_cast<std::size_t>(j)];
    const int var = slack_offset() + j;
    jac_slack_.push_back(jacobian_.AddBlock({row0 + s.row}, {var}));
    hess_slack_.push_back(s.l2 ? hessian_.AddBlock({var}, {var}) : -1);
  }
}

void Transcription::RegisterKnotPathBlocks() {
  if (!path_) return;
  for (const PathRows::Entry& e : path_->entries()) {
    if (e.midpoint) {
      jac_path_.push_back(-1);
      hess_path_.push_back(-1);
      continue;
    }
    std::vector<int> cols = IndexRange(state_offset(e.knot), nx_);
    const bool u = path_->reads_control(e);
    if (u) {
      const std::vector<int> us = IndexRange(control_offset(e.knot), nu_);
      cols.insert(cols.end(), us.begin(), us.end());
    }
    const int nc = static_cast<int>(cols.size());
    const Eigen::Array<bool, -1, -1> jmask = path_->JacobianMask(e.group).leftCols(nc);
    jac_path_.push_back(jacobian_.AddBlock(IndexRange(path_row0_ + e.row0, e.count), cols, jmask));
    if (path_->HasCurvature(e.group)) {
      const Eigen::Array<bool, -1, -1> hmask = path_->HessianMask(e.group).topLeftCorner(nc, nc);
      hess_path_.push_back(hessian_.AddBlock(cols, cols, hmask));
    } else {
      hess_path_.push_back(-1);
    }
  }
}

void Transcription::RegisterRateBlocks() {
  if (!R_du_.size()) return;
  hess_rate0_ = hessian_.AddBlock(IndexRange(control_offset(0), nu_),
                                  IndexRange(control_offset(0), nu_), NonzeroMask(R_du_));
  for (int k = 1; k < num_control_knots_; ++k) {
    const std::vector<int> us = IndexRange(control_offset(k - 1), 2 * nu_);
    hess_rate_.push_back(hessian_.AddBlock(us, us, NonzeroMask(rate_block_)));
  }
}

void Transcription::KnotPathConstraints(const ConstVectorRef& z, VectorRef c) {
  if (!path_) return;
  for (const PathRows::Entry& e : path_->entries()) {
    if (e.midpoint) continue;
    const double* x = z.data() + state_offset(e.knot);
    const double* u = path_->reads_control(e) ? z.data() + control_offset(e.knot) : nullptr;
    c.segment(path_row0_ + e.row0, e.count) = path_->Evaluate(e, x, u, KnotTime(e.knot));
  }
  SlackConstraintTerms(z, c);
}

void Transcription::KnotPathJacobian(const ConstVectorRef& z, double* values) {
  if (!path_) return;
  const auto& entries = path_->entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const PathRows::Entry& e = entries[i];
    if (e.midpoint) continue;
    const bool reads_u = path_->reads_control(e);
    const double* x = z.data() + state_offset(e.knot);
    const double* u = reads_u ? z.data() + control_offset(e.knot) : nullptr;
    const Eigen::MatrixXd& J = path_->Jacobian(e, x, u, KnotTime(e.knot));
    jacobian_.Add(jac_path_[i], J.leftCols(reads_u ? nx_ + nu_ : nx_), 1.0, values);
  }
  SlackJacobian(values);
}

void Transcription::KnotPathHessian(const ConstVectorRef& z, const ConstVectorRef& lambda,
                                    double* values) {
  if (!path_) return;
  const auto& entries = path_->entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (hess_path_[i] < 0) continue;
    const PathRows::Entry& e = entries[i];
    const auto mu = lambda.segment(path_row0_ + e.row0, e.count);
    if (mu.isZero(0.0)) continue;
    const bool reads_u = path_->reads_control(e);
    const double* x = z.data() + state_offset(e.knot);
    const double* u = reads_u ? z.data() + control_offset(e.knot) : nullptr;
    const Eigen::MatrixXd& H = path_->Hessian(e, x, u, KnotTime(e.knot), mu.data());
    const int nc = reads_u ? nx_ + nu_ : nx_;
    hessian_.Add(hess_path_[i], H.topLeftCorner(nc, nc), 1.0, values);
  }
}

void Transcription::SlackConstraintTerms(const ConstVectorRef& z, VectorRef c) const {
  if (!path_) return;
  for (int j = 0; j < num_slacks(); ++j) {
    const PathRows::Slack& s = path_->slacks()[static_cast<std::size_t>(j)];
    c(path_row0_ + s.row) += s.sign * z(slack_offset() + j);
  }
}

void Transcription::SlackJacobian(double* values) const {
  if (!path_) return;
  Eigen::Matrix<double, 1, 1> one;
  for (int j = 0; j < num_slacks(); ++j) {
    one(0, 0) = path_->slacks()[static_cast<std::size_t>(j)].sign;
    jacobian_.Add(jac_slack_[static_cast<std::size_t>(j)], one, 1.0, values);
  }
}

void Transcription::SlackHessian(double sigma_f, double* values) const {
  if (!path_) return;
  Eigen::Matrix<double, 1, 1> w;
  for (int j = 0; j < num_slacks(); ++j) {
    if (hess_slack_[static_cast<std::size_t>(j)] < 0) continue;
    w(0, 0) = 2.0 * path_->slacks()[static_cast<std::size_t>(j)].weight;
    hessian_.Add(hess_slack_[static_cast<std::size_t>(j)], w, sigma_f, values);
  }
}

double Transcription::ExtraObjective(const ConstVectorRef& z) {
  double J = 0.0;
  if (path_ && num_slacks() > 0) J += path_->SlackCost(z.segment(slack_offset(), num_slacks()));
  if (!R_du_.size()) return J;
  const double w = ControlStageWeight();
  if (u_previous_.size()) {
    rate_d_ = z.segment(control_offset(0), nu_) - u_previous_;
    J += w * rate_d_.dot(R_du_ * rate_d_);
  }
  for (int k = 1; k < num_control_knots_; ++k) {
    rate_d_ = z.segment(control_offset(k), nu_) - z.segment(control_offset(k - 1), nu_);
    J += w * rate_d_.dot(R_du_ * rate_d_);
  }
  return J;
}

void Transcription::ExtraGradient(const ConstVectorRef& z, VectorRef gradient) {
  if (path_ && num_slacks() > 0)
    path_->SlackGradient(z.segment(slack_offset(), num_slacks()),
                         gradient.segment(slack_offset(), num_slacks()));
  if (!R_du_.size()) return;
  const double w2 = 2.0 * ControlStageWeight();
  if (u_previous_.size()) {
    rate_d_ = z.segment(control_offset(0), nu_) - u_previous_;
    gradient.segment(control_offset(0), nu_).noalias() += w2 * R_du_ * rate_d_;
  }
  for (int k = 1; k < num_control_knots_; ++k) {
    rate_d_ = z.segment(control_offset(k), nu_) - z.segment(control_offset(k - 1), nu_);
    gradient.segment(control_offset(k), nu_).noalias() += w2 * R_du_ * rate_d_;
    gradient.segment(control_offset(k - 1), nu_).noalias() -= w2 * R_du_ * rate_d_;
  }
}

void Transcription::RateHessian(double sigma_f, double* values) const {
  if (!R_du_.size()) return;
  const double scale = 2.0 * sigma_f * ControlStageWeight();
  if (u_previous_.size()) hessian_.Add(hess_rate0_, R_du_, scale, values);
  for (int k = 1; k < num_control_knots_; ++k)
    hessian_.Add(hess_rate_[static_cast<std::size_t>(k - 1)], rate_block_, scale, values);
}

void Transcription::AddRateHessianDense(double sigma_f, Eigen::MatrixXd* H) const {
  if (!R_du_.size()) return;
  const double scale = 2.0 * sigma_f * ControlStageWeight();
  if (u_previous_.size()) H->block(control_offset(0), control_offset(0), nu_, nu_) += scale * R_du_;
  for (int k = 1; k < num_control_knots_; ++k)
    H->block(control_offset(k - 1), control_offset(k - 1), 2 * nu_, 2 * nu_) += scale * rate_block_;
}

void Transcription::ShiftPathMultipliers(const Eigen::VectorXd& lambda,
                                         Eigen::VectorXd* out) const {
  if (!path_) return;
  for (int r = 0; r < path_->num_rows(); ++r)
    (*out)(path_row0_ + r) = lambda(path_row0_ + path_->ShiftSourceRow(r));
}

void Transcription::SetProblemData(double t0, const Eigen::VectorXd& x0,
                                   const Eigen::MatrixXd& X_ref, const Eigen::MatrixXd& U_ref) {
  if (x0.size() != nx_)
    throw std::invalid_argument(fmt::format("x0 must have {} entries, got {}", nx_, x0.size()));
  if (X_ref.rows() != N_ + 1 || X_ref.cols() != nx_)
    throw std::invalid_argument(
        fmt::format("X_ref must be {}x{}, got {}x{}", N_ + 1, nx_, X_ref.rows(), X_ref.cols()));
  if (U_ref.rows() != num_control_knots_ || U_ref.cols() != nu_)
    throw std::invalid_argument(fmt::format("U_ref must be {}x{}, got {}x{}", num_control_knots_,
                                            nu_, U_ref.rows(), U_ref.cols()));
  t0_ = t0;
  x0_ = x0;
  X_ref_ = X_ref;
  U_ref_ = U_ref;
}

Eigen::VectorXd Transcription::MakeGuess(const Eigen::MatrixXd& X, const Eigen::MatrixXd& U) const {
  if (U.rows() != num_control_knots_ || U.cols() != nu_)
    throw std::invalid_argument(fmt::format("control guess must be {}x{}, got {}x{}",
                                            num_control_knots_, nu_, U.rows(), U.cols()));
  if (num_state_knots_ > 0 && (X.rows() != num_state_knots_ || X.cols() != nx_))
    throw std::invalid_argument(fmt::format("state guess must be {}x{}, got {}x{}",
                                            num_state_knots_, nx_, X.rows(), X.cols()));
  Eigen::VectorXd z(num_variables_);
  for (int k = 0; k < num_control_knots_; ++k)
    z.segment(control_offset(k), nu_) = U.row(k).transpose();
  for (int k = 0; k < num_state_knots_; ++k) z.segment(state_offset(k), nx_) = X.row(k).transpose();
  z.tail(num_slacks()).setZero();
  return z;
}

void Transcription::Extract(const Eigen::VectorXd& z, Eigen::MatrixXd* X, Eigen::MatrixXd* U) {
  U->resize(num_control_knots_, nu_);
  for (int k = 0; k < num_control_knots_; ++k)
    U->row(k) = z.segment(control_offset(k), nu_).transpose();
  X->resize(num_state_knots_, nx_);
  for (int k = 0; k < num_state_knots_; ++k)
    X->row(k) = z.segment(state_offset(k), nx_).transpose();
}

Eigen::VectorXd Transcription::Shift(const Eigen::VectorXd& z) const {
  Eigen::VectorXd out(z.size());
  for (int k = 0; k < num_control_knots_; ++k) {
    const int from = std::min(k + 1, num_control_knots_ - 1);
    out.segment(control_offset(k), nu_) = z.segment(control_offset(from), nu_);
  }
  for (int k = 0; k < num_state_knots_; ++k) {
    const int from = std::min(k + 1, num_state_knots_ - 1);
    out.segment(state_offset(k), nx_) = z.segment(state_offset(from), nx_);
  }
  for (int j = 0; j < num_slacks(); ++j)
    out(slack_offset() + j) = z(slack_offset() + path_->ShiftSourceSlack(j));
  return out;
}

}  // namespace nmpc
