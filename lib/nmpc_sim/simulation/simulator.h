#pragma once
// Closed-loop simulation: a continuous plant, a controller, zero-order hold.
//
// The plant xdot = f(x, u, t) is integrated by an adaptive Dormand-Prince 5(4)
// method (Boost.Odeint's runge_kutta_dopri5 with a controlled stepper; error
// per component |err_i| / (atol + rtol |x_i|), max norm). A sampled controller
// (period dt) is evaluated at t0, t0 + dt, ..., and once more at t_end, and
// its output held until the next sample; the integrator restarts at every
// sample (its first-stage derivative is refreshed), so the simulated system
// is the ideal zero-order-hold system (spec decision 6). A continuous
// controller is evaluated inside every right-hand-side evaluation; steps end
// on its break_times() (where its law may jump, controller.h), the
// integrator restarts there, and a step ending on a break reads the law at
// the largest double below the break, so each step integrates one smooth
// piece of the law.
//
// The plant may have breaks of its own (SimulatorOptions::plant_break_times:
// a step disturbance, simulation/disturbance.h): steps end on them too and
// the integrator restarts there, and while any are given the plant's f is
// read, like a continuous law, at the largest double below the break a step
// ends on, so no step straddles the jump.
//
// Rows are recorded at every controller sample and, if output_dt > 0, on the
// uniform grid t0 + j output_dt; the first row is at t0 and the last at t_end.
// Steps are clipped to land exactly on every row time.
//
// Faults (a non-finite state or control, the step size collapsing, a
// singular configuration of the plant (models/plant_singularity.h: the margin vanishing or
// changing sign), an exception from the plant or controller, the wall-time
// budget) end the run
// with status "failed": the rows up to the fault are kept and the message says
// what happened and when. Nothing is thrown.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/models/plant.h"

namespace nmpc {

struct SimulatorOptions {
  double t0 = 0.0;         ///< s
  double t_end = 1.0;      ///< s, > t0
  double rtol = 1e-6;      ///< relative tolerance of the integrator
  double atol = 1e-8;      ///< absolute tolerance of the integrator
  double output_dt = 0.0;  ///< s; 0 records only controller samples
  double max_step = std::numeric_limits<double>::infinity();  ///< s, integrator step cap
  /// Accepted + rejected steps over the whole run, but at least 1000 per
  /// row: a run whose dynamics demand more (a tumbling or exploding plant)
  /// ends as a fault instead of stepping on.
  long max_steps = 1000000;
  double wall_time_budget_s = 0.0;  ///< 0 = unlimited; checked between rows
  /// Times (s) where the plant's right-hand side jumps (a step
  /// disturbance); empty: none (and the plant is read at the step's own times).
  std::vector<double> plant_break_times;
  bool IsValid(std::string* error) const;
};

struct SimulationResult {
  std::vector<double> times;
  std::vector<Eigen::VectorXd> states;
  std::vector<Eigen::VectorXd> controls;
  std::vector<bool> is_sample;  ///< row is a controller sample
  bool ok = true;
  std::string message;  ///< empty when ok
  double failure_time = std::numeric_limits<double>::quiet_NaN();
  int num_samples = 0;  ///< controller evaluations at sample times
  long num_steps = 0;   ///< accepted integrator steps
  long num_rejected_steps = 0;
  double wall_s = 0.0;
};

/// Progress callback: called after every row with the row's time.
using ProgressCallback = std::function<void(double t)>;

/// The row times for a run: samples (period `sample_dt`, 0 = none) and the
/// output grid merged, t0 first and t_end last, near-duplicates removed.
std::vector<double> RowTimes(double t0, double t_end, double sample_dt, double output_dt,
                             std::vector<bool>* is_sample);

SimulationResult Simulate(const Plant& plant, Controller& controller, const Eigen::VectorXd& x0,
                          const SimulatorOptions& options,
                          const ProgressCallback& progress = nullptr);

}  // namespace nmpc
