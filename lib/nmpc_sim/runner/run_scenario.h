#pragma once
// nmpc-sim run: a validated scenario -> a closed-loop simulation -> the
// results directory (trajectory.csv, solves.csv, plans.csv, summary.json,
// scenario.resolved.yaml), written atomically.

#include <functional>
#include <string>

#include "nmpc_sim/runner/run_status.h"
#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

/// What a running closed loop has done so far (for a live progress line).
struct RunProgress {
  double t = 0.0;       ///< simulated time reached, s
  double t0 = 0.0;      ///< start of the run, s
  double t_end = 0.0;   ///< end of the run, s
  int solves = 0;       ///< NLP solves so far
  int failures = 0;     ///< solves that did not succeed (recovered by the fallback)
  double wall_s = 0.0;  ///< wall time since the simulation started, s
  /// Estimated wall time to t_end at the rate so far; negative while unknown.
  double eta_s() const {
    const double done = t - t0, left = t_end - t;
    if (done <= 0.0 || wall_s <= 0.0) return -1.0;
    return left > 0.0 ? wall_s * left / done : 0.0;
  }
};

struct RunOptions {
  std::string output_dir;  ///< required
  bool force = false;      ///< replace an existing non-empty output directory
  /// Called after every recorded row of the simulation (progress).
  std::function<void(const RunProgress&)> progress;
  /// Wall time the caller spent loading (parsing, validating) the scenario,
  /// s; reported as summary.json timings.load_s when >= 0 (runner/run_timings.h).
  double load_wall_s = -1.0;
};

struct RunReport {
  bool ok = false;  ///< the simulation reached t_end without a fault
  /// ok, degraded (completed, but a solve failed, a fallback was applied or
  /// the plant left its state bounds) or failed (= !ok).
  RunStatus status = RunStatus::kFailed;
  std::string message;  ///< what failed, if anything
  std::string brief;    ///< one line for the terminal
  std::string output_dir;
};

/// Runs and writes; throws std::runtime_error only when the results cannot
/// be written (then nothing is left behind).
RunReport RunScenario(const Scenario& scenario, const RunOptions& options);

}  // namespace nmpc
