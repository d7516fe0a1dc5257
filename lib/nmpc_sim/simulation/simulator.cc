#include "nmpc_sim/simulation/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <boost/numeric/odeint.hpp>

#include "nmpc_sim/common/time_grid.h"
#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/plant_singularity.h"
#include "nmpc_sim/models/plant_wrapper.h"

namespace nmpc {
namespace odeint = boost::numeric::odeint;

bool SimulatorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!std::isfinite(t0)) return fail("t0 must be finite");
  if (!std::isfinite(t_end) || !(t_end > t0)) return fail("t_end must be finite and > t0");
  if (!(rtol > 0) || !std::isfinite(rtol)) return fail("rtol must be > 0");
  if (!(atol > 0) || !std::isfinite(atol)) return fail("atol must be > 0");
  if (!(output_dt >= 0) || !std::isfinite(output_dt)) return fail("output_dt must be >= 0");
  if (!(max_step > 0)) return fail("max_step must be > 0");
  if (max_steps <= 0) return fail("max_steps must be > 0");
  if (!(wall_time_budget_s >= 0)) return fail("wall_time_budget_s must be >= 0");
  for (double b : plant_break_times)
    if (!std::isfinite(b)) return fail("plant_break_times must be finite");
  return true;
}

std::vector<double> RowTimes(double t0, double t_end, double sample_dt, double output_dt,
                             std::vector<bool>* is_sample) {
  struct Row {
    double t;
    bool sample;
  };
  std::vector<Row> rows;
  auto grid = [&](double dt, bool sample) {
    if (!(dt > 0)) return;
    const long count = static_cast<long>(std::floor((t_end - t0) / dt + 1e-9));
    const TimeGrid at(t0, dt);
    for (long k = 0; k <= count; ++k) rows.push_back({at(k), sample});
  };
  grid(sample_dt, true);
  grid(output_dt, false);
  rows.push_back({t0, sample_dt > 0});
  rows.push_back({t_end, sample_dt > 0});  // the final sample at t_end (spec 5.2)
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.t < b.t; });
  const double span = t_end - t0;
  const double merge =
      1e-9 * std::min({span, sample_dt > 0 ? sample_dt : span, output_dt > 0 ? output_dt : span});
  std::vector<double> times;
  is_sample->clear();
  for (const Row& r : rows) {
    double t = r.t;
    if (std::abs(t - t_end) <= merge) t = t_end;
    if (std::abs(t - t0) <= merge) t = t0;
    if (t > t_end) continue;
    if (!times.empty() && std::abs(t - times.back()) <= merge) {
      if (r.sample) is_sample->back() = true;
      continue;
    }
    times.push_back(t);
    is_sample->push_back(r.sample);
  }
  return times;
}

namespace {

using State = std::vector<double>;

bool AllFinite(const Eigen::VectorXd& v) { return v.allFinite(); }

class ClosedLoopRhs {
 public:
  // `workspace`: the plant's, owned by the simulation (copies of this
  // functor share it; they run one at a time).
  ClosedLoopRhs(const Plant& plant, PlantWorkspace& workspace, Controller& controller,
                bool continuous)
      : plant_(plant),
        workspace_(workspace),
        controller_(controller),
        continuous_(continuous),
        x_(plant.num_states()),
        u_held_(Eigen::VectorXd::Zero(plant.num_controls())) {}

  void set_held_control(const Eigen::VectorXd& u) { u_held_ = u; }
  /// The plant has breaks of its own: read it below a break, too.
  void set_plant_breaks(bool on) { plant_breaks_ = on; }
  /// The next break of a continuous controller's law (+inf: none): at
  /// t >= segment_end the law is read at the largest double below it.
  void set_segment_end(double t) {
    segment_end_ = t;
    below_end_ = std::nextafter(t, -std::numeric_limits<double>::infinity());
  }

  void operator()(const State& s, State& dsdt, double t) {
    x_ = Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
    const Eigen::VectorXd* u = &u_held_;
    if (continuous_) {
      controller_.Compute(t >= segment_end_ ? below_end_ : t, x_, &u_cont_);
      if (!AllFinite(u_cont_))
        throw std::runtime_error(
            fmt::format("non-finite control from the controller at t = {}", t));
      u = &u_cont_;
    }
    plant_.Dynamics(workspace_, x_, *u, plant_breaks_ && t >= segment_end_ ? below_end_ : t,
                    &xdot_);
    if (!AllFinite(xdot_)) {
      std::string where;  // an equations plant names the expression
      if (const auto* equations = dynamic_cast<const EquationsPlant*>(&UnwrappedPlant(plant_)))
        if (const auto e = equations->FindNonFinite(x_, *u, t))
          where = fmt::format(" (plant.{}.{}: {})", e->section(), e->key(), e->message());
      throw std::runtime_error(fmt::format("non-finite plant derivative at t = {}{}", t, where));
    }
    std::copy(xdot_.data(), xdot_.data() + xdot_.size(), dsdt.begin());
  }

 private:
  const Plant& plant_;
  PlantWorkspace& workspace_;
  Controller& controller_;
  bool continuous_;
  bool plant_breaks_ = false;
  double segment_end_ = std::numeric_limits<double>::infinity();
  double below_end_ = std::numeric_limits<double>::infinity();
  Eigen::VectorXd x_, u_held_, u_cont_, xdot_;
};

}  // namespace

SimulationResult Simulate(const Plant& plant, Controller& controller, const Eigen::VectorXd& x0,
                          const SimulatorOptions& options, const ProgressCallback& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  SimulationResult result;
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("SimulatorOptions: " + error);
  if (x0.size() != plant.num_states())
    throw std::invalid_argument("Simulate: x0 has the wrong size");

  const double sample_dt = controller.sample_period();
  const bool continuous = !(sample_dt > 0);
  double output_dt = options.output_dt;
  std::vector<bool> is_sample;
  const std::vector<double> row_times =
      RowTimes(options.t0, options.t_end, sample_dt, output_dt, &is_sample);

  const long max_steps = std::max(options.max_steps, 1000L * static_cast<long>(row_times.size()));
  controller.Reset();
  const std::unique_ptr<PlantWorkspace> workspace = plant.MakeWorkspace();
  ClosedLoopRhs rhs(plant, *workspace, controller, continuous);
  using Stepper = odeint::runge_kutta_dopri5<State>;
  using Controlled = odeint::controlled_runge_kutta<Stepper>;
  Controlled stepper(
      odeint::default_error_checker<double, odeint::range_algebra, odeint::default_operations>(
          options.atol, options.rtol, 1.0, 0.0));

  State s(x0.data(), x0.data() + x0.size());
  Eigen::VectorXd x = x0;
  Eigen::VectorXd u(plant.num_controls());
  double t = options.t0;
  double h = std::min(options.max_step, 1e-3 * (options.t_end - options.t0));
  bool has_control = false;

  auto fail = [&](double when, const std::string& message) {
    result.ok = false;
    result.failure_time = when;
    result.message = message;
  };

  // The plant's own singular set (models/plant_singularity.h): a fault when the
  // margin is tiny, not a number, or changes sign over an accepted step.
  const double kSingularMargin = 1e-9;
  auto singular = [&](double margin) { return !(std::abs(margin) >= kSingularMargin); };
  auto singular_message = [&](double when, double margin) {
    return fmt::format("singular configuration at t = {}: {} (margin {:.3g})", when,
                       SingularityDescription(plant), margin);
  };
  double margin = 1.0;

  // A continuous law's breaks inside (t0, t_end): steps end on them and the
  // integrator restarts there (controller.h).
  std::vector<double> breaks;
  if (continuous)
    for (double b : controller.break_times())
      if (b > options.t0 && b < options.t_end && (breaks.empty() || b > breaks.back()))
        breaks.push_back(b);
  if (!options.plant_break_times.empty()) {
    for (double b : options.plant_break_times)
      if (b > options.t0 && b < options.t_end) breaks.push_back(b);
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
    rhs.set_plant_breaks(true);
  }
  size_t next_break = 0;
  const double kNoBreak = std::numeric_limits<double>::infinity();
  rhs.set_segment_end(breaks.empty() ? kNoBreak : breaks[0]);

  try {
    if (!AllFinite(x0)) {
      fail(t, "non-finite initial state");
    } else if (singular(margin = SingularityMargin(plant, x0))) {
      fail(t, singular_message(t, margin));
    }
    for (size_t row = 0; row < row_times.size() && result.ok; ++row) {
      const double t_row = row_times[row];
      // Integrate from t to t_row with the held control (or the continuous law).
      while (t < t_row) {
        const double target =
            next_break < breaks.size() ? std::min(t_row, breaks[next_break]) : t_row;
        const double remaining = target - t;
        double step = std::min({h, options.max_step, remaining});
        const bool clipped = step >= remaining;
        if (clipped) step = remaining;
        const double t_before = t;
        const odeint::controlled_step_result r = stepper.try_step(rhs, s, t, step);
        if (r == odeint::success) {
          ++result.num_steps;
          if (clipped) t = target;  // land exactly, free of round-off
          if (next_break < breaks.size() && t >= breaks[next_break]) {
            // On a break: restart with the next interval's law.
            ++next_break;
            rhs.set_segment_end(next_break < breaks.size() ? breaks[next_break] : kNoBreak);
            stepper.reset();
          }
          // Keep the suggested step unless this one was shortened to hit a row.
          if (!clipped || step > h) h = step;
        } else {
          ++result.num_rejected_steps;
          h = step;
        }
        if (h < 1e-13 * std::max(1.0, std::abs(t_before)))
          throw std::runtime_error(
              fmt::format("integrator step size collapsed ({:.3g} s) at t = {}", h, t_before));
        if (result.num_steps + result.num_rejected_steps > max_steps)
          throw std::runtime_error(
              fmt::format("integrator exceeded {} steps at t = {}", max_steps, t));
        for (double v : s)
          if (!std::isfinite(v))
            throw std::runtime_error(fmt::format("non-finite plant state at t = {}", t));
        if (r == odeint::success) {
          x = Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
          const double next = SingularityMargin(plant, x);
          if (singular(next) || (next > 0) != (margin > 0))
            throw std::runtime_error(singular_message(t, next));
          margin = next;
        }
      }
      x = Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
      if (continuous) {
        controller.Compute(t_row, x, &u);
        has_control = true;
      } else if (is_sample[row]) {
        controller.Compute(t_row, x, &u);
        ++result.num_samples;
        has_control = true;
        rhs.set_held_control(u);
        stepper.reset();  // restart: refresh the first-stage derivative (FSAL)
      }
      if (!has_control) throw std::logic_error("no control before the first row");
      if (!AllFinite(u))
        throw std::runtime_error(
            fmt::format("non-finite control from the controller at t = {}", t_row));
      result.times.push_back(t_row);
      result.states.push_back(x);
      result.controls.push_back(u);
      result.is_sample.push_back(is_sample[row]);
      if (progress) progress(t_row);
      if (options.wall_time_budget_s > 0 && elapsed() > options.wall_time_budget_s &&
          row + 1 < row_times.size())
        fail(t_row, fmt::format("wall-time budget of {} s exceeded at t = {}",
                                options.wall_time_budget_s, t_row));
    }
  } catch (const std::exception& e) {
    // Derivatives that blow up near the plant's singular set: say so.
    std::string message = e.what();
    x = Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
    const double here = SingularityMargin(plant, x);
    if (message.find("singular configuration") == std::string::npos &&
        !SingularityDescription(plant).empty() && std::isfinite(here) &&
        (std::abs(here) < 1e-3 || (here > 0) != (margin > 0)))
      message += fmt::format(" (near a singular configuration: {}, margin {:.3g})",
                             SingularityDescription(plant), here);
    fail(t, message);
  }
  result.wall_s = elapsed();
  return result;
}

}  // namespace nmpc
