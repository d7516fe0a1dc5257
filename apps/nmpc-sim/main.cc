// nmpc-sim: the command line. Parses arguments, loads a scenario, calls the
// library, reports. Exit codes: 0 success, 1 a run that failed, 2 bad input,
// 3 a run that completed but degraded (a solve failed, a fallback was
// applied, or the plant left its state bounds; 0 with --allow-degraded).
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <csignal>

#include <signal.h>
#include <unistd.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/runner/controllers/built_in_controllers.h"
#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/runner/run_trajopt.h"
#include "nmpc_sim/runner/sweep.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/solvers/malloc_tuning.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitDegraded = 3;

std::string DefaultOutputDir(const std::string& scenario_path) {
  return (std::filesystem::path("results") / std::filesystem::path(scenario_path).stem()).string();
}

std::vector<nmpc::ScenarioOverride> ParseOverrides(const std::vector<std::string>& sets) {
  std::vector<nmpc::ScenarioOverride> out;
  out.reserve(sets.size());
  for (const auto& s : sets) out.push_back(nmpc::ParseOverride(s));
  return out;
}

void PrintIssues(const nmpc::ScenarioError& e) {
  for (const auto& issue : e.issues()) std::cerr << "error: " << issue.ToString() << "\n";
  std::cerr << fmt::format("{} error{} in the scenario; nothing was run\n", e.issues().size(),
                           e.issues().size() == 1 ? "" : "s");
}

std::string SelfExecutable(const char* argv0) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : self.string();
}

// The signal that asked a sweep to stop (0: none). The application's own
// state: the library only asks through RunSweep's stop_requested.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void OnStopSignal(int signal) { g_stop_signal = signal; }

// SIGINT and SIGTERM stop the sweep (without SA_RESTART, so its wait returns).
void CatchStopSignals() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int RunSweepCommand(const std::string& scenario_path, const std::vector<std::string>& grid_texts,
                    const std::vector<std::string>& sets, nmpc::SweepSampling sampling,
                    const std::string& seed_text, const std::vector<std::string>& vary_texts,
                    bool samples_given, bool seed_given, int jobs, bool jobs_given,
                    std::string output_dir, bool force, bool quiet, bool allow_degraded,
                    const std::string& emit_jobs, const std::string& collect_dir) {
  namespace fs = std::filesystem;
  try {
    if (!collect_dir.empty()) {
      if (!scenario_path.empty() || !grid_texts.empty() || !sets.empty() || !emit_jobs.empty() ||
          !output_dir.empty() || samples_given || seed_given || !vary_texts.empty()) {
        std::cerr << "error: --collect DIR takes no scenario, --grid, --set, -o, --emit-jobs, "
                     "--samples, --seed or --vary\n";
        return kExitBadInput;
      }
      const nmpc::SweepTally tally = nmpc::CollectSweep(collect_dir);
      if (!quiet)
        std::cout << fmt::format("{}: {} gathered into sweep.csv\n", collect_dir,
                                 nmpc::SweepTallyText(tally));
      return nmpc::SweepExitCode(tally, allow_degraded);
    }
    if (scenario_path.empty()) {
      std::cerr << "error: sweep needs a scenario file (or --collect DIR)\n";
      return kExitBadInput;
    }
    if (jobs_given && jobs <= 0) {
      std::cerr << fmt::format("error: -j {}: the number of points run at once must be 1 or more\n",
                               jobs);
      return kExitBadInput;
    }
    if (samples_given && sampling.samples <= 0) {
      std::cerr << fmt::format(
          "error: --samples {}: the number of random samples must be 1 or more\n",
          sampling.samples);
      return kExitBadInput;
    }
    if (seed_given && !samples_given) {
      std::cerr << "error: --seed needs --samples N (it seeds the random samples)\n";
      return kExitBadInput;
    }
    if (seed_given) {
      errno = 0;
      char* end = nullptr;
      const unsigned long long value = std::strtoull(seed_text.c_str(), &end, 10);
      if (seed_text.empty() || seed_text.size() > 20 ||
          seed_text.find_first_not_of("0123456789") != std::string::npos || errno == ERANGE ||
          end != seed_text.c_str() + seed_text.size()) {
        std::cerr << fmt::format(
            "error: --seed {}: expected an integer from 0 to 18446744073709551615\n", seed_text);
        return kExitBadInput;
      }
      sampling.seed = value;
    }
    std::vector<nmpc::SweepGrid> grids;
    grids.reserve(grid_texts.size());
    for (const auto& g : grid_texts) grids.push_back(nmpc::ParseSweepGrid(g));
    for (const auto& v : vary_texts) sampling.varies.push_back(nmpc::ParseSweepVary(v));
    if (output_dir.empty())
      output_dir =
          (fs::path("results") / (fs::path(scenario_path).stem().string() + "_sweep")).string();
    const nmpc::SweepPlan plan =
        nmpc::MakeSweepPlan(scenario_path, output_dir, grids, ParseOverrides(sets), sampling);
    const std::string self = SelfExecutable("nmpc-sim");
    if (!emit_jobs.empty()) {
      nmpc::EmitSweepJobs(self, plan, force, emit_jobs);
      const auto runnable =
          std::count_if(plan.points.begin(), plan.points.end(),
                        [](const nmpc::SweepPoint& p) { return p.invalid.empty(); });
      if (!quiet) {
        std::cout << fmt::format(
            "{} commands written to {}; afterwards: nmpc-sim sweep --collect {}\n", runnable,
            emit_jobs, output_dir);
        if (runnable < static_cast<long>(plan.points.size()))
          std::cout << fmt::format(
              "  {} drawn points are invalid and have no command (see {}/logs)\n",
              plan.points.size() - runnable, output_dir);
      }
      return kExitOk;
    }
    if (!jobs_given) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    jobs = std::min<int>(jobs, static_cast<int>(plan.points.size()));
    const bool tty = isatty(fileno(stderr)) && !quiet;
    const auto start = std::chrono::steady_clock::now();
    CatchStopSignals();
    nmpc::SweepTally tally;
    try {
      tally = nmpc::RunSweep(
          self, plan, jobs, force,
          [&](const nmpc::SweepProgress& p) {
            if (!tty) return;
            const double el =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double eta = p.done ? el / p.done * (p.total - p.done) : 0.0;
            std::fprintf(stderr, "\r  %d / %d points, %d ok, %d degraded, %d failed, ETA %.0f s   ",
                         p.done, p.total, p.ok, p.degraded, p.failed, eta);
          },
          [] { return g_stop_signal != 0; });
    } catch (const nmpc::SweepInterrupted& e) {
      if (tty) std::fprintf(stderr, "\r\033[K");
      std::cerr << "sweep: " << e.what() << "\n";
      return 128 + g_stop_signal;
    }
    if (tty) std::fprintf(stderr, "\r\033[K");
    if (!quiet)
      std::cout << fmt::format("sweep: {}, {} jobs\n  results: {}/sweep.csv\n",
                               nmpc::SweepTallyText(tally), jobs, output_dir);
    return nmpc::SweepExitCode(tally, allow_degraded);
  } catch (const nmpc::ScenarioError& e) {
    PrintIssues(e);
    return kExitBadInput;
  } catch (const nmpc::SweepNotPlaced& e) {  // the points ran: not bad input
    std::cerr << "error: " << e.what() << "\n";
    return kExitRunFailed;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }
}

int Main(int argc, char** argv) {
  nmpc::TuneMallocForRepeatedSolves();  // this process solves NLP after NLP
  nmpc::RegisterBuiltInControllers();
  CLI::App app{"nmpc-sim: nonlinear MPC and trajectory optimization from YAML scenarios"};
  app.set_version_flag("--version", std::string("nmpc-sim ") + NMPC_SIM_VERSION);
  app.require_subcommand(1);

  std::string scenario_path, output_dir;
  std::vector<std::string> sets;
  bool force = false, quiet = false, allow_degraded = false;

  auto add_common = [&](CLI::App* cmd, bool writes) {
    cmd->add_option("scenario", scenario_path, "scenario YAML file")->required();
    cmd->add_option("--set", sets, "override a scenario key: key.path=value (YAML value)");
    if (writes) {
      cmd->add_option("-o,--output", output_dir,
                      "results directory (default results/<scenario stem>)");
      cmd->add_flag("--force", force, "replace an existing non-empty results directory");
      cmd->add_flag("-q,--quiet", quiet, "print nothing but errors");
      cmd->add_flag("--allow-degraded", allow_degraded,
                    "exit 0 (not 3) for a run that completed but degraded (failed solves, "
                    "fallbacks, state bounds left)");
    }
  };
  CLI::App* run = app.add_subcommand("run", "simulate a closed loop and write its results");
  add_common(run, true);
  CLI::App* trajopt =
      app.add_subcommand("trajopt", "optimise a trajectory, replay it open loop and stabilized");
  add_common(trajopt, true);
  CLI::App* validate = app.add_subcommand("validate", "check a scenario and report every error");
  add_common(validate, false);
  bool dump = false;
  validate->add_flag("--dump", dump, "print the resolved scenario (every default filled in)");

  CLI::App* keys = app.add_subcommand(
      "keys", "print every scenario key (type, default, meaning) as a Markdown table");
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "run the cartesian product of --grid values and/or --samples random draws of --vary keys, "
      "in parallel, and gather sweep.csv");
  sweep->footer(
      "GRID VALUES (KEY=VALUES; KEY as for --set, and may index a list: plant.x0[0]):\n"
      "  a,b,c              values separated by ','\n"
      "  a;b;c              separated by ';' whenever a ';' appears (values may be lists: "
      "[1,0];[0.5,0])\n"
      "  [a, b, c]          a YAML flow list, one value per element\n"
      "  start:step:stop    a range, stop included when reached, exact decimals "
      "(0.1:0.1:0.5)\n"
      "  @FILE              a YAML file holding a list, one value per element\n"
      "MONTE CARLO (--samples N --seed S --vary KEY=DIST, DIST normal(mean, std), uniform(a, b)\n"
      "or choice(v1, v2, ...)):\n"
      "  sample i draws KEY from RandomStream(S, \"sample <i>: KEY\") and runs with a "
      "simulation.seed\n"
      "  derived from S and i (unless --set/--grid gives it); with --grid: grid x samples, the\n"
      "  same draws at every grid point. A distribution whose centre, (uniform) ends or (choice)\n"
      "  values are not valid is refused; a normal draw outside the valid range is an 'invalid'\n"
      "  point (not run, counted failed). sweep.json gets statistics (mean, std, min, p5, p50,\n"
      "  p95, max).\n"
      "--force replaces only a sweep directory nmpc-sim wrote (its sweep.json), never the\n"
      "working or home directory or one holding them; the new sweep replaces it when complete.\n"
      "Each point runs as `nmpc-sim run` (without --allow-degraded); sweep.csv has its status\n"
      "(ok, degraded, failed, or missing without a summary) and exit code.\n"
      "EXIT CODES: 0 every point ok, 3 some degraded and none failed (0 with --allow-degraded),\n"
      "1 a point failed or is missing, 2 bad input (nothing is written). --collect exits the\n"
      "same way.");
  std::vector<std::string> grids;
  int jobs = 0;
  std::string emit_jobs, collect_dir;
  sweep->add_option("scenario", scenario_path, "scenario YAML file");
  sweep->add_option("--grid", grids, "KEY=VALUES (see below; repeat for a cartesian product)");
  sweep->add_option("--set", sets, "override a scenario key for every point: key.path=value");
  nmpc::SweepSampling sampling;
  std::vector<std::string> varies;
  CLI::Option* samples_option =
      sweep->add_option("--samples", sampling.samples, "random samples (Monte Carlo), 1 or more");
  std::string seed_text;
  CLI::Option* seed_option = sweep->add_option(
      "--seed", seed_text, "seed of the random samples, an integer 0 to 2^64 - 1 (default 1)");
  sweep->add_option(
      "--vary", varies,
      "KEY=normal(mean, std), KEY=uniform(a, b) or KEY=choice(v1, ...): draw KEY per sample "
      "(repeatable)");
  CLI::Option* jobs_option =
      sweep->add_option("-j,--jobs", jobs, "points run at once, 1 or more (default: all cores)");
  sweep->add_option("-o,--output", output_dir, "sweep directory (default results/<stem>_sweep)");
  sweep->add_flag("--force", force, "replace a previous sweep directory (see below)");
  sweep->add_flag("-q,--quiet", quiet, "print nothing but errors");
  sweep->add_flag("--allow-degraded", allow_degraded,
                  "exit 0 (not 3) when some points are degraded and none failed");
  sweep->add_option("--emit-jobs", emit_jobs,
                    "write one command line per point to this file instead of running "
                    "(for GNU parallel or a Slurm array); gather with --collect");
  sweep->add_option("--collect", collect_dir,
                    "gather the finished points of DIR into DIR/sweep.csv");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }

  if (*keys) {
    std::cout << nmpc::ScenarioKeysMarkdown();
    return kExitOk;
  }
  if (*sweep)
    return RunSweepCommand(scenario_path, grids, sets, sampling, seed_text, varies,
                           samples_option->count() > 0, seed_option->count() > 0, jobs,
                           jobs_option->count() > 0, output_dir, force, quiet, allow_degraded,
                           emit_jobs, collect_dir);

  nmpc::Scenario scenario;
  const auto load_start = std::chrono::steady_clock::now();
  try {
    scenario = nmpc::LoadScenario(scenario_path, ParseOverrides(sets));
  } catch (const nmpc::ScenarioError& e) {
    PrintIssues(e);
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  }

  if (*validate) {
    if (dump) std::cout << nmpc::WriteScenarioYaml(scenario);
    else std::cout << fmt::format("{}: ok ({})\n", scenario_path, scenario.name);
    return kExitOk;
  }

  if (*run || *trajopt) {
    if (*run && !scenario.controller) {
      std::cerr << "error: " << scenario_path
                << ": 'run' needs a controller section (use 'trajopt' for a trajopt scenario)\n";
      return kExitBadInput;
    }
    if (*trajopt && !scenario.trajopt) {
      std::cerr << "error: " << scenario_path << ": 'trajopt' needs a trajopt section\n";
      return kExitBadInput;
    }
    nmpc::RunOptions options;
    options.load_wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
    options.output_dir = output_dir.empty() ? DefaultOutputDir(scenario_path) : output_dir;
    options.force = force;
    const bool tty = isatty(fileno(stderr)) && !quiet;
    if (tty) {
      // At most ten updates a second; the line is rewritten in place.
      options.progress = [last = -1.0](const nmpc::RunProgress& p) mutable {
        if (last >= 0.0 && p.wall_s - last < 0.1 && p.t < p.t_end) return;
        last = p.wall_s;
        const double span = p.t_end > p.t0 ? p.t_end - p.t0 : 1.0;
        const double eta = p.eta_s();
        std::fprintf(stderr,
                     "\r\033[K  t = %.3f / %.3f s (%3.0f%%)  solves %d  failures %d  ETA %s", p.t,
                     p.t_end, 100.0 * (p.t - p.t0) / span, p.solves, p.failures,
                     eta < 0.0 ? "--" : fmt::format("{:.1f} s", eta).c_str());
      };
    }
    try {
      const nmpc::RunReport report =
          *run ? nmpc::RunScenario(scenario, options) : nmpc::RunTrajopt(scenario, options);
      if (tty) std::fprintf(stderr, "\r\033[K");
      if (!quiet) std::cout << report.brief << "\n  results: " << report.output_dir << "\n";
      switch (report.status) {
        case nmpc::RunStatus::kOk:
          return kExitOk;
        case nmpc::RunStatus::kDegraded:
          return allow_degraded ? kExitOk : kExitDegraded;
        case nmpc::RunStatus::kFailed:
          return kExitRunFailed;
      }
      return kExitRunFailed;
    } catch (const std::exception& e) {
      if (tty) std::fprintf(stderr, "\n");
      std::cerr << "error: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  return kExitOk;
}

}  // namespace

// Main reports every error of a run where it happens; this catches what the
// command-line set-up itself could throw (CLI11's construction errors, bad_alloc).
int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitRunFailed;
  }
}
