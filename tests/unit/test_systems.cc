// End to end: the systems written as equations that ship as scenarios
// (cart-pole swing-up by trajopt and by NMPC, car parking, CSTR), each run
// through the nmpc-sim binary and judged from the files it writes.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include "test_support.h"

namespace fs = std::filesystem;

namespace {
using nmpc_test::RunBinary;

const fs::path kSource = NMPC_SIM_SOURCE_DIR;
constexpr double kPi = 3.141592653589793;

fs::path FreshDir(const std::string& name) {
  return nmpc_test::FreshDir("nmpc_sim_systems_", name);
}

// A CSV by column name: column(name)[row].
struct Table {
  std::map<std::string, std::vector<double>> columns;
  std::size_t rows = 0;
  const std::vector<double>& operator[](const std::string& name) const {
    const auto it = columns.find(name);
    if (it == columns.end()) FAIL("no column " << name);
    return it->second;
  }
};

Table ReadTable(const fs::path& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
  Table t;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::size_t c = 0;
    for (std::string cell; std::getline(ss, cell, ','); ++c)
      t.columns[header.at(c)].push_back(std::stod(cell));
    ++t.rows;
  }
  return t;
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  REQUIRE(in);
  return nlohmann::json::parse(in);
}

double Max(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double MaxAbs(const std::vector<double>& v) { return std::max(Max(v), -Min(v)); }

std::string Scenario(const std::string& stem) {
  return (kSource / "scenarios" / (stem + ".yaml")).string();
}

// A replay's reported final state and goal error are those of its CSV's last
// row (goal: the plan's last knot).
void CheckReplayFigures(const nlohmann::json& replay, const Table& csv, const Table& plan,
                        const std::vector<std::string>& states) {
  for (const std::string& s : states) {
    INFO(s);
    const double last = csv[s].back();
    CHECK(replay["final_state"][s].get<double>() == Approx(last).margin(1e-12));
    CHECK(replay["goal_error"][s].get<double>() ==
          Approx(std::abs(last - plan[s].back())).margin(1e-9));
  }
}

}  // namespace

TEST_CASE(
    "e2e: the cart-pole swings up by trajopt within its cart and force bounds, and the "
    "stabilized replay holds it upright",
    "[e2e][systems]") {
  const fs::path out = FreshDir("cartpole_swingup");
  REQUIRE(RunBinary("trajopt " + Scenario("cartpole_swingup") + " -o " + out.string()) == 0);
  const nlohmann::json summary = ReadJson(out / "summary.json");
  CHECK(summary["solve"]["success"].get<bool>());
  const Table plan = ReadTable(out / "plan.csv");
  REQUIRE(plan.rows == 51);  // N + 1 knots
  // From hanging at rest to upright at rest (terminal constraint).
  CHECK(std::abs(plan["theta"].front()) < 1e-9);
  CHECK(plan["theta"].back() == Approx(kPi).margin(1e-6));
  for (const char* s : {"x", "dx", "dtheta"}) CHECK(std::abs(plan[s].back()) < 1e-6);
  // The bounds hold at every knot, and the force bound is what the plan rides.
  CHECK(MaxAbs(plan["x"]) <= 1.0 + 1e-8);
  CHECK(MaxAbs(plan["F"]) <= 12.0 + 1e-8);
  CHECK(MaxAbs(plan["F"]) >= 12.0 - 1e-6);

  const Table open_loop = ReadTable(out / "open_loop.csv");
  const Table stabilized = ReadTable(out / "stabilized.csv");
  const std::vector<std::string> states{"x", "theta", "dx", "dtheta"};
  const nlohmann::json& replays = summary["replays"];
  CheckReplayFigures(replays["open_loop"], open_loop, plan, states);
  CheckReplayFigures(replays["stabilized"], stabilized, plan, states);
  CHECK(stabilized["t"].back() == 4.0);
  // Open loop the pole falls off the unstable upright; the finite-horizon LQR
  // keeps it there to t = 4 s, 1.5 s after the plan ends.
  CHECK(replays["open_loop"]["goal_error"]["theta"].get<double>() > 1.0);
  for (const std::string& s : states)
    CHECK(replays["stabilized"]["goal_error"][s].get<double>() < 1e-4);
  // Clipped to the same force bound: the saturated samples are the rows at it.
  CHECK(MaxAbs(stabilized["F"]) <= 12.0);
  const long at_bound = std::count_if(stabilized["F"].begin(), stabilized["F"].end(),
                                      [](double f) { return std::abs(f) >= 12.0 - 1e-12; });
  CHECK(replays["stabilized"]["saturation"]["saturated_samples"].get<long>() == at_bound);
  CHECK(replays["stabilized"]["saturation"]["samples"].get<long>() ==
        static_cast<long>(stabilized.rows));
  CHECK(summary["status"] == "ok");
  fs::remove_all(out);
}

TEST_CASE("e2e: NMPC swings the cart-pole up from hanging and balances it at the rail's centre",
          "[e2e][systems]") {
  const fs::path out = FreshDir("cartpole_nmpc");
  REQUIRE(RunBinary("run " + Scenario("cartpole_nmpc") + " -o " + out.string()) == 0);
  const Table traj = ReadTable(out / "trajectory.csv");
  CHECK(traj["theta"].front() == 0.0);
  double worst_after_2s = 0.0;
  for (std::size_t i = 0; i < traj.rows; ++i)
    if (traj["t"][i] >= 2.0)
      worst_after_2s = std::max(worst_after_2s, std::abs(traj["theta"][i] - kPi));
  CHECK(worst_after_2s < 0.05);
  CHECK(std::abs(traj["x"].back()) < 0.02);
  CHECK(MaxAbs(traj["x"]) <= 1.0);
  CHECK(MaxAbs(traj["F"]) <= 12.0);
  CHECK(MaxAbs(traj["F"]) == 12.0);  // the swing uses the full force
  const nlohmann::json summary = ReadJson(out / "summary.json");
  CHECK(summary["solves"]["failures"].get<int>() == 0);
  CHECK(summary["degradation"]["state_bound_violation_rows"].get<int>() == 0);
  fs::remove_all(out);
}

TEST_CASE("e2e: the car parks at the curb with its state bounds held at every knot",
          "[e2e][systems]") {
  const fs::path out = FreshDir("car_parking");
  REQUIRE(RunBinary("trajopt " + Scenario("car_parking") + " -o " + out.string()) == 0);
  const Table plan = ReadTable(out / "plan.csv");
  auto within = [&](const char* name, double lo, double hi) {
    INFO(name);
    CHECK(Min(plan[name]) >= lo - 1e-8);
    CHECK(Max(plan[name]) <= hi + 1e-8);
  };
  within("y", -0.05, 4.0);
  within("psi", -0.8, 0.8);
  within("v", -2.0, 2.0);
  within("a", -1.5, 1.5);
  within("delta", -0.6, 0.6);
  CHECK(MaxAbs(plan["delta"]) >= 0.6 - 1e-6);  // full lock on the way
  // The plan ends at the goal pose, at rest.
  CHECK(plan["x"].back() == Approx(6.0).margin(1e-6));
  for (const char* s : {"y", "psi", "v"}) CHECK(std::abs(plan[s].back()) < 1e-6);
  // The stabilized replay's pose error, from its CSV and as reported.
  const nlohmann::json summary = ReadJson(out / "summary.json");
  const nlohmann::json& stabilized = summary["replays"]["stabilized"];
  const Table replay = ReadTable(out / "stabilized.csv");
  const double position_error = std::hypot(replay["x"].back() - 6.0, replay["y"].back());
  CHECK(position_error < 0.02);
  CHECK(std::abs(replay["psi"].back()) < 0.01);
  CHECK(stabilized["goal_position_error_m"].get<double>() == Approx(position_error).margin(1e-12));
  CHECK(summary["degradation"]["state_bound_violation_rows"].get<int>() == 0);
  const double min_psi = Min(plan["psi"]);
  fs::remove_all(out);

  // A tighter heading limit, by name on the command line, is held at every
  // knot and shapes the plan (the default plan turns further).
  REQUIRE(min_psi < -0.55);
  const fs::path tight = FreshDir("car_parking_tight");
  const int code = RunBinary("trajopt " + Scenario("car_parking") + " -o " + tight.string() +
                             " --set trajopt.x_lower.psi=-0.5 --set trajopt.x_upper.psi=0.5");
  CHECK((code == 0 || code == 3));  // 3: the replays may cross it between knots
  const Table tight_plan = ReadTable(tight / "plan.csv");
  CHECK(MaxAbs(tight_plan["psi"]) <= 0.5 + 1e-8);
  CHECK(MaxAbs(tight_plan["psi"]) >= 0.5 - 1e-6);
  CHECK(ReadJson(tight / "summary.json")["solve"]["success"].get<bool>());
  fs::remove_all(tight);
}

TEST_CASE("e2e: NMPC takes the CSTR to its set point riding the temperature limit",
          "[e2e][systems]") {
  const fs::path out = FreshDir("cstr");
  REQUIRE(RunBinary("run " + Scenario("cstr") + " -o " + out.string()) == 0);
  const Table traj = ReadTable(out / "trajectory.csv");
  // The limit T <= 368 K holds at every row (to the run's bound tolerance)
  // and is active: the temperature reaches it on the way.
  CHECK(Max(traj["T"]) <= 368.0 * (1 + 1e-9) + 1e-6);
  CHECK(Max(traj["T"]) >= 367.99);
  CHECK(traj["C_A"].back() == Approx(0.25).margin(1e-3));
  CHECK(traj["T"].back() < 367.0);  // settled below the limit
  CHECK(Min(traj["T_c"]) >= 250.0);
  CHECK(Max(traj["T_c"]) <= 320.0);
  const nlohmann::json summary = ReadJson(out / "summary.json");
  CHECK(summary["solves"]["failures"].get<int>() == 0);
  CHECK(summary["degradation"]["state_bound_violation_rows"].get<int>() == 0);
  // The scenario's vectors by name are written by position in the resolved
  // scenario, which reruns to the same trajectory byte for byte.
  std::ifstream resolved_in(out / "scenario.resolved.yaml");
  std::stringstream resolved;
  resolved << resolved_in.rdbuf();
  CHECK_THAT(resolved.str(), Catch::Contains("x_upper: [.inf, 368]"));
  CHECK_THAT(resolved.str(), Catch::Contains("x0: [0.5, 350]"));
  const fs::path again = FreshDir("cstr_again");
  REQUIRE(RunBinary("run " + (out / "scenario.resolved.yaml").string() + " -o " + again.string()) ==
          0);
  auto text = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  CHECK(text(out / "trajectory.csv") == text(again / "trajectory.csv"));
  fs::remove_all(again);
  fs::remove_all(out);

  // Without the limit the same controller overshoots it.
  const fs::path free = FreshDir("cstr_unbounded");
  REQUIRE(RunBinary("run " + Scenario("cstr") + " -o " + free.string() +
                    " --set controller.x_upper.T=.inf") == 0);
  CHECK(Max(ReadTable(free / "trajectory.csv")["T"]) > 370.0);
  fs::remove_all(free);
}
