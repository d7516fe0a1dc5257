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
  // The workers' AD tapes are sized before the first solve (a worker's first
  // Hessian otherwise grows them, 1.3-2.1 ms on the quadcopter, while the
  // calling thread waits for it).
  workers_ = std::make_unique<IntervalWorkers>(num_threads, [this] { plant_.PrepareThread(); });
}

Transcription::Transcription(const OptimalControlProblem& problem, int num_control_knots,
                             int num_state_knots)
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
  Q_ = 0.5 * (problem.Q + problem.Q.transpose());
  QN_ = 0.5 * (problem.QN + problem.QN.transpose());
  R_ = 0.5 * (problem.R + problem.R.transpose());
  num_variables_ = num_control_knots_ * nu_ + num_state_knots_ * nx_;
  const double inf = std::numeric_limits<double>::infinity();
  z_lower_.setConstant(num_variables_, -inf);
  z_upper_.setConstant(num_variables_, inf);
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
}

void Transcription::SetProblemData(double t0, const Eigen::VectorXd& x0,
                                   const Eigen::MatrixXd& X_ref, const Eigen::MatrixXd& U_ref) {
  if (x0.size() != nx_)
    throw std::invalid_argument(fmt::format("x0 must have {} entries, got {}", nx_, x0.size()));
  if (X_ref.rows() != N_ + 1 || X_ref.cols() != nx_)
    throw std::invalid_argument(fmt::format("X_ref must be {}x{}, got {}x{}", N_ + 1, nx_,
                                            X_ref.rows(), X_ref.cols()));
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
  for (int k = 0; k < num_state_knots_; ++k)
    z.segment(state_offset(k), nx_) = X.row(k).transpose();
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
  return out;
}

}  // namespace nmpc
