// Per-state and per-control vectors by name (scenario/scenario_names.h): a
// map reads as the positional vector it means, unnamed entries take the
// key's default, and the resolved scenario writes positions.
#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "nmpc_sim/runner/controllers/lqr_entry.h"
#include "nmpc_sim/runner/controllers/nmpc_entry.h"
#include "nmpc_sim/scenario/scenario_io.h"

namespace {

// The built-in pendulum (states theta, omega; control tau) with every
// per-state and per-control key of an NMPC controller.
std::string Pendulum(const std::string& x0, const std::string& keys) {
  return "name: p\nplant:\n  type: pendulum\n  x0: " + x0 +
         "\nreference: {type: constant, state: 0, control: 0}\ncontroller:\n  type: nmpc\n"
         "  method: direct_transcription\n  N: 5\n" +
         keys + "simulation:\n  t_end: 0.2\n";
}

}  // namespace

TEST_CASE("a vector by name reads as the same vector by position", "[scenario]") {
  const nmpc::Scenario by_position = nmpc::LoadScenarioFromString(
      Pendulum("[1.0, -0.5]",
               "  Q: [10, 0]\n  R: [0.1]\n  x_lower: [-.inf, -8]\n  x_upper: [3.2, .inf]\n"
               "  u_upper: [5]\n"),
      "list.yaml");
  const nmpc::Scenario by_name = nmpc::LoadScenarioFromString(
      Pendulum(
          "{omega: -0.5, theta: 1.0}",
          "  Q: {theta: 10}\n  R: {tau: 0.1}\n  x_lower: {omega: -8}\n  x_upper: {theta: 3.2}\n"
          "  u_upper: {tau: 5}\n"),
      "map.yaml");
  // The resolved scenarios are the same text: positions, defaults filled in.
  CHECK(nmpc::WriteScenarioYaml(by_name) == nmpc::WriteScenarioYaml(by_position));
  const nmpc::NmpcSpec& n = by_name.controller->As<nmpc::NmpcSpec>();
  CHECK(by_name.plant.x0.values(0) == 1.0);
  CHECK(by_name.plant.x0.values(1) == -0.5);
  CHECK(n.x_lower.values(0) == -INFINITY);  // unnamed bound: none
  CHECK(n.x_upper.values(1) == INFINITY);
  REQUIRE(n.Q.form == nmpc::MatrixSpec::Form::kDiagonal);
  CHECK(n.Q.values(1, 0) == 0.0);  // unnamed weight: 0
  CHECK(n.x_upper.by_name.empty());
  CHECK(nmpc::WriteScenarioYaml(by_name).find("theta") == std::string::npos);
}

TEST_CASE("a named entry is overridable with --set, and a named key reads back", "[scenario]") {
  const std::string text = Pendulum("[1.0, 0.0]", "  Q: 1\n  R: 0.1\n  x_upper: {theta: 3.2}\n");
  const nmpc::Scenario s = nmpc::LoadScenarioFromString(
      text, "p.yaml", {nmpc::ParseOverride("controller.x_upper.omega=7")});
  const Eigen::VectorXd& hi = s.controller->As<nmpc::NmpcSpec>().x_upper.values;
  REQUIRE(hi.size() == 2);
  CHECK(hi(0) == 3.2);
  CHECK(hi(1) == 7.0);
  const nmpc::Scenario again = nmpc::LoadScenarioFromString(nmpc::WriteScenarioYaml(s), "r.yaml");
  CHECK(nmpc::WriteScenarioYaml(again) == nmpc::WriteScenarioYaml(s));
  // An unknown name from --set is located at the command line.
  try {
    nmpc::LoadScenarioFromString(text, "p.yaml",
                                 {nmpc::ParseOverride("controller.x_upper.omga=7")});
    FAIL("accepted");
  } catch (const nmpc::ScenarioError& e) {
    REQUIRE(e.issues().size() == 1);
    CHECK(e.issues()[0].path == "controller.x_upper.omga");
    CHECK(e.issues()[0].line == 0);
    CHECK_THAT(e.issues()[0].message, Catch::Contains("did you mean 'omega'?"));
  }
}

TEST_CASE("trajopt goals, LQR equilibria and replay weights take names of an equations plant",
          "[scenario][expr]") {
  const std::string plant =
      "name: e\nplant:\n  type: equations\n  states: [p, v]\n  controls: [u]\n"
      "  equations: {p: v, v: u}\n  x0: {p: 0, v: 0}\n";
  const nmpc::Scenario t = nmpc::LoadScenarioFromString(
      plant +
          "trajopt:\n  tf: 1\n  Q: 0\n  R: {u: 0.1}\n  x_goal: {p: 1}\n  u_lower: {u: -2}\n"
          "  state_guess: {type: constant, value: {v: 0.5, p: 0.25}}\n"
          "replay:\n  lqr: {Q: {p: 10, v: 1}, R: 1}\n",
      "t.yaml");
  CHECK(t.trajopt->x_goal.values(0) == 1.0);
  CHECK(t.trajopt->x_goal.values(1) == 0.0);
  CHECK(t.trajopt->u_lower.values(0) == -2.0);
  CHECK(t.trajopt->state_guess.value.values(0) == 0.25);
  CHECK(t.trajopt->state_guess.value.values(1) == 0.5);
  CHECK(t.replay.lqr.Q.values(0, 0) == 10.0);
  const nmpc::Scenario l = nmpc::LoadScenarioFromString(
      plant +
          "controller:\n  type: lqr\n  x_eq: {p: 2}\n  Q: {p: 1, v: 1}\n  R: 1\n"
          "simulation: {t_end: 1}\n",
      "l.yaml");
  CHECK(l.controller->As<nmpc::LqrSpec>().x_eq.values(0) == 2.0);
  CHECK(l.controller->As<nmpc::LqrSpec>().x_eq.values(1) == 0.0);
  // An incomplete constant guess is refused: it has no default.
  CHECK_THROWS_WITH(
      nmpc::LoadScenarioFromString(
          plant + "trajopt:\n  tf: 1\n  Q: 1\n  R: 1\n"
                  "  state_guess: {type: constant, value: {v: 0.5}}\nreplay: {lqr: {Q: 1, R: 1}}\n",
          "g.yaml"),
      Catch::Contains("trajopt.state_guess.value: missing state 'p'"));
}
