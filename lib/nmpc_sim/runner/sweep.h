#pragma once
// Parameter sweeps: the cartesian product of grids of scenario keys, each
// point run as its own `nmpc-sim run` process (isolated: a failing or
// crashing point cannot take the sweep down, and Ipopt/MUMPS state is never
// shared between threads), up to `jobs` at a time, one results directory
// per point, and DIR/sweep.csv gathering one row per point from the points'
// summary.json. The same plan can be written as one command line per point
// for GNU parallel or a Slurm job array, and gathered afterwards.

#include <functional>
#include <string>
#include <vector>

#include "nmpc_sim/scenario/scenario_io.h"

namespace nmpc {

/// One swept key and its values (as YAML scalars), e.g. controller.N = 5,10,20.
struct SweepGrid {
  std::string path;
  std::vector<std::string> values;
};

/// Parses "key.path=v1,v2,..."; throws std::invalid_argument.
SweepGrid ParseSweepGrid(const std::string& text);

struct SweepPoint {
  std::string label;                         ///< directory name, e.g. p003_N=20
  std::vector<std::string> values;           ///< one per grid, in grid order
  std::vector<ScenarioOverride> overrides;   ///< base --set plus the grid values
};

struct SweepPlan {
  std::string scenario_path;
  std::string output_dir;
  std::vector<SweepGrid> grids;
  std::vector<ScenarioOverride> base_overrides;
  std::vector<SweepPoint> points;
};

/// The cartesian product (last grid varies fastest). Validates every point's
/// scenario up front; throws ScenarioError naming the point on the first
/// invalid one (with all its issues).
SweepPlan MakeSweepPlan(const std::string& scenario_path, const std::string& output_dir,
                        const std::vector<SweepGrid>& grids,
                        const std::vector<ScenarioOverride>& base_overrides);

/// The command line that runs one point (for --emit-jobs and for execution).
std::vector<std::string> PointCommand(const std::string& executable, const SweepPlan& plan,
                                      const SweepPoint& point);

/// Shell-quoted one-line form of a command.
std::string ShellJoin(const std::vector<std::string>& argv);

/// Writes DIR/sweep.json (the plan) so that --collect can name the columns.
void WriteSweepPlanFile(const SweepPlan& plan);

struct SweepProgress {
  int done = 0, total = 0, failed = 0;
};

/// Runs every point with at most `jobs` processes at once, then collects.
/// Returns the number of points whose run did not succeed.
int RunSweep(const std::string& executable, const SweepPlan& plan, int jobs,
             const std::function<void(const SweepProgress&)>& progress = nullptr);

/// Gathers DIR/<point>/summary.json into DIR/sweep.csv (using DIR/sweep.json);
/// returns the number of rows; throws std::runtime_error without sweep.json.
int CollectSweep(const std::string& output_dir);

}  // namespace nmpc
