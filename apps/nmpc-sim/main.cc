// nmpc-sim: the command line. Parses arguments, loads a scenario, calls the
// library, reports. Exit codes: 0 success, 1 a run that failed, 2 bad input.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/runner/run_trajopt.h"
#include "nmpc_sim/scenario/scenario_io.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

std::string DefaultOutputDir(const std::string& scenario_path) {
  return (std::filesystem::path("results") / std::filesystem::path(scenario_path).stem()).string();
}

std::vector<nmpc::ScenarioOverride> ParseOverrides(const std::vector<std::string>& sets) {
  std::vector<nmpc::ScenarioOverride> out;
  for (const auto& s : sets) out.push_back(nmpc::ParseOverride(s));
  return out;
}

void PrintIssues(const nmpc::ScenarioError& e) {
  for (const auto& issue : e.issues()) std::cerr << "error: " << issue.ToString() << "\n";
  std::cerr << fmt::format("{} error{} in the scenario; nothing was run\n", e.issues().size(),
                           e.issues().size() == 1 ? "" : "s");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nmpc-sim: nonlinear MPC and trajectory optimization from YAML scenarios"};
  app.set_version_flag("--version", std::string("nmpc-sim ") + NMPC_SIM_VERSION);
  app.require_subcommand(1);

  std::string scenario_path, output_dir;
  std::vector<std::string> sets;
  bool force = false, quiet = false;

  auto add_common = [&](CLI::App* cmd, bool writes) {
    cmd->add_option("scenario", scenario_path, "scenario YAML file")->required();
    cmd->add_option("--set", sets, "override a scenario key: key.path=value (YAML value)");
    if (writes) {
      cmd->add_option("-o,--output", output_dir, "results directory (default results/<scenario stem>)");
      cmd->add_flag("--force", force, "replace an existing non-empty results directory");
      cmd->add_flag("-q,--quiet", quiet, "print nothing but errors");
    }
  };
  CLI::App* run = app.add_subcommand("run", "simulate a closed loop and write its results");
  add_common(run, true);
  CLI::App* trajopt = app.add_subcommand("trajopt", "optimise a trajectory, replay it open loop and stabilized");
  add_common(trajopt, true);
  CLI::App* validate = app.add_subcommand("validate", "check a scenario and report every error");
  add_common(validate, false);
  bool dump = false;
  validate->add_flag("--dump", dump, "print the resolved scenario (every default filled in)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }

  nmpc::Scenario scenario;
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
      std::cerr << "error: " << scenario_path << ": 'run' needs a controller section (use 'trajopt' for a trajopt scenario)\n";
      return kExitBadInput;
    }
    if (*trajopt && !scenario.trajopt) {
      std::cerr << "error: " << scenario_path << ": 'trajopt' needs a trajopt section\n";
      return kExitBadInput;
    }
    nmpc::RunOptions options;
    options.output_dir = output_dir.empty() ? DefaultOutputDir(scenario_path) : output_dir;
    options.force = force;
    const bool tty = isatty(fileno(stderr)) && !quiet;
    if (tty) {
      const double t0 = scenario.simulation.t0;
      const double t1 = scenario.simulation.t_end > t0 ? scenario.simulation.t_end : t0 + 1.0;
      options.progress = [t0, t1](double t) {
        std::fprintf(stderr, "\r  t = %.3f / %.3f s (%3.0f%%)", t, t1, 100.0 * (t - t0) / (t1 - t0));
      };
    }
    try {
      const nmpc::RunReport report =
          *run ? nmpc::RunScenario(scenario, options) : nmpc::RunTrajopt(scenario, options);
      if (tty) std::fprintf(stderr, "\r\033[K");
      if (!quiet) std::cout << report.brief << "\n  results: " << report.output_dir << "\n";
      return report.ok ? kExitOk : kExitRunFailed;
    } catch (const std::exception& e) {
      if (tty) std::fprintf(stderr, "\n");
      std::cerr << "error: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  return kExitOk;
}
