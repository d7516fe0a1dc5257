#pragma once
// Where the wall time of a run goes: summary.json's `timings`.
//
// A run is timed in phases, each a steady-clock interval, one after the
// other (none overlaps another, so their sum is at most the time from the
// first phase's start to the last one's end):
//   load_s      reading, parsing and validating the scenario (measured by the
//               caller, e.g. nmpc-sim's main; absent when it was not);
//   setup_s     the results folder's checks and staging folder, building the
//               plant, the controller's model, the reference and the
//               controller (RunScenario's start to the simulation's start);
//   simulate_s  the closed-loop simulation (= simulation_wall_s), of which
//               solves_s is inside the controller's solves (= the solves'
//               solve_wall_s total; 0 without solves);
//   results_s   from the simulation's end to summary.json's serialisation:
//               the trajectory's extra columns, trajectory.csv, solves.csv,
//               plans.csv written to the staging folder, the statistics.
// Not in any phase: what runs before main (loading the shared libraries,
// static initialisers), the command line, writing summary.json and
// scenario.resolved.yaml, moving the staging folder into place, the exit.
// process_cpu_s is the CPU time (user + system, all threads) the process has
// used from its start until summary.json's serialisation, start-up
// included: the whole-process figure that wall clocks on a shared machine
// blur.
//
// A report, not a result: every field is a measurement and differs from
// run to run.

#include <chrono>

#include <nlohmann/json.hpp>

namespace nmpc {

/// CPU time (user + system, all threads) this process has used since it
/// started, s (getrusage; microsecond resolution).
double ProcessCpuSeconds();

/// Seconds from `start` to now on the steady clock.
double SecondsSince(std::chrono::steady_clock::time_point start);

struct RunTimings {
  double load_s = -1.0;  ///< < 0: not measured (left out of the JSON)
  double setup_s = 0.0;
  double simulate_s = 0.0;
  double solves_s = 0.0;
  double results_s = 0.0;
  double process_cpu_s = 0.0;

  /// {load_s (when measured), setup_s, simulate_s, solves_s, results_s, process_cpu_s}
  nlohmann::ordered_json ToJson() const;
};

}  // namespace nmpc
