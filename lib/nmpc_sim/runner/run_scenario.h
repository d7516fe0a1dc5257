#pragma once
// nmpc-sim run: a validated scenario -> a closed-loop simulation -> the
// results directory (trajectory.csv, solves.csv, plans.csv, summary.json,
// scenario.resolved.yaml), written atomically.

#include <functional>
#include <string>

#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

struct RunOptions {
  std::string output_dir;   ///< required
  bool force = false;       ///< replace an existing non-empty output directory
  /// Called with the simulated time after every recorded row (progress).
  std::function<void(double t)> progress;
};

struct RunReport {
  bool ok = false;          ///< the simulation reached t_end without a fault
  std::string message;      ///< what failed, if anything
  std::string brief;        ///< one line for the terminal
  std::string output_dir;
};

/// Runs and writes; throws std::runtime_error only when the results cannot
/// be written (then nothing is left behind).
RunReport RunScenario(const Scenario& scenario, const RunOptions& options);

}  // namespace nmpc
