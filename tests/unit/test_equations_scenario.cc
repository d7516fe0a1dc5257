// Equation plants in scenarios (plant.type equations): reading, --set of
// their params, the resolved scenario, and the closed loop / trajectory
// optimisation of scenarios/equations/*.yaml against the built-in plants'
// runs of the same scenarios.
#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/runner/run_trajopt.h"
#include "nmpc_sim/runner/scenario_objects.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = NMPC_SIM_SOURCE_DIR;

const char* kVanDerPol = R"(name: vdp
plant:
  type: equations
  states: [p, v]
  controls: [u]
  params: {mu: 1.5}
  define:
    damp: mu*(1 - p^2)
  equations:
    p: v
    v: damp*v - p + u
  x0: [1.0, 0.0]
controller: {type: constant, u: 0.5}
simulation: {t_end: 1}
)";

using nmpc_test::Csv;
using nmpc_test::ReadCsv;

fs::path FreshDir(const std::string& name) {
  return nmpc_test::FreshDir("nmpc_sim_equations_", name);
}

// Same columns, same rows, every number within `tolerance` (relative to 1).
void CheckSameCsv(const fs::path& a, const fs::path& b, double tolerance) {
  INFO(a.string() << " vs " << b.string());
  const Csv x = ReadCsv(a), y = ReadCsv(b);
  REQUIRE(x.header == y.header);
  REQUIRE(x.rows.size() == y.rows.size());
  REQUIRE(!x.rows.empty());
  double worst = 0.0;
  for (std::size_t r = 0; r < x.rows.size(); ++r) {
    REQUIRE(x.rows[r].size() == y.rows[r].size());
    for (std::size_t c = 0; c < x.rows[r].size(); ++c) {
      const double d =
          std::abs(x.rows[r][c] - y.rows[r][c]) / std::max(1.0, std::abs(x.rows[r][c]));
      if (!(d <= worst)) worst = d;  // NaN counts as a mismatch
    }
  }
  CHECK(worst <= tolerance);
}

}  // namespace

TEST_CASE("an equations plant is read from a scenario, params overridable with --set",
          "[scenario][expr]") {
  const nmpc::Scenario s = nmpc::LoadScenarioFromString(kVanDerPol, "vdp.yaml");
  CHECK(s.plant.states == std::vector<std::string>{"p", "v"});
  REQUIRE(s.plant.equations.size() == 2);
  CHECK(s.plant.equations[1].name == "v");
  CHECK(s.plant.equations[1].text == "damp*v - p + u");
  CHECK(s.plant.equations[1].line == 11);
  CHECK(s.plant.equations[1].column == 8);
  auto plant = nmpc::BuildPlant(s);
  CHECK(plant->type_name() == "equations");
  Eigen::VectorXd f;
  plant->Dynamics(*plant->MakeWorkspace(), Eigen::Vector2d(2.0, 1.0),
                  Eigen::VectorXd::Constant(1, 0.0), 0.0, &f);
  CHECK(f(1) == 1.5 * (1 - 4.0) - 2.0);
  const nmpc::Scenario changed = nmpc::LoadScenarioFromString(
      kVanDerPol, "vdp.yaml", {nmpc::ParseOverride("plant.params.mu=2")});
  auto plant2 = nmpc::BuildPlant(changed);
  plant2->Dynamics(*plant2->MakeWorkspace(), Eigen::Vector2d(2.0, 1.0),
                   Eigen::VectorXd::Constant(1, 0.0), 0.0, &f);
  CHECK(f(1) == 2.0 * (1 - 4.0) - 2.0);
  REQUIRE(plant2->parameters().size() == 1);
  CHECK(plant2->parameters()[0].value == 2.0);
  // An expression error from --set is located at the command line.
  try {
    nmpc::LoadScenarioFromString(kVanDerPol, "vdp.yaml",
                                 {nmpc::ParseOverride("plant.equations.v=damp*v - q")});
    FAIL("accepted");
  } catch (const nmpc::ScenarioError& e) {
    REQUIRE(e.issues().size() == 1);
    CHECK(e.issues()[0].path == "plant.equations.v");
    CHECK(e.issues()[0].message.find("column 10 of the expression: unknown name 'q'") == 0);
    CHECK(e.issues()[0].message.find("(from --set") != std::string::npos);
  }
  // The x0 size is checked against the states.
  std::string three = kVanDerPol;
  three.replace(three.find("[1.0, 0.0]"), 10, "[1.0, 0.0, 2.0]");
  CHECK_THROWS_WITH(nmpc::LoadScenarioFromString(three, "vdp.yaml"),
                    Catch::Contains("plant.x0: expected 2 numbers"));
}

TEST_CASE("the resolved scenario of an equations plant reads back to the same plant",
          "[scenario][expr]") {
  const nmpc::Scenario s =
      nmpc::LoadScenario((kSource / "scenarios/equations/acrobot.yaml").string());
  const std::string text = nmpc::WriteScenarioYaml(s);
  const nmpc::Scenario again = nmpc::LoadScenarioFromString(text, "resolved.yaml");
  REQUIRE(again.plant.define.size() == s.plant.define.size());
  for (std::size_t i = 0; i < s.plant.define.size(); ++i) {
    CHECK(again.plant.define[i].name == s.plant.define[i].name);  // the order is kept
    CHECK(again.plant.define[i].text == s.plant.define[i].text);
  }
  REQUIRE(again.plant.equations.size() == s.plant.equations.size());
  for (std::size_t i = 0; i < s.plant.equations.size(); ++i)
    CHECK(again.plant.equations[i].text == s.plant.equations[i].text);
  CHECK(again.plant.units == s.plant.units);
  CHECK(again.plant.params == s.plant.params);
  auto plant = nmpc::BuildPlant(again);
  CHECK(plant->state_units() == std::vector<std::string>{"rad", "rad", "rad/s", "rad/s"});
  CHECK(plant->control_units() == std::vector<std::string>{"N m"});
}

TEST_CASE("the equations pendulum runs the built-in pendulum's closed loops with every method",
          "[scenario][expr]") {
  const nmpc::Scenario equations =
      nmpc::LoadScenario((kSource / "scenarios/equations/pendulum.yaml").string());
  for (const char* method : {"dt", "ds", "hs"}) {
    INFO(method);
    const nmpc::Scenario builtin = nmpc::LoadScenario(
        (kSource / (std::string("scenarios/pendulum_nmpc_") + method + ".yaml")).string());
    nmpc::Scenario same = builtin;
    same.plant = equations.plant;
    const fs::path a = FreshDir(std::string("builtin_") + method);
    const fs::path b = FreshDir(std::string("equations_") + method);
    const nmpc::RunReport ra = nmpc::RunScenario(builtin, {a.string(), false, {}});
    const nmpc::RunReport rb = nmpc::RunScenario(same, {b.string(), false, {}});
    REQUIRE(ra.ok);
    REQUIRE(rb.ok);
    CHECK(ra.status == rb.status);
    CheckSameCsv(a / "trajectory.csv", b / "trajectory.csv", 1e-9);
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

TEST_CASE("the equations acrobot's swing-up plans and replays as the built-in acrobot's",
          "[scenario][expr]") {
  const nmpc::Scenario equations =
      nmpc::LoadScenario((kSource / "scenarios/equations/acrobot.yaml").string());
  const nmpc::Scenario builtin =
      nmpc::LoadScenario((kSource / "scenarios/acrobot_swingup.yaml").string());
  nmpc::Scenario same = builtin;
  same.plant = equations.plant;
  const fs::path a = FreshDir("builtin_swingup"), b = FreshDir("equations_swingup");
  const nmpc::RunReport ra = nmpc::RunTrajopt(builtin, {a.string(), false, {}});
  const nmpc::RunReport rb = nmpc::RunTrajopt(same, {b.string(), false, {}});
  REQUIRE(ra.ok);
  REQUIRE(rb.ok);
  for (const char* file : {"plan.csv", "open_loop.csv", "stabilized.csv"})
    CheckSameCsv(a / file, b / file, 1e-9);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("the equations planar quadrotor runs the built-in one's LQR closed loop",
          "[scenario][expr]") {
  const nmpc::Scenario equations =
      nmpc::LoadScenario((kSource / "scenarios/equations/planar_quadrotor.yaml").string());
  const nmpc::Scenario builtin =
      nmpc::LoadScenario((kSource / "scenarios/planar_quadrotor_lqr_continuous.yaml").string());
  nmpc::Scenario same = builtin;
  same.plant = equations.plant;
  const fs::path a = FreshDir("builtin_pq"), b = FreshDir("equations_pq");
  REQUIRE(nmpc::RunScenario(builtin, {a.string(), false, {}}).ok);
  REQUIRE(nmpc::RunScenario(same, {b.string(), false, {}}).ok);
  CheckSameCsv(a / "trajectory.csv", b / "trajectory.csv", 1e-9);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("the equations quadcopter runs the built-in quadcopter's NMPC closed loop",
          "[scenario][expr]") {
  nmpc::Scenario equations =
      nmpc::LoadScenario((kSource / "scenarios/equations/quadcopter.yaml").string());
  equations.output.plans = true;  // the horizon plans too
  nmpc::Scenario builtin = equations;
  builtin.plant = nmpc::PlantSpec();
  builtin.plant.type = "quadcopter";
  builtin.plant.x0 = equations.plant.x0;
  const fs::path a = FreshDir("builtin_quad"), b = FreshDir("equations_quad");
  const nmpc::RunReport ra = nmpc::RunScenario(builtin, {a.string(), false, {}});
  const nmpc::RunReport rb = nmpc::RunScenario(equations, {b.string(), false, {}});
  REQUIRE(ra.ok);
  REQUIRE(rb.ok);
  CHECK(ra.status == rb.status);
  CheckSameCsv(a / "trajectory.csv", b / "trajectory.csv", 1e-9);
  CheckSameCsv(a / "plans.csv", b / "plans.csv", 1e-9);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("every scenarios/equations file validates and is an equations plant",
          "[scenario][expr]") {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios/equations")) {
    if (entry.path().extension() != ".yaml") continue;
    INFO(entry.path().string());
    const nmpc::Scenario s = nmpc::LoadScenario(entry.path().string());
    CHECK(s.plant.type == "equations");
    ++files;
  }
  CHECK(files >= 4);
}

TEST_CASE("a malformed equations map is one error, not one per state as well", "[scenario][expr]") {
  try {
    nmpc::LoadScenario((kSource / "tests/data/bad/equations_not_a_map.yaml").string());
    FAIL("accepted");
  } catch (const nmpc::ScenarioError& e) {
    REQUIRE(e.issues().size() == 1);
    CHECK(e.issues()[0].path == "plant.equations");
    CHECK(e.issues()[0].line == 7);
  }
}

TEST_CASE("a run whose equations turn non-finite names the expression", "[scenario][expr]") {
  // p falls through 0 at t = 0.1, where sqrt(p) stops being a number.
  const char* text = R"(name: nan
plant:
  type: equations
  states: [p]
  define:
    root: sqrt(p)
  equations:
    p: root - 1 - root
  x0: [0.1]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
)";
  const nmpc::Scenario s = nmpc::LoadScenarioFromString(text, "nan.yaml");
  const fs::path out = FreshDir("nan");
  const nmpc::RunReport r = nmpc::RunScenario(s, {out.string(), false, {}});
  CHECK_FALSE(r.ok);
  INFO(r.message);
  CHECK(r.message.find("non-finite plant derivative") != std::string::npos);
  CHECK(r.message.find("(plant.define.root: the value is NaN") != std::string::npos);
  fs::remove_all(out);
}

TEST_CASE("a malformed x0 does not hide the equations' own errors", "[scenario][expr]") {
  std::string text = kVanDerPol;
  text.replace(text.find("[1.0, 0.0]"), 10, "[1.0, zero]");
  text.replace(text.find("damp*v - p + u"), 14, "damp*v - q + u");
  try {
    nmpc::LoadScenarioFromString(text, "vdp.yaml");
    FAIL("accepted");
  } catch (const nmpc::ScenarioError& e) {
    REQUIRE(e.issues().size() == 2);
    CHECK(e.issues()[0].path == "plant.x0[1]");
    CHECK(e.issues()[1].path == "plant.equations.v");
    CHECK(e.issues()[1].line == 11);
  }
}
