// Disturbances on the simulated plant (simulation/disturbance.h): analytic
// cases of the double integrator, the exact timing of a step, the random
// signal's statistics and its determinism under simulation.seed, and the
// scenario keys end to end.
#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "nmpc_sim/controllers/constant_controller.h"
#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/models/plant_singularity.h"
#include "nmpc_sim/simulation/disturbance.h"
#include "nmpc_sim/simulation/random_stream.h"
#include "nmpc_sim/simulation/simulator.h"
#include "test_support.h"

using namespace nmpc;
namespace fs = std::filesystem;

namespace {
using nmpc_test::ReadText;
using nmpc_test::RunBinary;

// p' = v, v' = u: a disturbance a on v (or on u) gives v = a t, p = a t^2 / 2.
std::shared_ptr<const Plant> DoubleIntegrator() {
  EquationsSpec s;
  s.states = {"p", "v"};
  s.controls = {"u"};
  s.equations = {{"p", "v"}, {"v", "u"}};
  return std::make_shared<EquationsPlant>(s);
}

// A sampled controller that always applies zero.
class ZeroSampled final : public Controller {
 public:
  explicit ZeroSampled(double dt) : dt_(dt) {}
  const std::string& type_name() const override {
    static const std::string n = "zero";
    return n;
  }
  int num_controls() const override { return 1; }
  double sample_period() const override { return dt_; }
  void Reset() override {}
  void Compute(double, const Eigen::VectorXd&, Eigen::VectorXd* u) override {
    *u = Eigen::VectorXd::Zero(1);
  }

 private:
  double dt_;
};

Disturbance Make(Disturbance::Target target, int index, Disturbance::Kind kind) {
  Disturbance d;
  d.target = target;
  d.index = index;
  d.kind = kind;
  return d;
}

SimulationResult Run(const DisturbedPlant& plant, Controller& controller, double t_end) {
  SimulatorOptions o;
  o.t_end = t_end;
  o.plant_break_times = plant.BreakTimes();
  return Simulate(plant, controller, Eigen::VectorXd::Zero(2), o);
}

fs::path FreshDir(const std::string& name) {
  return nmpc_test::FreshDir("nmpc_sim_disturb_", name);
}

fs::path WriteScenario(const std::string& name, const std::string& text) {
  const fs::path p = FreshDir(name + "_yaml");
  fs::create_directories(p);
  std::ofstream(p / "scenario.yaml") << text;
  return p / "scenario.yaml";
}

// The double integrator as an equations plant under a sampled zero control.
std::string DoubleIntegratorScenario(const std::string& disturbances, int seed = 0) {
  return "name: di\n"
         "plant:\n"
         "  type: equations\n"
         "  states: [p, v]\n"
         "  controls: [u]\n"
         "  equations: {p: v, v: u}\n"
         "  x0: [0, 0]\n"
         "controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}\n" +
         disturbances + "simulation: {t_end: 1.0, seed: " + std::to_string(seed) + "}\n";
}

}  // namespace

TEST_CASE("disturbance: a constant acceleration on v integrates to a t^2 / 2", "[disturbance]") {
  const double a = 0.7;
  for (const auto target : {Disturbance::Target::kState, Disturbance::Target::kControl}) {
    Disturbance d =
        Make(target, target == Disturbance::Target::kState ? 1 : 0, Disturbance::Kind::kConstant);
    d.value = a;
    const DisturbedPlant plant(DoubleIntegrator(), {d});
    ConstantController zero(Eigen::VectorXd::Zero(1));
    const SimulationResult r = Run(plant, zero, 2.0);
    REQUIRE(r.ok);
    const Eigen::VectorXd& x = r.states.back();
    CHECK(x(1) == Approx(a * 2.0).margin(1e-12));
    CHECK(x(0) == Approx(a * 2.0 * 2.0 / 2).margin(1e-12));
  }
  // The wrapped plant itself is untouched: without the wrapper, nothing moves.
  ConstantController zero(Eigen::VectorXd::Zero(1));
  SimulatorOptions o;
  o.t_end = 2.0;
  const SimulationResult r = Simulate(*DoubleIntegrator(), zero, Eigen::VectorXd::Zero(2), o);
  CHECK(r.states.back().norm() == 0.0);
}

TEST_CASE("disturbance: a step lands exactly at its time, between controller samples",
          "[disturbance]") {
  // Step of 1.3 m/s^2 at t = 0.437 (not a sample time: dt = 0.1): v(1) =
  // 1.3 (1 - 0.437), p(1) = 1.3 (1 - 0.437)^2 / 2, exact for the integrator's
  // polynomials only if no step straddles the jump.
  const double value = 1.3, at = 0.437;
  Disturbance d = Make(Disturbance::Target::kState, 1, Disturbance::Kind::kStep);
  d.value = value;
  d.at = at;
  const DisturbedPlant plant(DoubleIntegrator(), {d});
  REQUIRE(plant.BreakTimes() == std::vector<double>{at});
  for (double dt : {0.1, 0.0}) {
    INFO("controller period " << dt);
    std::unique_ptr<Controller> c;
    if (dt > 0) c = std::make_unique<ZeroSampled>(dt);
    else c = std::make_unique<ConstantController>(Eigen::VectorXd::Zero(1));
    const SimulationResult r = Run(plant, *c, 1.0);
    REQUIRE(r.ok);
    CHECK(std::abs(r.states.back()(1) - value * (1 - at)) < 1e-13);
    CHECK(std::abs(r.states.back()(0) - value * (1 - at) * (1 - at) / 2) < 1e-13);
    // Every row before the step is untouched.
    for (size_t i = 0; i < r.times.size(); ++i)
      if (r.times[i] < at) CHECK(r.states[i].norm() == 0.0);
  }
  // Without the break the integrator straddles the jump: not exact.
  ZeroSampled c(0.1);
  SimulatorOptions o;
  o.t_end = 1.0;
  const SimulationResult r = Simulate(plant, c, Eigen::VectorXd::Zero(2), o);
  REQUIRE(r.ok);
  CHECK(std::abs(r.states.back()(0) - value * (1 - at) * (1 - at) / 2) > 1e-13);
}

TEST_CASE("disturbance: sinusoid values", "[disturbance]") {
  Disturbance d = Make(Disturbance::Target::kState, 0, Disturbance::Kind::kSinusoid);
  d.amplitude = 2.0;
  d.frequency = 0.5;
  d.phase = 0.25;
  for (double t : {0.0, 0.3, 1.7})
    CHECK(d.Value(t) == Approx(2.0 * std::sin(2 * M_PI * 0.5 * t + 0.25)).margin(1e-14));
}

TEST_CASE("disturbance: random is band-limited with the declared standard deviation",
          "[disturbance]") {
  Disturbance d = Make(Disturbance::Target::kState, 0, Disturbance::Kind::kRandom);
  d.std = 0.8;
  d.bandwidth = 2.0;
  RandomStream stream(7, "disturbances[0]");
  d.MakeRandomComponents(&stream);
  REQUIRE(d.frequencies.size() == static_cast<size_t>(kRandomDisturbanceComponents));
  for (double f : d.frequencies) {
    CHECK(f > 0);
    CHECK(f <= d.bandwidth);
  }
  // Time average over 1000 s (2000 periods of the bandwidth), 20 samples per period.
  double sum = 0, sum2 = 0;
  const int n = 40000;
  for (int i = 0; i < n; ++i) {
    const double v = d.Value(i * 0.025);
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n, std = std::sqrt(sum2 / n - mean * mean);
  CHECK(std::abs(mean) < 0.05 * d.std);
  CHECK(std::abs(std - d.std) < 0.05 * d.std);
  // A deterministic function of t: the same stream gives the same signal, another one another.
  Disturbance same = d, other = d;
  RandomStream again(7, "disturbances[0]"), seed8(8, "disturbances[0]");
  same.MakeRandomComponents(&again);
  other.MakeRandomComponents(&seed8);
  CHECK(same.Value(0.123) == d.Value(0.123));
  CHECK(other.Value(0.123) != d.Value(0.123));
}

TEST_CASE("disturbance: the wrapper keeps the plant's singular set", "[disturbance]") {
  const std::shared_ptr<const Plant> quad = MakePlant("quadcopter", {});
  const DisturbedPlant plant(quad, {});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
  x(4) = 0.3;  // pitch
  CHECK(SingularityMargin(plant, x) == SingularityMargin(*quad, x));
  CHECK(SingularityMargin(plant, x) != 1.0);
  CHECK(SingularityDescription(plant) == SingularityDescription(*quad));
}

TEST_CASE("disturbance: scenario keys: dist_ columns, summary, seeded determinism",
          "[disturbance][e2e]") {
  const std::string random =
      "disturbances:\n"
      "  - {on: v, kind: random, std: 0.5, bandwidth: 3}\n"
      "  - {on: u, kind: step, value: 0.2, at: 0.45}\n";
  const fs::path s1 = WriteScenario("seed1", DoubleIntegratorScenario(random, 1));
  const fs::path s1b = WriteScenario("seed1b", DoubleIntegratorScenario(random, 1));
  const fs::path s2 = WriteScenario("seed2", DoubleIntegratorScenario(random, 2));
  const fs::path o1 = FreshDir("o1"), o1b = FreshDir("o1b"), o2 = FreshDir("o2");
  REQUIRE(RunBinary("run " + s1.string() + " -o " + o1.string()) == 0);
  REQUIRE(RunBinary("run " + s1b.string() + " -o " + o1b.string()) == 0);
  REQUIRE(RunBinary("run " + s2.string() + " -o " + o2.string()) == 0);
  const std::string t1 = ReadText(o1 / "trajectory.csv"), t1b = ReadText(o1b / "trajectory.csv"),
                    t2 = ReadText(o2 / "trajectory.csv");
  CHECK(t1 == t1b);
  CHECK(t1 != t2);
  CHECK(t1.substr(0, t1.find('\n')) == "t,p,v,u,dist_v,dist_u");
  const nlohmann::json summary = nlohmann::json::parse(ReadText(o1 / "summary.json"));
  REQUIRE(summary["disturbances"].size() == 2);
  CHECK(summary["disturbances"][0]["on"] == "v");
  CHECK(summary["disturbances"][0]["kind"] == "random");
  CHECK(summary["disturbances"][1]["target"] == "control");
  // The resolved scenario keeps the disturbances and reruns byte-identically.
  const fs::path rerun = FreshDir("rerun");
  REQUIRE(RunBinary("run " + (o1 / "scenario.resolved.yaml").string() + " -o " + rerun.string()) ==
          0);
  CHECK(ReadText(rerun / "trajectory.csv") == t1);
  // Without disturbances there are no dist_ columns and no summary entry.
  const fs::path none = WriteScenario("none", DoubleIntegratorScenario(""));
  const fs::path on = FreshDir("none_out");
  REQUIRE(RunBinary("run " + none.string() + " -o " + on.string()) == 0);
  CHECK(ReadText(on / "trajectory.csv").find("dist_") == std::string::npos);
  CHECK_FALSE(nlohmann::json::parse(ReadText(on / "summary.json")).contains("disturbances"));
}

TEST_CASE(
    "disturbance: a scenario's constant disturbance by state index matches the analytic drift",
    "[disturbance][e2e]") {
  // Constant control zero, 0.5 m/s^2 on state 1 (v): p(1) = 0.25, v(1) = 0.5.
  const fs::path s =
      WriteScenario("index",
                    "name: di\nplant:\n  type: equations\n  states: [p, v]\n  controls: [u]\n"
                    "  equations: {p: v, v: u}\n  x0: [0, 0]\ncontroller: {type: constant, u: 0}\n"
                    "disturbances:\n  - {on: 1, kind: constant, value: 0.5}\n"
                    "simulation: {t_end: 1.0}\n");
  const fs::path out = FreshDir("index_out");
  REQUIRE(RunBinary("run " + s.string() + " -o " + out.string()) == 0);
  const nlohmann::json summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  CHECK(summary["final_state"]["p"].get<double>() == Approx(0.25).margin(1e-12));
  CHECK(summary["final_state"]["v"].get<double>() == Approx(0.5).margin(1e-12));
}

TEST_CASE(
    "study: the lemniscate with the controller's mass 10 % off and a wind gust tracks worse "
    "than the ideal loop, every solve converged",
    "[disturbance][e2e][nmpc]") {
  const fs::path scenarios = fs::path(NMPC_SIM_SOURCE_DIR) / "scenarios";
  for (const std::string method : {"dt", "hs"}) {
    INFO(method);
    const fs::path ideal = FreshDir("ideal_" + method), study = FreshDir("mismatch_" + method);
    REQUIRE(RunBinary("run " + (scenarios / ("quad_lemniscate_" + method + ".yaml")).string() +
                      " -o " + ideal.string()) == 0);
    REQUIRE(RunBinary("run " +
                      (scenarios / ("quad_lemniscate_mismatch_" + method + ".yaml")).string() +
                      " -o " + study.string()) == 0);
    const auto a = nlohmann::json::parse(ReadText(ideal / "summary.json"));
    const auto b = nlohmann::json::parse(ReadText(study / "summary.json"));
    // Plant and belief, both recorded.
    CHECK(b["plant_params"]["m"] == 2.0);
    CHECK(b["controller_model"]["params"]["m"] == 2.2);
    CHECK(b["disturbances"].size() == 2);
    // Every solve converged, nothing degraded.
    CHECK(b["status"] == "ok");
    CHECK(b["solves"]["count"] == 26);
    CHECK(b["solves"]["failures"] == 0);
    CHECK(b["degradation"]["failed_solves"] == 0);
    CHECK(b["degradation"]["fallbacks"] == 0);
    CHECK(b["degradation"]["iterates_used"] == 0);
    CHECK(b["degradation"]["state_bound_violation_rows"] == 0);
    // The mismatch and the gust cost tracking accuracy.
    const double ideal_rmse = a["tracking_rmse"]["position"].get<double>();
    const double study_rmse = b["tracking_rmse"]["position"].get<double>();
    INFO("position RMSE: ideal " << ideal_rmse << " m, mismatch + gust " << study_rmse << " m");
    CHECK(study_rmse > 2 * ideal_rmse);
    CHECK(study_rmse < 0.5);
    // The gust is in the trajectory: zero on dx before 1.05 s, 0.5 m/s^2 after.
    const std::string csv = ReadText(study / "trajectory.csv");
    const std::string header = csv.substr(0, csv.find('\n'));
    CHECK(header.size() > 16);
    CHECK(header.substr(header.size() - 16) == ",dist_dx,dist_dy");
  }
}

TEST_CASE(
    "disturbance: the controller's model never sees it: the first plan is the undisturbed one",
    "[disturbance][e2e][nmpc]") {
  // The first solve sees only x0 and the model: its plan is byte-identical
  // with and without a disturbance on the plant; the plans after it differ
  // (the plant drifted from what the model predicted).
  const std::string scenario =
      (fs::path(NMPC_SIM_SOURCE_DIR) / "scenarios/pendulum_nmpc_dt.yaml").string();
  const fs::path plain = FreshDir("plans_plain"), pushed = FreshDir("plans_pushed");
  REQUIRE(RunBinary("run " + scenario + " -o " + plain.string() + " --set output.plans=true") == 0);
  REQUIRE(RunBinary("run " + scenario + " -o " + pushed.string() +
                    " --set output.plans=true --set 'disturbances=[{on: omega, kind: constant, "
                    "value: 0.5}]'") == 0);
  std::istringstream a(ReadText(plain / "plans.csv")), b(ReadText(pushed / "plans.csv"));
  int first = 0, later_differ = 0;
  for (std::string la, lb; std::getline(a, la) && std::getline(b, lb);) {
    if (la.rfind("t_solve", 0) == 0) continue;
    if (la.rfind("0,", 0) == 0) {
      CHECK(la == lb);
      ++first;
    } else if (la != lb) {
      ++later_differ;
    }
  }
  CHECK(first == 6);  // N + 1 knots of the first plan
  CHECK(later_differ > 0);
}
