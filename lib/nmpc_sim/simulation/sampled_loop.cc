#include "nmpc_sim/simulation/sampled_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "nmpc_sim/simulation/simulator.h"

namespace nmpc {

SampledLoop::SampledLoop(std::unique_ptr<Controller> controller, const Plant& model,
                         SampledLoopOptions options)
    : inner_(std::move(controller)),
      model_(model),
      options_(std::move(options)),
      predictor_(model, inner_ && inner_->sample_period() > 0 ? inner_->sample_period() : 1.0,
                 std::max(1, options_.rk4_steps)) {
  if (!inner_) throw std::invalid_argument("SampledLoop: no controller");
  const double dt = inner_->sample_period();
  if (!(dt > 0)) throw std::invalid_argument("SampledLoop: the controller must be sampled");
  const int nx = model_.num_states(), nu = model_.num_controls();
  if (inner_->num_controls() != nu)
    throw std::invalid_argument("SampledLoop: the model and the controller differ in controls");
  const int m = static_cast<int>(options_.measured.size());
  if (options_.noise_std.size() != m)
    throw std::invalid_argument("SampledLoop: noise_std needs one value per measured state");
  if (!(options_.noise_std.array() >= 0).all())
    throw std::invalid_argument("SampledLoop: noise_std must be >= 0");
  std::vector<bool> seen(nx, false);
  for (int i : options_.measured) {
    if (i < 0 || i >= nx || seen[i])
      throw std::invalid_argument("SampledLoop: measured states must be distinct state indices");
    seen[i] = true;
  }
  if (options_.measurement_every < 1)
    throw std::invalid_argument("SampledLoop: measurement_every must be >= 1");
  if (!options_.ekf && m != nx)
    throw std::invalid_argument("SampledLoop: without an estimator every state must be measured");
  if (options_.delay != 0 && options_.delay != 1)
    throw std::invalid_argument("SampledLoop: delay must be 0 or 1");
  if (options_.u_rate_max.size() == 0) options_.u_rate_max.setConstant(nu, INFINITY);
  if (options_.u_rate_max.size() != nu || !(options_.u_rate_max.array() > 0).all())
    throw std::invalid_argument("SampledLoop: u_rate_max needs one value > 0 per control");
  if (options_.ekf) {
    if (options_.process_std.size() != nx || options_.x0_estimate.size() != nx ||
        options_.P0_std.size() != nx)
      throw std::invalid_argument(
          "SampledLoop: process_std, x0_estimate and P0_std need one "
          "value per state");
    ekf_.emplace(&predictor_,
                 EkfOptions{options_.measured, options_.process_std, options_.noise_std});
  }
  std::vector<bool> is_sample;
  const std::vector<double> rows =
      RowTimes(options_.t0, options_.t_end, dt, options_.output_dt, &is_sample);
  for (size_t i = 0; i < rows.size(); ++i)
    if (is_sample[i]) sample_times_.push_back(rows[i]);
  Reset();
}

void SampledLoop::Reset() {
  inner_->Reset();
  noise_.emplace(options_.seed, "measurement");
  samples_.clear();
  samples_.reserve(sample_times_.size());
  if (ekf_)
    ekf_->Reset(options_.x0_estimate,
                Eigen::MatrixXd(options_.P0_std.array().square().matrix().asDiagonal()));
  held_estimate_.resize(0);
  has_pending_ = false;
}

void SampledLoop::Predict(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t, double h,
                          Eigen::VectorXd* x_next) {
  predictor_.Predict(x, u, t, h, x_next);
}

void SampledLoop::Compute(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) {
  const size_t k = samples_.size();
  const double dt = inner_->sample_period();
  if (k >= sample_times_.size() || std::abs(t - sample_times_[k]) > 1e-9 * dt)
    throw std::logic_error(fmt::format("SampledLoop: called at t = {}, expected sample {} of {}", t,
                                       k, sample_times_.size()));
  const int nx = model_.num_states();
  if (x.size() != nx) throw std::invalid_argument("SampledLoop: the state has the wrong size");
  LoopSample s;
  s.t = t;

  // 1. Measurement.
  const int m = static_cast<int>(options_.measured.size());
  s.measured = k % static_cast<size_t>(options_.measurement_every) == 0;
  if (s.measured) {
    s.y.resize(m);
    for (int j = 0; j < m; ++j) {
      const double v = noise_->Normal();
      s.y(j) = x(options_.measured[j]) + options_.noise_std(j) * v;
    }
  }

  // 2. Estimate (the EKF's prediction to t_k was made at the end of k - 1).
  if (ekf_) {
    if (s.measured) ekf_->Update(s.y);
    s.estimate = ekf_->state();
  } else {
    if (s.measured) {
      held_estimate_.resize(nx);
      for (int j = 0; j < m; ++j) held_estimate_(options_.measured[j]) = s.y(j);
    }
    s.estimate = held_estimate_;
  }

  // 3. Command.
  if (options_.delay == 0 || !has_pending_) {
    s.command_t = t;
    s.command_x = s.estimate;
    inner_->Compute(t, s.estimate, &s.command);
  } else {
    s.command = pending_command_;
    s.command_t = pending_t_;
    s.command_x = pending_x_;
  }

  // 4. Rate limit against the previous applied control.
  s.applied = s.command;
  s.rate_limited_controls.assign(static_cast<size_t>(s.command.size()), false);
  if (k > 0) {
    const LoopSample& previous = samples_.back();
    const double h = t - previous.t;
    for (Eigen::Index i = 0; i < s.command.size(); ++i) {
      const double r = options_.u_rate_max(i);
      if (!std::isfinite(r)) continue;
      const double lo = previous.applied(i) - r * h, hi = previous.applied(i) + r * h;
      const double c = s.command(i);
      s.applied(i) = std::min(std::max(c, lo), hi);
      if (std::abs(s.applied(i) - c) > 1e-12 * (1.0 + std::abs(c))) {
        s.rate_limited_controls[i] = true;
        s.rate_limited = true;
      }
    }
  }

  // 5. The prediction to the next sample and, with a delay, its command.
  if (k + 1 < sample_times_.size()) {
    const double t_next = sample_times_[k + 1];
    const double h = t_next - t;
    const bool need_prediction = options_.delay == 1;
    Eigen::VectorXd x_next;
    if (ekf_) {
      ekf_->Predict(s.applied, t, h);
      x_next = ekf_->state();
    } else if (need_prediction) {
      Predict(s.estimate, s.applied, t, h, &x_next);
    }
    if (need_prediction) {
      pending_t_ = t_next;
      pending_x_ = x_next;
      inner_->Compute(t_next, x_next, &pending_command_);
      has_pending_ = true;
    }
  }
  *u = s.applied;
  samples_.push_back(std::move(s));
}

void SampledLoop::ComputeUnclipped(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) {
  const double dt = inner_->sample_period();
  const auto it = std::lower_bound(samples_.begin(), samples_.end(), t - 1e-9 * dt,
                                   [](const LoopSample& s, double v) { return s.t < v; });
  if (it != samples_.end() && std::abs(it->t - t) <= 1e-9 * dt) {
    inner_->ComputeUnclipped(it->command_t, it->command_x, u);
    return;
  }
  inner_->ComputeUnclipped(t, x, u);
}

}  // namespace nmpc
