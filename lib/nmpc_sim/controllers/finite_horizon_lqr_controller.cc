#include "nmpc_sim/controllers/finite_horizon_lqr_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <boost/numeric/odeint.hpp>

namespace nmpc {

TimeVaryingMatrix FiniteHorizonLqrProblem::Constant(const Eigen::MatrixXd& M) {
  return [M](double) { return M; };
}

bool FiniteHorizonLqrProblem::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!std::isfinite(t0) || !std::isfinite(tf) || !(tf > t0))
    return fail(fmt::format("the horizon must satisfy t0 < tf (finite), got [{}, {}]", t0, tf));
  if (!nominal) return fail("a nominal trajectory is required");
  if (!Q) return fail("Q(t) is required");
  if (!R) return fail("R(t) is required");
  if (Qf.size() == 0 || !Qf.allFinite()) return fail("Qf must be a finite, non-empty matrix");
  if (desired && (desired->num_states() != nominal->num_states() ||
                  desired->num_controls() != nominal->num_controls()))
    return fail("the desired reference and the nominal have different sizes");
  return true;
}

bool FiniteHorizonLqrOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(relative_tolerance >= 0.0) || !(absolute_tolerance >= 0.0) ||
      !(relative_tolerance + absolute_tolerance > 0.0))
    return fail("tolerances must be >= 0 and not both 0");
  if (!(max_step > 0.0)) return fail("max_step must be > 0");
  if (!(initial_step > 0.0)) return fail("initial_step must be > 0");
  if (max_steps < 1) return fail("max_steps must be >= 1");
  return true;
}

struct FiniteHorizonLqrController::TimeData {
  Eigen::VectorXd x0, x0dot, u0, xd, ud, f;
  Eigen::MatrixXd A, B, Q, R, N;
};

namespace {

Eigen::MatrixXd CheckedMatrix(const TimeVaryingMatrix& function, double t, Eigen::Index rows,
                              Eigen::Index cols, const char* name) {
  Eigen::MatrixXd M = function(t);
  if (M.rows() != rows || M.cols() != cols)
    throw std::invalid_argument(
        fmt::format("FiniteHorizonLqrController: {}(t = {}) must be {} x {}, got {} x {}", name, t,
                    rows, cols, M.rows(), M.cols()));
  if (!M.allFinite())
    throw std::invalid_argument(
        fmt::format("FiniteHorizonLqrController: {}(t = {}) is not finite", name, t));
  return M;
}

}  // namespace

FiniteHorizonLqrController::FiniteHorizonLqrController(std::shared_ptr<const Plant> plant,
                                                       FiniteHorizonLqrProblem problem,
                                                       const FiniteHorizonLqrOptions& options)
    : plant_(std::move(plant)), problem_(std::move(problem)), options_(options) {
  if (!plant_) throw std::invalid_argument("FiniteHorizonLqrController: plant is null");
  workspace_ = plant_->MakeWorkspace();
  std::string error;
  if (!problem_.IsValid(&error))
    throw std::invalid_argument("FiniteHorizonLqrController: invalid problem: " + error);
  if (!options_.IsValid(&error))
    throw std::invalid_argument("FiniteHorizonLqrController: invalid options: " + error);
  nx_ = plant_->num_states();
  nu_ = plant_->num_controls();
  if (problem_.nominal->num_states() != nx_ || problem_.nominal->num_controls() != nu_)
    throw std::invalid_argument(fmt::format(
        "FiniteHorizonLqrController: the nominal has {} states and {} controls, the {} plant "
        "{} and {}",
        problem_.nominal->num_states(), problem_.nominal->num_controls(), plant_->type_name(), nx_,
        nu_));
  if (problem_.Qf.rows() != nx_ || problem_.Qf.cols() != nx_)
    throw std::invalid_argument(
        fmt::format("FiniteHorizonLqrController: Qf must be {} x {}, got {} x {}", nx_, nx_,
                    problem_.Qf.rows(), problem_.Qf.cols()));
  if (!problem_.N) problem_.N = FiniteHorizonLqrProblem::Constant(Eigen::MatrixXd::Zero(nx_, nu_));
  if (!problem_.u_bounds.IsValid(nu_, &error))
    throw std::invalid_argument("FiniteHorizonLqrController: " + error);
  Solve();
}

const std::string& FiniteHorizonLqrController::type_name() const {
  static const std::string name = kTypeName;
  return name;
}

void FiniteHorizonLqrController::Evaluate(double t, TimeData* d, bool left_limit) const {
  problem_.nominal->Evaluate(t, &d->x0, &d->x0dot, &d->u0, left_limit);
  const Reference* desired = problem_.desired.get();
  if (desired && desired->has_state()) desired->State(t, &d->xd);
  else d->xd = d->x0;
  if (desired && desired->has_control()) desired->Control(t, &d->ud);
  else d->ud = d->u0;
  if (d->xd.size() != nx_ || d->ud.size() != nu_)
    throw std::invalid_argument("FiniteHorizonLqrController: desired trajectory has wrong size");
  plant_->Linearize(*workspace_, d->x0, d->u0, t, &d->f, &d->A, &d->B);
  d->Q = CheckedMatrix(problem_.Q, t, nx_, nx_, "Q");
  d->R = CheckedMatrix(problem_.R, t, nu_, nu_, "R");
  d->N = CheckedMatrix(problem_.N, t, nx_, nu_, "N");
}

// y = [vec(S) (column-major); s]; dy/dtau at t = -tau.
void FiniteHorizonLqrController::RiccatiRhs(double tau, const std::vector<double>& y,
                                            std::vector<double>* dy, bool left_limit) const {
  const double t = -tau;
  TimeData d;
  Evaluate(t, &d, left_limit);
  const Eigen::Map<const Eigen::MatrixXd> S_raw(y.data(), nx_, nx_);
  const Eigen::Map<const Eigen::VectorXd> s(y.data() + nx_ * nx_, nx_);
  const Eigen::MatrixXd S = 0.5 * (S_raw + S_raw.transpose());
  const Eigen::VectorXd c = d.f - d.x0dot;
  const Eigen::VectorXd xbd = d.xd - d.x0, ubd = d.ud - d.u0;
  const Eigen::VectorXd q_x = -d.Q * xbd - d.N * ubd;
  const Eigen::VectorXd r_u = -d.R * ubd - d.N.transpose() * xbd;
  const Eigen::LLT<Eigen::MatrixXd> R_llt(0.5 * (d.R + d.R.transpose()));
  if (R_llt.info() != Eigen::Success)
    throw std::runtime_error(
        fmt::format("FiniteHorizonLqrController: R(t = {}) is not positive definite", t));
  const Eigen::MatrixXd NSB = d.N + S * d.B;  // nx x nu
  const Eigen::MatrixXd SA = S * d.A;
  dy->resize(y.size());
  Eigen::Map<Eigen::MatrixXd> dS(dy->data(), nx_, nx_);
  Eigen::Map<Eigen::VectorXd> ds(dy->data() + nx_ * nx_, nx_);
  dS = d.Q - NSB * R_llt.solve(NSB.transpose()) + SA + SA.transpose();
  ds = q_x - NSB * R_llt.solve(r_u + d.B.transpose() * s) + d.A.transpose() * s + S * c;
}

void FiniteHorizonLqrController::Solve() {
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  const int size = nx_ * nx_ + nx_;
  const double tau_begin = -problem_.tf, tau_end = -problem_.t0;

  // Terminal conditions S(tf) = Qf, s(tf) = -Qf (xd(tf) - x0(tf)).
  TimeData d;
  Evaluate(problem_.tf, &d);
  State y(size), dy(size), y_new(size), dy_new(size);
  Eigen::Map<Eigen::MatrixXd>(y.data(), nx_, nx_) = problem_.Qf;
  Eigen::Map<Eigen::VectorXd>(y.data() + nx_ * nx_, nx_) = -problem_.Qf * (d.xd - d.x0);

  auto system = [this](const State& in, State& out, double tau) { RiccatiRhs(tau, in, &out); };
  auto system_left = [this](const State& in, State& out, double tau) {
    RiccatiRhs(tau, in, &out, /*left_limit=*/true);
  };
  auto stepper = odeint::make_controlled(options_.absolute_tolerance, options_.relative_tolerance,
                                         options_.max_step, odeint::runge_kutta_dopri5<State>());
  double tau = tau_begin;
  system(y, dy, tau);
  taus_.assign(1, tau);
  values_.assign(1, y);
  start_slopes_.clear();
  end_slopes_.clear();
  midpoints_.clear();
  double h = std::min(options_.initial_step, options_.max_step);
  const double min_step = 1e-14 * std::max(1.0, std::max(std::abs(tau_begin), std::abs(tau_end)));
  // Break points: the nominal's knots strictly inside the horizon, in tau.
  std::vector<double> stops;
  if (options_.break_at_knots) {
    const Eigen::VectorXd& knots = problem_.nominal->times();
    for (Eigen::Index k = knots.size() - 1; k >= 0; --k)
      if (knots(k) > problem_.t0 && knots(k) < problem_.tf) stops.push_back(-knots(k));
  }
  stops.push_back(tau_end);
  size_t next_stop = 0;
  int attempts = 0;
  while (tau < tau_end) {
    if (++attempts > options_.max_steps)
      throw std::runtime_error(fmt::format(
          "FiniteHorizonLqrController: the Riccati integration exceeded max_steps = {} at "
          "t = {}",
          options_.max_steps, -tau));
    while (stops[next_stop] <= tau) ++next_stop;
    const double stop = stops[next_stop];
    const double remaining = stop - tau;
    const bool last = h >= remaining;  // this step ends on the break point
    double step = last ? remaining : h;
    double tau_try = tau;
    const auto result = stepper.try_step(system, y, dy, tau_try, y_new, dy_new, step);
    if (result == odeint::success) {
      // The Dormand-Prince continuous extension (4th order) at the step's
      // midpoint, from the stages of the step just accepted.
      const double tau_new = last ? stop : tau_try;
      State y_mid(size);
      stepper.stepper().calc_state(0.5 * (tau + tau_new), y_mid, y, dy, tau, y_new, dy_new,
                                   tau_new);
      midpoints_.push_back(y_mid);
      start_slopes_.push_back(dy);
      end_slopes_.push_back(dy_new);
      tau = tau_new;
      y.swap(y_new);
      dy.swap(dy_new);
      // On a break point, restart with the derivative from the far side
      // (t < t_k); the stepper's FSAL derivative came from t > t_k.
      if (last && tau < tau_end) {
        system_left(y, dy, tau);
        stepper.reset();
      }
      for (double v : y)
        if (!std::isfinite(v))
          throw std::runtime_error(fmt::format(
              "FiniteHorizonLqrController: the Riccati solution became non-finite at t = {}",
              -tau));
      taus_.push_back(tau);
      values_.push_back(y);
      ++num_accepted_;
      // step is now the stepper's suggestion; after a step shortened to hit a
      // break point, keep the longer step that was planned.
      h = std::min(last ? std::max(step, h) : step, options_.max_step);
    } else {
      ++num_rejected_;
      h = step;
      if (h < min_step)
        throw std::runtime_error(fmt::format(
            "FiniteHorizonLqrController: the Riccati integration step collapsed to {:.3g} at "
            "t = {}",
            h, -tau));
    }
  }
}

void FiniteHorizonLqrController::CostToGo(double t, Eigen::MatrixXd* S, Eigen::VectorXd* s) const {
  if (std::isnan(t)) throw std::invalid_argument("FiniteHorizonLqrController: time is NaN");
  const double tau = -std::min(std::max(t, problem_.t0), problem_.tf);
  const int size = nx_ * nx_ + nx_;
  Eigen::VectorXd y(size);
  // Interval j with taus_[j] <= tau <= taus_[j + 1].
  const auto it = std::upper_bound(taus_.begin(), taus_.end(), tau);
  int j = static_cast<int>(it - taus_.begin()) - 1;
  j = std::max(0, std::min(j, static_cast<int>(taus_.size()) - 2));
  if (taus_.size() < 2) {
    y = Eigen::Map<const Eigen::VectorXd>(values_[0].data(), size);
  } else {
    // Quartic through y_j, y_j+1, their slopes and the stored midpoint:
    // cubic Hermite + 16 (y_mid - hermite(1/2)) r^2 (1 - r)^2.
    const double h = taus_[j + 1] - taus_[j];
    const double r = std::min(1.0, std::max(0.0, (tau - taus_[j]) / h));
    const double r2 = r * r, r3 = r2 * r;
    const double h00 = 2 * r3 - 3 * r2 + 1, h10 = r3 - 2 * r2 + r;
    const double h01 = -2 * r3 + 3 * r2, h11 = r3 - r2;
    const double bubble = 16.0 * r2 * (1.0 - r) * (1.0 - r);
    using Map = Eigen::Map<const Eigen::VectorXd>;
    const Map y0(values_[j].data(), size), y1(values_[j + 1].data(), size);
    const Map f0(start_slopes_[j].data(), size), f1(end_slopes_[j].data(), size);
    const Map ym(midpoints_[j].data(), size);
    y = h00 * y0 + (h * h10) * f0 + h01 * y1 + (h * h11) * f1 +
        bubble * (ym - 0.5 * (y0 + y1) - (h / 8.0) * (f0 - f1));
  }
  const Eigen::Map<const Eigen::MatrixXd> S_raw(y.data(), nx_, nx_);
  *S = 0.5 * (S_raw + S_raw.transpose());
  *s = y.tail(nx_);
}

Eigen::MatrixXd FiniteHorizonLqrController::Gain(double t) const {
  TimeData d;
  Evaluate(t, &d);
  Eigen::MatrixXd S;
  Eigen::VectorXd s;
  CostToGo(t, &S, &s);
  return d.R.llt().solve(d.N.transpose() + d.B.transpose() * S);
}

std::vector<double> FiniteHorizonLqrController::solution_times() const {
  std::vector<double> times(taus_.rbegin(), taus_.rend());
  for (double& t : times) t = -t;
  return times;
}

std::vector<double> FiniteHorizonLqrController::break_times() const {
  if (problem_.nominal->control() != NominalControl::kZeroOrder) return {};
  const Eigen::VectorXd& knots = problem_.nominal->times();
  return std::vector<double>(knots.data(), knots.data() + knots.size());
}

void FiniteHorizonLqrController::Compute(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) {
  ComputeUnclipped(t, x, u);
  problem_.u_bounds.Clip(u);
}

void FiniteHorizonLqrController::ComputeUnclipped(double t, const Eigen::VectorXd& x,
                                                  Eigen::VectorXd* u) {
  if (x.size() != nx_)
    throw std::runtime_error(
        fmt::format("finite_horizon_lqr: state has size {}, expected {}", x.size(), nx_));
  if (!x.allFinite()) throw std::runtime_error("finite_horizon_lqr: non-finite state");
  TimeData d;
  Evaluate(t, &d);
  Eigen::MatrixXd S;
  Eigen::VectorXd s;
  CostToGo(t, &S, &s);
  const Eigen::VectorXd xbd = d.xd - d.x0, ubd = d.ud - d.u0;
  const Eigen::VectorXd r_u = -d.R * ubd - d.N.transpose() * xbd;
  const Eigen::LLT<Eigen::MatrixXd> R_llt(0.5 * (d.R + d.R.transpose()));
  if (R_llt.info() != Eigen::Success)
    throw std::runtime_error(
        fmt::format("finite_horizon_lqr: R(t = {}) is not positive definite", t));
  *u = d.u0 - R_llt.solve((d.N.transpose() + d.B.transpose() * S) * (x - d.x0) + r_u +
                          d.B.transpose() * s);
}

}  // namespace nmpc
