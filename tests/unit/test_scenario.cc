// Scenario parsing: the malformed corpus (tests/data/bad, each file's first
// line names the message it must produce), located messages, overrides,
// defaults, and the resolved scenario reading back to itself.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "nmpc_sim/runner/controllers/lqr_entry.h"
#include "nmpc_sim/scenario/scenario_io.h"

using namespace nmpc;
namespace fs = std::filesystem;

namespace {
std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
const fs::path kSource = NMPC_SIM_SOURCE_DIR;
}  // namespace

TEST_CASE("every malformed scenario is rejected with its expected message", "[scenario]") {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "tests/data/bad")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const std::string text = ReadFile(entry.path());
    // One or more leading "# expect: <substring>" lines: the message must
    // contain each (a located key and a path-dependent detail, say).
    std::vector<std::string> expected;
    for (size_t at = 0; text.compare(at, 10, "# expect: ") == 0;) {
      const size_t end = text.find('\n', at);
      expected.push_back(text.substr(at + 10, end == std::string::npos ? end : end - at - 10));
      if (end == std::string::npos) break;
      at = end + 1;
    }
    INFO(entry.path().filename().string());
    REQUIRE(!expected.empty());
    try {
      LoadScenario(entry.path().string());
      FAIL("accepted");
    } catch (const ScenarioError& e) {
      REQUIRE(!e.issues().empty());
      for (const auto& part : expected) {
        INFO("should say: " << part);
        CHECK_THAT(std::string(e.what()), Catch::Contains(part));
      }
      for (const auto& issue : e.issues()) CHECK(issue.file == entry.path().string());
    }
  }
  CHECK(count >= 30);
}

TEST_CASE("messages carry file, line:column and key path", "[scenario]") {
  const std::string yaml =
      "name: x\n"
      "plant:\n"
      "  type: pendulum\n"
      "  x0: [1.0, 0.0, 2.0]\n"
      "controller: {type: constant, u: 0}\n"
      "simulation:\n"
      "  t_end: 1.0\n"
      "  rtoll: 1e-6\n";
  try {
    LoadScenarioFromString(yaml, "mem.yaml");
    FAIL("accepted");
  } catch (const ScenarioError& e) {
    REQUIRE(e.issues().size() == 2);  // every error, not only the first
    std::vector<std::string> lines;
    for (const auto& i : e.issues()) lines.push_back(i.ToString());
    CHECK_THAT(e.what(),
               Catch::Contains(
                   "mem.yaml:8:3: simulation.rtoll: unknown key 'rtoll' (did you mean 'rtol'?)"));
    CHECK_THAT(e.what(), Catch::Contains("mem.yaml:4:7: plant.x0: expected 2 numbers"));
  }
}

TEST_CASE("defaults are filled in and the resolved scenario reads back identically", "[scenario]") {
  for (const char* name : {"acrobot_free_swing.yaml", "quad_lemniscate_feedforward.yaml",
                           "planar_quadrotor_lqr_discrete.yaml"}) {
    const Scenario s = LoadScenario((kSource / "scenarios" / name).string());
    const std::string resolved = WriteScenarioYaml(s);
    const Scenario again = LoadScenarioFromString(resolved, "resolved.yaml");
    CHECK(WriteScenarioYaml(again) == resolved);
    CHECK(s.simulation.rtol == 1e-6);
    CHECK_THAT(resolved, Catch::Contains("rtol: 1e-06"));
  }
}

TEST_CASE("command-line overrides (--set) reach any key and are validated like the file",
          "[scenario]") {
  const std::string path = (kSource / "scenarios/acrobot_free_swing.yaml").string();
  Scenario s = LoadScenario(
      path, {ParseOverride("simulation.t_end=1.5"), ParseOverride("plant.params.m1=2.0")});
  CHECK(s.simulation.t_end == 1.5);
  CHECK(s.plant.params.at("m1") == 2.0);
  CHECK_THROWS_AS(LoadScenario(path, {ParseOverride("simulation.t_end=-1")}), ScenarioError);
  CHECK_THROWS_WITH(LoadScenario(path, {ParseOverride("simulation.tend=3")}),
                    Catch::Contains("did you mean 't_end'"));
  CHECK_THROWS_AS(ParseOverride("novalue"), std::invalid_argument);
}

TEST_CASE("every shipped scenario validates", "[scenario]") {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    INFO(entry.path().string());
    CHECK_NOTHROW(LoadScenario(entry.path().string()));
    ++count;
  }
  CHECK(count >= 2);
}

TEST_CASE("the key documentation covers the format", "[scenario]") {
  const auto docs = DescribeScenarioKeys();
  auto has = [&](const std::string& prefix) {
    for (const auto& d : docs)
      if (d.path.rfind(prefix, 0) == 0) return true;
    return false;
  };
  CHECK(has("controller.N (when controller.type = nmpc)"));
  CHECK(has("simulation.rtol"));
  CHECK(has("reference.trajectory.tfac"));
  CHECK(has("trajopt.state_guess.times"));
}

TEST_CASE("issues about --set keys point at the command line", "[scenario]") {
  const std::string path = (kSource / "scenarios/pendulum_nmpc_hs.yaml").string();
  try {
    LoadScenario(path, {ParseOverride("controller.N=-1")});
    FAIL("accepted");
  } catch (const ScenarioError& e) {
    REQUIRE(e.issues().size() == 1);
    CHECK(e.issues()[0].line == 0);
    CHECK_THAT(e.issues()[0].ToString(), Catch::Contains("(from --set controller.N=-1)"));
  }
}

TEST_CASE("LQR control bounds: scalar or per control, lower <= upper; not in replay.lqr",
          "[scenario]") {
  const std::string lqr = (kSource / "scenarios/planar_quadrotor_lqr_continuous.yaml").string();
  Scenario s = LoadScenario(
      lqr, {ParseOverride("controller.u_lower=0"), ParseOverride("controller.u_upper=[6, 7]")});
  CHECK(s.controller->As<LqrSpec>().u_lower.Resolve(2, 0.0) == Eigen::Vector2d(0.0, 0.0));
  CHECK(s.controller->As<LqrSpec>().u_upper.Resolve(2, 0.0) == Eigen::Vector2d(6.0, 7.0));
  CHECK_THROWS_WITH(
      LoadScenario(lqr,
                   {ParseOverride("controller.u_lower=8"), ParseOverride("controller.u_upper=6")}),
      Catch::Contains("controller.u_lower: lower bound 8 is above the upper bound 6"));
  CHECK_THROWS_WITH(LoadScenario(lqr, {ParseOverride("controller.u_upper=[1, 2, 3]")}),
                    Catch::Contains("controller.u_upper: expected a scalar or 2 numbers"));
  const std::string fh = (kSource / "scenarios/planar_quadrotor_lqr_finite_horizon.yaml").string();
  CHECK_THROWS_WITH(LoadScenario(fh, {ParseOverride("controller.u_lower=[0, 9]"),
                                      ParseOverride("controller.u_upper=[8, 8]")}),
                    Catch::Contains("lower bound 9 is above the upper bound 8 (component 1)"));
  CHECK(LoadScenario(fh, {ParseOverride("controller.u_upper=8")})
            .controller->As<FiniteHorizonLqrSpec>()
            .u_upper.is_set);
  const std::string trajopt = (kSource / "scenarios/planar_quadrotor_trajopt.yaml").string();
  CHECK_THROWS_WITH(LoadScenario(trajopt, {ParseOverride("replay.lqr.u_upper=8")}),
                    Catch::Contains("the replay's LQR is clipped to trajopt.u_upper"));
}

TEST_CASE("a trajopt without a replay section is told only what the replay needs", "[scenario]") {
  // Keys a section does not use are errors only where written: an absent
  // replay section holds no replay.lqr.u_lower.
  const std::string text =
      "name: t\nplant: {type: pendulum, x0: [0, 0]}\ntrajopt: {tf: 1, Q: 1, R: 1}\n";
  try {
    LoadScenarioFromString(text, "t.yaml");
    FAIL("accepted");
  } catch (const ScenarioError& e) {
    std::vector<std::string> paths;
    for (const auto& issue : e.issues()) paths.push_back(issue.path);
    CHECK(paths == std::vector<std::string>{"replay.lqr.Q", "replay.lqr.R"});
  }
}
