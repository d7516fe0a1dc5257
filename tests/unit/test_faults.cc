// Runtime faults: every one ends the run with complete, valid files
// (trajectory.csv parses, summary.json parses and says status, message and
// failure_time), exit code 1 for a run that failed and 0 for one whose solver
// failures were recovered by the fallback -- never a crash, a hang or a
// partial file. Also the output-safety rules of `-o` and `--force`.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "nmpc_sim/io/result_writers.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/simulation/simulator.h"
#include "test_support.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
using nmpc_test::ReadText;

const fs::path kSource = NMPC_SIM_SOURCE_DIR;

using Outcome = nmpc_test::CliOutcome;

// Occurrences of `what` in `text`.
int CountOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// `prefix` goes before the binary (e.g. "timeout 60 ").
Outcome Run(const std::string& args, const std::string& prefix = "") {
  return nmpc_test::RunBinaryCaptured(args, prefix);
}

fs::path FreshDir(const std::string& name) { return nmpc_test::FreshDir("nmpc_sim_faults_", name); }

fs::path WriteScenario(const std::string& name, const std::string& yaml) {
  const fs::path dir =
      fs::temp_directory_path() / ("nmpc_sim_faults_scenarios_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << yaml;
  return p;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

// Parses a CSV strictly: every row has the header's width and every cell is
// a number (nan and inf included).
Table ParseCsvStrict(const std::string& text) {
  Table t;
  std::stringstream in(text);
  std::string line;
  REQUIRE(std::getline(in, line));
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) t.header.push_back(cell);
  REQUIRE(!t.header.empty());
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> row;
    for (std::string cell; std::getline(ss, cell, ',');) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      INFO("cell '" << cell << "' of line '" << line << "'");
      REQUIRE(!cell.empty());
      REQUIRE(*end == '\0');
      row.push_back(v);
    }
    REQUIRE(row.size() == t.header.size());
    t.rows.push_back(row);
  }
  REQUIRE(text.back() == '\n');  // the last line is complete
  return t;
}

// Checks the files of a finished run in `out` and returns summary.json.
json CheckCompleteRun(const fs::path& out) {
  for (const char* f : {"trajectory.csv", "summary.json", "scenario.resolved.yaml"}) {
    INFO(f);
    REQUIRE(fs::exists(out / f));
  }
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    CHECK(e.path().filename().string().find(out.filename().string() + ".staging") ==
          std::string::npos);
  const json summary = json::parse(ReadText(out / "summary.json"));
  const Table trajectory = ParseCsvStrict(ReadText(out / "trajectory.csv"));
  CHECK(trajectory.header.front() == "t");
  CHECK(summary["rows"].get<size_t>() == trajectory.rows.size());
  if (!trajectory.rows.empty())
    CHECK(trajectory.rows.back()[0] == Approx(summary["t_reached"].get<double>()));
  for (size_t i = 1; i < trajectory.rows.size(); ++i)
    CHECK(trajectory.rows[i][0] > trajectory.rows[i - 1][0]);
  if (fs::exists(out / "solves.csv")) {
    const std::string solves = ReadText(out / "solves.csv");
    CHECK(solves.back() == '\n');
    CHECK(static_cast<int>(std::count(solves.begin(), solves.end(), '\n')) - 1 ==
          summary["solves"]["count"].get<int>());
  }
  return summary;
}

// A failed run: exit 1, complete files, a summary that says why and when.
json CheckFailedRun(const Outcome& o, const fs::path& out, const std::string& fragment) {
  INFO(o.output);
  REQUIRE(o.exit_code == 1);
  const json summary = CheckCompleteRun(out);
  CHECK(summary["status"] == "failed");
  REQUIRE(summary["message"].is_string());
  CHECK_THAT(summary["message"].get<std::string>(), Catch::Contains(fragment));
  REQUIRE(summary["failure_time"].is_number());
  CHECK(summary["t_reached"].get<double>() <= summary["failure_time"].get<double>() + 1e-12);
  CHECK_THAT(o.output, Catch::Contains("FAILED"));
  return summary;
}

std::string Scenario(const std::string& name) {
  return (kSource / "scenarios" / (name + ".yaml")).string();
}

// A sampled controller whose output turns non-finite at t >= t_bad.
class BadOutputController final : public nmpc::Controller {
 public:
  BadOutputController(int nu, double t_bad, double bad, double dt)
      : nu_(nu), t_bad_(t_bad), bad_(bad), dt_(dt) {}
  const std::string& type_name() const override {
    static const std::string n = "bad_output";
    return n;
  }
  int num_controls() const override { return nu_; }
  double sample_period() const override { return dt_; }
  void Compute(double t, const Eigen::VectorXd&, Eigen::VectorXd* u) override {
    *u = Eigen::VectorXd::Zero(nu_);
    if (t >= t_bad_ - 1e-12) (*u)(nu_ - 1) = bad_;
    if (sleep_s_ > 0) std::this_thread::sleep_for(std::chrono::duration<double>(sleep_s_));
  }
  double sleep_s_ = 0.0;

 private:
  int nu_;
  double t_bad_, bad_, dt_;
};

// xdot = x^2: finite-time blow-up at t = 1/x0 (the step size must collapse).
class BlowUpPlant final : public nmpc::Plant {
 public:
  const std::string& type_name() const override {
    static const std::string n = "blow_up";
    return n;
  }
  int num_states() const override { return 1; }
  int num_controls() const override { return 1; }
  const std::vector<std::string>& state_names() const override {
    static const std::vector<std::string> n = {"x"};
    return n;
  }
  const std::vector<std::string>& control_names() const override {
    static const std::vector<std::string> n = {"u"};
    return n;
  }
  const std::vector<std::string>& state_units() const override {
    static const std::vector<std::string> n = {"1"};
    return n;
  }
  const std::vector<std::string>& control_units() const override { return state_units(); }
  std::vector<nmpc::ParameterInfo> parameters() const override { return {}; }

 protected:  // (no workspace of its own: the default, empty one)
  void DoDynamics(nmpc::PlantWorkspace&, const Eigen::VectorXd& x, const Eigen::VectorXd&, double,
                  Eigen::VectorXd* xdot) const override {
    *xdot = x.array().square().matrix();
  }
  void DoLinearize(nmpc::PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                   double t, Eigen::VectorXd* f, Eigen::MatrixXd* fx,
                   Eigen::MatrixXd* fu) const override {
    DoDynamics(ws, x, u, t, f);
    *fx = 2.0 * x;
    *fu = Eigen::MatrixXd::Zero(1, 1);
  }
  void DoWeightedHessian(nmpc::PlantWorkspace& ws, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                         Eigen::VectorXd* f, Eigen::MatrixXd* jacobian,
                         Eigen::MatrixXd* hessian) const override {
    DoDynamics(ws, x, u, t, f);
    jacobian->setZero(1, 2);
    (*jacobian)(0, 0) = 2.0 * x(0);
    hessian->setZero(2, 2);
    (*hessian)(0, 0) = 2.0 * mu(0);
  }
};

void CheckLibraryFailure(const nmpc::SimulationResult& r, const nmpc::Plant& plant,
                         const std::string& fragment, double t_lo, double t_hi) {
  INFO(r.message);
  CHECK(!r.ok);
  CHECK_THAT(r.message, Catch::Contains(fragment));
  CHECK(r.failure_time >= t_lo);
  CHECK(r.failure_time <= t_hi);
  REQUIRE(r.times.size() == r.states.size());
  REQUIRE(r.times.size() == r.controls.size());
  for (size_t i = 0; i < r.times.size(); ++i) {
    CHECK(r.states[i].allFinite());
    CHECK(r.controls[i].allFinite());
    CHECK(r.times[i] <= r.failure_time);
  }
  const Table t = ParseCsvStrict(nmpc::TrajectoryCsv(plant, nullptr, r));
  CHECK(t.rows.size() == r.times.size());
}

}  // namespace

// ------------------------------------------------------------------ library

TEST_CASE("faults: NaN and Inf in a sampled controller's output end the run at that sample",
          "[faults]") {
  auto plant = nmpc::MakePlant("pendulum");
  nmpc::SimulatorOptions o;
  o.t_end = 1.0;
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    INFO("bad value " << bad);
    BadOutputController c(plant->num_controls(), 0.5, bad, 0.1);
    const auto r = nmpc::Simulate(*plant, c, Eigen::VectorXd::Zero(plant->num_states()), o);
    CheckLibraryFailure(r, *plant, "non-finite control", 0.5 - 1e-9, 0.5 + 1e-9);
    CHECK(r.times.back() == Approx(0.4));  // rows up to the last good sample
  }
}

TEST_CASE("faults: a continuous controller's Inf output ends the run", "[faults]") {
  auto plant = nmpc::MakePlant("pendulum");
  nmpc::SimulatorOptions o;
  o.t_end = 1.0;
  o.output_dt = 0.05;
  BadOutputController c(plant->num_controls(), 0.3, std::numeric_limits<double>::infinity(), 0.0);
  const auto r = nmpc::Simulate(*plant, c, Eigen::VectorXd::Zero(plant->num_states()), o);
  CheckLibraryFailure(r, *plant, "non-finite control", 0.25, 0.3 + 1e-9);
}

TEST_CASE("faults: the integrator's step size collapsing is a fault, not a hang", "[faults]") {
  BlowUpPlant plant;
  BadOutputController c(1, 1e9, 0.0, 0.1);  // a zero control, never bad
  nmpc::SimulatorOptions o;
  o.t_end = 2.0;
  const auto start = std::chrono::steady_clock::now();
  const auto r =
      nmpc::Simulate(plant, c, Eigen::VectorXd::Constant(1, 1.0), o);  // blows up at t = 1
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(r.message);
  CHECK(!r.ok);
  CHECK((r.message.find("step size collapsed") != std::string::npos ||
         r.message.find("non-finite") != std::string::npos));
  CHECK(r.failure_time > 0.99);
  CHECK(r.failure_time < 1.001);  // the exact blow-up time, within the integration error
  CHECK(wall < 30.0);
  CHECK(ParseCsvStrict(nmpc::TrajectoryCsv(plant, nullptr, r)).rows.size() == r.times.size());
}

TEST_CASE("faults: the wall-time budget stops a slow run between rows", "[faults]") {
  auto plant = nmpc::MakePlant("pendulum");
  BadOutputController c(plant->num_controls(), 1e9, 0.0, 0.1);
  c.sleep_s_ = 0.02;
  nmpc::SimulatorOptions o;
  o.t_end = 100.0;  // 1001 samples of 20 ms: 20 s without the budget
  o.wall_time_budget_s = 0.1;
  const auto r = nmpc::Simulate(*plant, c, Eigen::VectorXd::Zero(plant->num_states()), o);
  CheckLibraryFailure(r, *plant, "wall-time budget", 0.0, 100.0);
  CHECK(r.wall_s < 5.0);
  CHECK(r.times.back() == r.failure_time);  // the last row is complete
}

// ------------------------------------------------------------------ binary

TEST_CASE(
    "faults: Ipopt time-out on every solve is recorded, counted and reported degraded (exit 3)",
    "[faults][nmpc]") {
  const fs::path out = FreshDir("cpu_time");
  const Outcome o = Run("run " + Scenario("quad_lemniscate_hs") + " -o " + out.string() +
                        " --set controller.ipopt.max_cpu_time=1e-9");
  INFO(o.output);
  REQUIRE(o.exit_code == 3);
  const json s = CheckCompleteRun(out);
  CHECK(s["status"] == "degraded");
  CHECK(s["degradation"]["failed_solves"] == 26);
  CHECK(s["degradation"]["first_failed_solve_t"] == 0.0);
  CHECK(s["degradation"]["fallbacks"] == 26);
  CHECK_THAT(o.output, Catch::Contains("DEGRADED"));
  CHECK_THAT(o.output, Catch::Contains("26 of 26 solves failed (first at t = 0 s)"));
  CHECK(s["t_reached"] == 2.5);
  CHECK(s["solves"]["count"] == 26);
  CHECK(s["solves"]["failures"] == 26);
  CHECK(s["solves"]["fallbacks"] == 26);
  const std::string solves = ReadText(out / "solves.csv");
  CHECK_THAT(solves, Catch::Contains("Maximum_CpuTime_Exceeded"));
  CHECK_THAT(o.output, Catch::Contains("26 failed"));
}

TEST_CASE(
    "faults: max_iter 1 in a closed loop: every failure recorded, the run completes degraded (exit "
    "3)",
    "[faults][nmpc]") {
  for (const char* method : {"quad_lemniscate_hs", "quad_lemniscate_dt", "pendulum_nmpc_ds"}) {
    INFO(method);
    const fs::path out = FreshDir(std::string("max_iter_") + method);
    const Outcome o = Run("run " + Scenario(method) + " -o " + out.string() +
                          " --set controller.ipopt.max_iter=1");
    INFO(o.output);
    REQUIRE(o.exit_code == 3);
    const json s = CheckCompleteRun(out);
    CHECK(s["status"] == "degraded");
    CHECK(s["degradation"]["failed_solves"] == s["solves"]["failures"]);
    CHECK(s["t_reached"] == s["t_end"]);
    CHECK(s["solves"]["failures"].get<int>() >= 1);
    CHECK(s["solves"]["failures"] == s["solves"]["fallbacks"]);
    CHECK_THAT(ReadText(out / "solves.csv"), Catch::Contains("Maximum_Iterations_Exceeded"));
  }
}

TEST_CASE("faults: --allow-degraded exits 0 on a degraded run but still reports it",
          "[faults][nmpc]") {
  const fs::path out = FreshDir("allow_degraded");
  const Outcome o = Run("run " + Scenario("pendulum_nmpc_ds") + " -o " + out.string() +
                        " --set controller.ipopt.max_iter=1 --allow-degraded");
  INFO(o.output);
  REQUIRE(o.exit_code == 0);
  const json s = CheckCompleteRun(out);
  CHECK(s["status"] == "degraded");
  CHECK_THAT(o.output, Catch::Contains("DEGRADED"));
}

TEST_CASE("faults: a plant that leaves the scenario's state bounds makes the run degraded",
          "[faults][nmpc]") {
  // The pendulum NMPC bounds the angle; a free swing from 3 rad under u = 0 is
  // not possible with NMPC, so tighten the bounds below the initial state's
  // swing instead: the run starts inside and the closed loop leaves them.
  const fs::path out = FreshDir("bounds_left");
  const Outcome o = Run("run " + Scenario("pendulum_nmpc_dt") + " -o " + out.string() +
                        " --set 'plant.x0=[0, 6]' --set 'controller.x_lower=[-0.5, -20]'" +
                        " --set 'controller.x_upper=[0.5, 20]'");
  INFO(o.output);
  REQUIRE(o.exit_code == 3);
  const json s = CheckCompleteRun(out);
  CHECK(s["status"] == "degraded");
  CHECK(s["degradation"]["state_bound_violation_rows"].get<int>() > 0);
  CHECK(s["degradation"]["first_violated_state"].is_string());
  CHECK_THAT(o.output, Catch::Contains("state bounds left"));
}

TEST_CASE("faults: the run's wall-time budget ends an NMPC run with exit 1 and complete files",
          "[faults][nmpc]") {
  const fs::path out = FreshDir("wall_budget");
  const Outcome o = Run("run " + Scenario("quad_lemniscate_hs") + " -o " + out.string() +
                        " --set simulation.t_end=60 --set simulation.wall_time_budget=0.2");
  const json s = CheckFailedRun(o, out, "wall-time budget of 0.2 s exceeded");
  CHECK(s["failure_time"].get<double>() < 60.0);
  CHECK(s["solves"]["count"] == s["samples"]);
}

TEST_CASE("faults: a quadcopter pitched through theta = pi/2 is a singular configuration (exit 1)",
          "[faults]") {
  // Equal rotor speeds leave the pitch rate constant: theta(t) = 1.5 + t
  // reaches pi/2 at t = 0.0708.
  for (const char* x0 :
       {"[0, 0, 0, 0, 1.5, 0, 0, 0, 0, 0, 1, 0]", "[1, 2, 3, 0, 1.5, 0.7, 0.1, 0, 0, 0, 1, 0]"}) {
    INFO(x0);
    const fs::path out = FreshDir("quad_pitch");
    const fs::path scenario = WriteScenario(
        "quad_pitch", std::string("name: quad_pitch\n") + "plant: {type: quadcopter, x0: " + x0 +
                          "}\n"
                          "controller: {type: constant, u: 4.905}\n"
                          "simulation: {t_end: 2}\n");
    const json s =
        CheckFailedRun(Run("run " + scenario.string() + " -o " + out.string()), out, "pitch theta");
    CHECK_THAT(s["message"].get<std::string>(), Catch::Contains("singular configuration"));
    CHECK(s["failure_time"].get<double>() > 0.07);
    CHECK(s["failure_time"].get<double>() < 0.1);
  }
  const fs::path out = FreshDir("quad_pitch_x0");
  const fs::path scenario = WriteScenario(
      "quad_pitch_x0",
      "name: quad_pitch_x0\n"
      "plant: {type: quadcopter, x0: [0, 0, 0, 0, 1.5707963267948966, 0, 0, 0, 0, 0, 0, 0]}\n"
      "controller: {type: constant, u: 4.905}\n"
      "simulation: {t_end: 1}\n");
  const json s =
      CheckFailedRun(Run("run " + scenario.string() + " -o " + out.string()), out, "pitch theta");
  CHECK(s["failure_time"] == 0.0);
}

TEST_CASE("faults: flatness thrust -> 0 (a hover reference with g = 0) ends the run (exit 1)",
          "[faults]") {
  for (const char* x0 : {"[0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0]", "reference"}) {
    INFO(x0);
    const fs::path out = FreshDir("flat_thrust");
    const fs::path scenario = WriteScenario(
        "flat_thrust",
        std::string("name: flat_thrust\n") + "plant: {type: quadcopter, params: {g: 0}, x0: " + x0 +
            "}\n"
            "reference: {type: flatness, trajectory: {type: hover, point: [0, 0, 1, 0]}}\n"
            "controller: {type: open_loop}\n"
            "simulation: {t_end: 1}\n");
    const json s = CheckFailedRun(Run("run " + scenario.string() + " -o " + out.string()), out,
                                  "flatness map singular");
    CHECK(s["failure_time"] == 0.0);
  }
  // The NMPC along the same reference: the failure is reported, not thrown.
  const fs::path out = FreshDir("flat_thrust_nmpc");
  const Outcome o = Run("run " + Scenario("quad_lemniscate_dt") + " -o " + out.string() +
                        " --set plant.params.g=0 --set 'plant.x0=[0,0,0,0,0,0,0,0,0,0,0,0]'" +
                        " --set 'reference.trajectory={type: hover, point: [0, 0, 1, 0]}'");
  CheckFailedRun(o, out, "flatness map singular");
}

TEST_CASE("faults: the acrobot with a singular mass matrix ends the run (exit 1)", "[faults]") {
  // Positive but physically inconsistent inertias (I2 < m2 lc2^2):
  // det M = I2 (I1 + m2 l1^2) - (m2 l1 lc2 cos q2)^2 = 0.0101 - cos^2 q2 with
  // I1 = I2 = 0.01, m2 = l1 = lc2 = 1, zero at q2 = acos(sqrt(0.0101)).
  const fs::path out = FreshDir("acrobot_singular");
  const fs::path scenario = WriteScenario("acrobot_singular",
                                          "name: acrobot_singular\n"
                                          "plant: {type: acrobot, params: {I1: 0.01, I2: 0.01, "
                                          "lc2: 1}, x0: [0.1, 1.4701276241320298, 0, 0]}\n"
                                          "controller: {type: constant, u: 0}\n"
                                          "simulation: {t_end: 2}\n");
  const json s =
      CheckFailedRun(Run("run " + scenario.string() + " -o " + out.string()), out, "mass matrix");
  CHECK(s["failure_time"] == 0.0);
  // The same plant from q2 = pi/2 (det M = 0.0101 > 0) swings into the singular set mid-run.
  const fs::path out2 = FreshDir("acrobot_singular_mid");
  const fs::path scenario2 = WriteScenario("acrobot_singular_mid",
                                           "name: acrobot_singular_mid\n"
                                           "plant: {type: acrobot, params: {I1: 0.01, I2: 0.01, "
                                           "lc2: 1}, x0: [0.1, 1.5707963267948966, 0, 0]}\n"
                                           "controller: {type: constant, u: 0}\n"
                                           "simulation: {t_end: 2}\n");
  const json s2 =
      CheckFailedRun(Run("run " + scenario2.string() + " -o " + out2.string()), out2, "");
  CHECK(s2["failure_time"].get<double>() > 0.0);
  CHECK(s2["failure_time"].get<double>() < 2.0);
}

// ------------------------------------------------------------ output safety

TEST_CASE("output safety: '-o -', '.', '..' and '/' are refused clearly with nothing written",
          "[faults][output]") {
  const std::string scenario = Scenario("acrobot_free_swing");
  for (const char* target : {"-", ".", "..", "/", "results/.."}) {
    INFO(target);
    const Outcome o = Run("run " + scenario + " -o " + target + " --force");
    INFO(o.output);
    CHECK(o.exit_code == 2);
    CHECK_THAT(o.output, Catch::Contains("is not allowed"));
  }
}

TEST_CASE("output safety: --force replaces a results folder as a whole, and only a results folder",
          "[faults][output]") {
  const std::string scenario = Scenario("acrobot_free_swing");
  const fs::path parent = FreshDir("force_parent");
  const fs::path out = parent / "out";
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "not a result\n";
  // Not a results folder: refused even with --force, and left untouched.
  Outcome o = Run("run " + scenario + " -o " + out.string() + " --force");
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("not a previous results folder"));
  CHECK(ReadText(out / "notes.txt") == "not a result\n");
  fs::remove(out / "notes.txt");
  // Into the (now empty) folder.
  REQUIRE(Run("run " + scenario + " -o " + out.string()).exit_code == 0);
  std::ofstream(out / "stale.csv") << "left over\n";
  // Without --force: refused, untouched.
  o = Run("run " + scenario + " -o " + out.string());
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("--force"));
  CHECK(fs::exists(out / "stale.csv"));
  // With --force: replaced as a whole (the stale file is gone), nothing else
  // is left in the parent (no staging or old folders).
  REQUIRE(Run("run " + scenario + " -o " + out.string() + " --force").exit_code == 0);
  CHECK(!fs::exists(out / "stale.csv"));
  CheckCompleteRun(out);
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(parent))
    entries.push_back(e.path().filename().string());
  CHECK(entries == std::vector<std::string>{"out"});
  // Every file a run writes is inside the chosen folder.
  for (const auto& e : fs::recursive_directory_iterator(parent))
    if (e.path() != out) CHECK(e.path().parent_path() == out);
}

TEST_CASE("output safety: --force never replaces a folder holding the working directory",
          "[faults][output]") {
  const fs::path parent = FreshDir("force_cwd");
  const fs::path out = parent / "res";
  REQUIRE(Run("run " + Scenario("acrobot_free_swing") + " -o " + out.string()).exit_code == 0);
  fs::create_directories(out / "sub");
  const std::string cmd = "cd " + (out / "sub").string() + " && " + NMPC_SIM_BINARY + " run " +
                          Scenario("acrobot_free_swing") + " -o " + out.string() +
                          " --force > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  CHECK(WEXITSTATUS(status) == 2);
  CHECK(fs::exists(out / "sub"));
  CHECK(fs::exists(out / "summary.json"));
}

TEST_CASE("output safety: a failed run writes its files atomically too", "[faults][output]") {
  const fs::path parent = FreshDir("failed_atomic");
  const fs::path out = parent / "out";
  const fs::path scenario = WriteScenario("failed_atomic",
                                          "name: failed_atomic\n"
                                          "plant: {type: acrobot, params: {I1: 0.01, I2: 0.01, "
                                          "lc2: 1}, x0: [0.1, 1.4701276241320298, 0, 0]}\n"
                                          "controller: {type: constant, u: 0}\n"
                                          "simulation: {t_end: 2}\n");
  CheckFailedRun(Run("run " + scenario.string() + " -o " + out.string()), out, "mass matrix");
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(parent))
    entries.push_back(e.path().filename().string());
  CHECK(entries == std::vector<std::string>{"out"});
}

TEST_CASE("faults: run progress counts solves and failures and ends with ETA 0", "[faults][nmpc]") {
  const fs::path out =
      fs::temp_directory_path() / ("nmpc_sim_progress_test_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const nmpc::Scenario scenario = nmpc::LoadScenario(
      (fs::path(NMPC_SIM_SOURCE_DIR) / "scenarios/pendulum_nmpc_dt.yaml").string(),
      {nmpc::ParseOverride("controller.ipopt.max_iter=1")});
  nmpc::RunOptions options;
  options.output_dir = out.string();
  std::vector<nmpc::RunProgress> seen;
  options.progress = [&](const nmpc::RunProgress& p) { seen.push_back(p); };
  const nmpc::RunReport report = nmpc::RunScenario(scenario, options);
  REQUIRE(report.ok);
  REQUIRE(!seen.empty());
  const nmpc::RunProgress& last = seen.back();
  CHECK(last.t == Approx(scenario.simulation.t_end));
  CHECK(last.eta_s() == 0.0);
  // The counts match solves.csv: every solve fails at max_iter 1.
  std::ifstream csv(out / "solves.csv");
  int rows = -1;  // header
  for (std::string line; std::getline(csv, line);) ++rows;
  CHECK(last.solves == rows);
  CHECK(last.failures == rows);
  CHECK(rows >= 2);
  for (std::size_t i = 1; i < seen.size(); ++i) {
    CHECK(seen[i].t >= seen[i - 1].t);
    CHECK(seen[i].solves >= seen[i - 1].solves);
  }
  fs::remove_all(out);
}

TEST_CASE("faults: non-finite dynamics never reach the linear solver: the run ends, recorded",
          "[faults][nmpc][nonfinite]") {
  // Each of these once drove MUMPS into an endless loop or a segfault. Every
  // Ipopt evaluation callback now reports a non-finite value to Ipopt, so the
  // solves fail (recorded) and the run ends with complete files; `timeout`
  // turns a hang into exit 124 and a crash shows as a signal (-1 or > 128).
  // (A dt = 100 case takes about 9 s in Release: the bound leaves room for
  // the sanitizer build, several times slower.)
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"quad_lemniscate_hs", "controller.dt=100"},
      {"quad_lemniscate_dt", "controller.dt=100"},
      {"quad_lemniscate_ds", "controller.dt=100"},
      {"quad_lemniscate_dt", "plant.params.m=1e-300"},
      {"pendulum_nmpc_dt", "plant.params.L=1e-300"},
  };
  for (const auto& [scenario, set] : cases) {
    INFO(scenario << " --set " << set);
    const fs::path out = FreshDir("nonfinite_" + scenario);
    const Outcome o = Run("run " + Scenario(scenario) + " -o " + out.string() + " --set " + set +
                              " --set simulation.t_end=0.5",
                          "timeout 300 ");
    INFO(o.output);
    CHECK(o.exit_code != 124);
    // 0 or 1 (or a "completed, degraded" code), never 2 (input) or a signal.
    REQUIRE(o.exit_code >= 0);
    REQUIRE(o.exit_code != 2);
    REQUIRE(o.exit_code < 100);
    const json s = CheckCompleteRun(out);
    CHECK(s["solves"]["count"].get<int>() >= 1);
    CHECK(s["solves"]["failures"].get<int>() >= 1);
  }
}

TEST_CASE("faults: max_cpu_time is per solve: a limit above every solve's time fails none",
          "[faults][nmpc][limits]") {
  // Ipopt's own max_cpu_time counts from the first solve of the reused
  // application, so once the run's total passed the limit every later solve
  // failed. The limit here is 5 times the longest solve of an unlimited run
  // of the same scenario (so it holds on any machine and in the sanitizer
  // build), far below the 101 solves' total: an accumulating timer fails
  // most of them, a per-solve one none.
  const std::string extra = " --set simulation.t_end=10 --set controller.threads=1";
  const fs::path free_out = FreshDir("cpu_time_unlimited");
  REQUIRE(
      Run("run " + Scenario("quad_lemniscate_dt") + " -o " + free_out.string() + extra).exit_code ==
      0);
  const json free_run = CheckCompleteRun(free_out);
  const double longest = free_run["solves"]["solve_wall_s"]["max"].get<double>();
  const double total = free_run["solves"]["solve_wall_s"]["total"].get<double>();
  const double limit = 5 * longest;
  INFO("longest solve " << longest << " s, total " << total << " s, limit " << limit << " s");
  REQUIRE(limit < 0.5 * total);
  const fs::path out = FreshDir("cpu_time_per_solve");
  const Outcome o = Run("run " + Scenario("quad_lemniscate_dt") + " -o " + out.string() + extra +
                        " --set controller.ipopt.max_cpu_time=" + std::to_string(limit));
  INFO(o.output);
  const json s = CheckCompleteRun(out);
  CHECK(s["solves"]["count"] == 101);
  CHECK(s["solves"]["failures"].get<int>() == 0);
}

TEST_CASE(
    "faults: controller.max_solve_time stops each solve and on_failure use_iterate applies "
    "feasible iterates",
    "[faults][nmpc][limits][on_failure]") {
  const fs::path out = FreshDir("max_solve_time");
  const Outcome o = Run("run " + Scenario("quad_lemniscate_hs") + " -o " + out.string() +
                        " --set controller.max_solve_time=1e-9");
  INFO(o.output);
  const json s = CheckCompleteRun(out);
  CHECK(s["solves"]["failures"] == 26);
  CHECK(s["solves"]["iterates_used"] == 0);
  const std::string solves = ReadText(out / "solves.csv");
  CHECK_THAT(solves, Catch::Contains("Maximum_WallTime_Exceeded"));
  CHECK_THAT(solves, Catch::StartsWith("t,status,iterations,objective,constraint_violation,solve_"
                                       "wall_s,eval_wall_s,used_iterate,"
                                       "start,prepare_wall_s,feedback_wall_s,qp_iterations\n"));
  // Each solve after the first starts from the previous one's iterate (all
  // were stopped by the limit before their first iteration), never cold.
  CHECK(std::count(solves.begin(), solves.end(), '\n') == 27);
  CHECK(CountOf(solves, ",cold,") == 1);
  CHECK(CountOf(solves, ",iterate,") == 25);
  CHECK(s["degradation"]["failed_solves"] == 26);
  CHECK(s["degradation"]["fallbacks"] == 26);
  // max_iter 2 on direct shooting (no constraint rows, iterates inside the
  // bounds): every iterate is feasible and applied.
  const fs::path out2 = FreshDir("use_iterate");
  const Outcome o2 =
      Run("run " + Scenario("quad_lemniscate_ds") + " -o " + out2.string() +
          " --set controller.ipopt.max_iter=2 --set controller.on_failure=use_iterate");
  INFO(o2.output);
  const json s2 = CheckCompleteRun(out2);
  CHECK(s2["solves"]["failures"].get<int>() >= 1);
  CHECK(s2["solves"]["iterates_used"] == s2["solves"]["failures"]);
  CHECK(s2["solves"]["fallbacks"] == 0);
  // Still degraded (exit 3): an applied iterate is a failed solve.
  CHECK(o2.exit_code == 3);
  CHECK(s2["status"] == "degraded");
  CHECK(s2["degradation"]["failed_solves"] == s2["solves"]["failures"]);
  CHECK(s2["degradation"]["iterates_used"] == s2["solves"]["failures"]);
  CHECK(s2["degradation"]["fallbacks"] == 0);
  CHECK_THAT(o2.output, Catch::Contains("with their last iterate applied"));
  // Every solve after the first starts from the previous plan (the applied
  // iterate), never cold.
  const std::string solves2 = ReadText(out2 / "solves.csv");
  CHECK(CountOf(solves2, ",cold,") == 1);
  CHECK(CountOf(solves2, ",plan,") == 25);
}
