// summary.json's `timings` (runner/run_timings.h): the phases one after the
// other, each within the run's wall time, the solves within the simulation.
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/runner/run_timings.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = NMPC_SIM_SOURCE_DIR;

// The phases' invariants against the summary's other timing fields.
void CheckPhases(const nlohmann::json& s) {
  REQUIRE(s.contains("timings"));
  const nlohmann::json& t = s["timings"];
  for (const char* key : {"setup_s", "simulate_s", "solves_s", "results_s", "process_cpu_s"}) {
    INFO(key);
    REQUIRE(t.contains(key));
    CHECK(t[key].get<double>() >= 0.0);
  }
  const double wall = s["wall_s"].get<double>();
  // setup, then the simulation: one after the other inside wall_s.
  CHECK(t["setup_s"].get<double>() + t["simulate_s"].get<double>() <= wall);
  CHECK(t["simulate_s"].get<double>() == s["simulation_wall_s"].get<double>());
  CHECK(t["solves_s"].get<double>() <= t["simulate_s"].get<double>());
  CHECK(t["solves_s"].get<double>() == s["solves"]["solve_wall_s"]["total"].get<double>());
  CHECK(t["process_cpu_s"].get<double>() > 0.0);
}

}  // namespace

TEST_CASE("timings: nmpc-sim run reports load, setup, simulate, solves, results",
          "[timings][e2e]") {
  const fs::path out = nmpc_test::FreshDir("nmpc_sim_timings_", "cli");
  REQUIRE(nmpc_test::RunBinary("run " + (kSource / "scenarios/pendulum_nmpc_dt.yaml").string() +
                               " -o " + out.string() + " -q") == 0);
  const auto s = nlohmann::json::parse(nmpc_test::ReadText(out / "summary.json"));
  CheckPhases(s);
  // main measured the scenario's loading.
  REQUIRE(s["timings"].contains("load_s"));
  CHECK(s["timings"]["load_s"].get<double>() > 0.0);
  fs::remove_all(out);
}

TEST_CASE("timings: load_s is left out when the caller did not measure it", "[timings]") {
  const nmpc::Scenario scenario =
      nmpc::LoadScenario((kSource / "scenarios/pendulum_nmpc_dt.yaml").string());
  nmpc::RunOptions options;
  options.output_dir = nmpc_test::FreshDir("nmpc_sim_timings_", "lib").string();
  const nmpc::RunReport report = nmpc::RunScenario(scenario, options);
  REQUIRE(report.ok);
  const auto s =
      nlohmann::json::parse(nmpc_test::ReadText(fs::path(options.output_dir) / "summary.json"));
  CheckPhases(s);
  CHECK_FALSE(s["timings"].contains("load_s"));
  fs::remove_all(options.output_dir);
}

TEST_CASE("timings: the process CPU clock is positive and does not go back", "[timings]") {
  const double before = nmpc::ProcessCpuSeconds();
  volatile double sink = 0.0;
  for (int i = 0; i < 1000000; ++i) sink = sink + 1e-9 * i;
  const double after = nmpc::ProcessCpuSeconds();
  CHECK(before > 0.0);
  CHECK(after >= before);
}
