#pragma once
// Parameter sweeps: the cartesian product of grids of scenario keys, each
// point run as its own `nmpc-sim run` process (isolated: a failing or
// crashing point cannot take the sweep down, and Ipopt/MUMPS state is never
// shared between threads), up to `jobs` at a time, one results directory
// per point, and DIR/sweep.csv gathering one row per point from the points'
// summary.json. The same plan can be written as one command line per point
// for GNU parallel or a Slurm job array, and gathered afterwards.
//
// A sweep directory is written atomically (see io/atomic_output.h): the
// points run inside a staging folder beside DIR, which replaces DIR only when
// the sweep is complete, and `--force` replaces only a sweep directory
// nmpc-sim wrote (its sweep.json), never the working or home directory or a
// folder holding them, nor one holding the sweep's scenario or @FILE.
//
// Grid syntax, KEY=VALUES. KEY is a scenario key path as for --set, and may
// index into a list the scenario holds (plant.x0[0], controller.Q[2]).
// VALUES is, in this order of precedence:
//   @FILE            a YAML file holding a list; each element is one value;
//   a;b;c            values separated by ';' whenever VALUES contains a ';'
//                    (so values may be lists or maps: [1,0];[0.5,0]);
//   [a, b, c]        a YAML flow list: each element is one value
//                    ([[1,0],[0.5,0]] for vector values);
//   start:step:stop  a range, stop included when reached; integers if all
//                    three are integers, else exact decimals (0.1:0.1:0.5 is
//                    0.1, 0.2, 0.3, 0.4, 0.5, never 0.30000000000000004);
//                    step 0, a step pointing away from stop, or more than
//                    10000 values are errors;
//   a,b,c            values separated by ','.
// Every value is YAML. Lists or maps must use ';', a flow list or a file: a
// ','-separated VALUES holding '[' or '{' is an error.
//
// Monte Carlo sampling (runner/sweep_sampling.h): --samples S adds S random
// samples; with grids, the sweep is grid x samples (each grid point runs
// samples 0..S-1, drawing the same values at every grid point), labelled
// p<index>_<grid values>_s<sample>; without grids, p<sample>. Before
// anything runs, every grid point is validated with each varied key at its
// distribution's centre (and, for uniform(a, b), at a and at b; for
// choice(...), at every value): a
// distribution that reaches outside the key's valid range from there is
// refused with the scenario's message. A normal draw can still leave the
// range (its support is unbounded): such a point is recorded as "invalid"
// (its validation message in logs/<label>.log and sweep.json, exit code 2),
// not run, and counted as failed; the other points run.
//
// Status of a point: the `status` of its summary.json (ok, degraded,
// failed), "missing" without one, "invalid" for a drawn point that failed
// validation; its class is the worse of that status and
// its exit code (0 ok, 3 degraded, anything else failed); a missing point
// is failed. A sweep is ok only if every point is.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "nmpc_sim/runner/sweep_sampling.h"
#include "nmpc_sim/scenario/scenario_io.h"

namespace nmpc {

/// One swept key and its values (as YAML text), e.g. controller.N = 5,10,20.
struct SweepGrid {
  std::string path;
  std::vector<std::string> values;
  std::string argument;  ///< the --grid argument as given, for messages
};

/// Parses one --grid argument (syntax above); throws std::invalid_argument
/// naming the argument (and FILE:line:column for @FILE).
SweepGrid ParseSweepGrid(const std::string& text);

/// The values of a range start:step:stop as exact decimal text; throws
/// std::invalid_argument (step 0, wrong sign, > max_points values, digits
/// beyond exact int64 arithmetic). `what` names the range in messages.
std::vector<std::string> ExpandRange(const std::string& start, const std::string& step,
                                     const std::string& stop, const std::string& what,
                                     std::size_t max_points = 10000);

/// --samples, --seed and the --vary options (none: a grid-only sweep).
struct SweepSampling {
  int samples = 0;  ///< 0: no sampling
  std::uint64_t seed = 1;
  std::vector<SweepVary> varies;
};

struct SweepPoint {
  std::string label;                        ///< directory name, e.g. p003_N-20
  std::vector<std::string> values;          ///< one per grid, in grid order
  std::vector<ScenarioOverride> overrides;  ///< base --set, grid values, drawn values, seed
  int sample = -1;                          ///< the sample index, -1 without sampling
  std::vector<std::string> drawn;           ///< one per --vary, exact decimal text
  std::string seed;                         ///< the derived simulation.seed, empty if not derived
  std::string invalid;                      ///< a drawn point's validation message; not run
};

struct SweepPlan {
  std::string scenario_path;
  std::string output_dir;
  std::vector<SweepGrid> grids;
  std::vector<ScenarioOverride> base_overrides;
  std::vector<SweepPoint> points;
  SweepSampling sampling;
};

/// The cartesian product (last grid varies fastest). Rejects a key given in
/// two grids, or in a grid and a --set (also a list and one of its elements).
/// Validates every point's scenario up front; throws ScenarioError naming the
/// point on the first invalid one (with all its issues, "from --grid ...").
SweepPlan MakeSweepPlan(const std::string& scenario_path, const std::string& output_dir,
                        const std::vector<SweepGrid>& grids,
                        const std::vector<ScenarioOverride>& base_overrides);
/// The same with sampling (header comment): grid x samples. Also rejects
/// --vary without --samples, a varied key in two --vary options or also in a
/// --grid or --set, varying simulation.seed, and more than 100000 points;
/// throws std::invalid_argument naming the --vary argument when a
/// distribution's centre or a uniform's end is not a valid value.
SweepPlan MakeSweepPlan(const std::string& scenario_path, const std::string& output_dir,
                        const std::vector<SweepGrid>& grids,
                        const std::vector<ScenarioOverride>& base_overrides,
                        const SweepSampling& sampling);

/// The command line that runs one point into `root`/<label> (absolute paths:
/// it works from any directory).
std::vector<std::string> PointCommand(const std::string& executable, const SweepPlan& plan,
                                      const SweepPoint& point, const std::string& root);

/// The --emit-jobs line of one point: PointCommand into plan.output_dir, its
/// output into DIR/logs/<label>.log and its exit code into
/// DIR/logs/<label>.exit_code, run by `sh -c` (whatever the user's shell);
/// the line's own exit code is the point's.
std::string PointJobLine(const std::string& executable, const SweepPlan& plan,
                         const SweepPoint& point);

/// Shell-quoted one-line form of a command.
std::string ShellJoin(const std::vector<std::string>& argv);

/// Points by class (see the header comment). `missing` are also `failed`.
struct SweepTally {
  int points = 0, ok = 0, degraded = 0, failed = 0, missing = 0, invalid = 0;
};
/// 0 if every point is ok, 3 if some are degraded and none failed (0 with
/// `allow_degraded`), else 1.
int SweepExitCode(const SweepTally& tally, bool allow_degraded = false);
/// "4 points: 3 ok, 1 degraded, 0 failed" (and "(k missing)", "(k invalid)").
std::string SweepTallyText(const SweepTally& tally);

struct SweepProgress {
  int done = 0, total = 0, ok = 0, degraded = 0, failed = 0;  ///< by exit code
};

/// Thrown when the points have run but the sweep cannot be collected or
/// moved into place; the message names the staging folder, which is kept.
struct SweepNotPlaced : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Thrown when `stop_requested` said so: the running points were ended
/// (SIGTERM) and the staging folder removed; plan.output_dir is as it was.
struct SweepInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs every point with at most `jobs` processes at once into a staging
/// folder, collects, and moves it into plan.output_dir (replacing an existing
/// sweep directory only if `force`). Throws std::runtime_error if the output
/// directory is refused (before anything runs), SweepNotPlaced after.
/// `stop_requested` is asked before each start and after each wait (a wait
/// a caught signal interrupts ends early); the caller owns any signal handling.
SweepTally RunSweep(const std::string& executable, const SweepPlan& plan, int jobs, bool force,
                    const std::function<void(const SweepProgress&)>& progress = nullptr,
                    const std::function<bool()>& stop_requested = nullptr);

/// Writes plan.output_dir (sweep.json and logs/, atomically, same rule as
/// RunSweep) and `jobs_file`, one PointJobLine per point. An existing
/// jobs_file is replaced only with `force` and only if it is a jobs file
/// nmpc-sim wrote; it may lie in the sweep directory itself or outside it.
/// Throws std::runtime_error before writing anything when refused.
void EmitSweepJobs(const std::string& executable, const SweepPlan& plan, bool force,
                   const std::string& jobs_file);

/// Gathers DIR/<point>/summary.json (and DIR/logs/<point>.exit_code) into
/// DIR/sweep.csv, one row per point of DIR/sweep.json, "missing" for a point
/// without a summary, and adds each point's status and exit code and the
/// counts to DIR/sweep.json; throws std::runtime_error when DIR is not a
/// sweep directory nmpc-sim wrote.
///
/// sweep.csv columns: point, one per grid (its key path), status
/// (ok|degraded|failed|missing), exit_code (empty if unknown), samples,
/// t_reached, solves, failures (failed solves), first_failed_solve_t, fallbacks,
/// first_fallback_t, state_bound_violation_rows,
/// first_state_bound_violation_t (times in s, empty if never), solve_median_s,
/// solve_p95_s, iterations_mean, position_rmse_m (summary.json's
/// tracking_rmse.position: the states in metres against the reference; empty
/// when the plant has no position or there is no reference), rmse_<state>
/// for every state (in the state's own unit, listed in sweep.json's
/// "rmse_units" where the points' summaries name it), wall_s. A value a
/// point's summary does not have is empty. solve_max_s and solve_total_s
/// (the longest solve and the sum of all solves of the point) follow
/// solve_p95_s.
///
/// With sampling, `sample`, one column per --vary (its key path, the drawn
/// value) and `simulation.seed` (when derived) follow the grid columns, and
/// sweep.json gets "statistics" (and "statistics_by_grid_point" with grids):
/// the points, the failure rate (failed, missing or invalid over all points),
/// and for position_rmse_m, every rmse_<state>, solve_median_s, solve_max_s,
/// solve_total_s and wall_s the SampleStatistics (sweep_statistics.h) over
/// the points that completed (ok or degraded) and have the figure, with the
/// unit and n.
SweepTally CollectSweep(const std::string& output_dir);

}  // namespace nmpc
