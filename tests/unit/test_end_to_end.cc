// End to end: the nmpc-sim binary on shipped scenarios.
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <boost/numeric/odeint.hpp>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/references/flatness_reference.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {
using nmpc_test::Csv;
using nmpc_test::ReadCsv;
using nmpc_test::ReadText;
using nmpc_test::RunBinary;
const fs::path kSource = NMPC_SIM_SOURCE_DIR;

fs::path FreshDir(const std::string& name) { return nmpc_test::FreshDir("nmpc_sim_e2e_", name); }

}  // namespace

TEST_CASE("e2e: acrobot free swing matches a 1e-10 integration to 1e-5", "[e2e]") {
  const fs::path out = FreshDir("acrobot");
  REQUIRE(RunBinary("run " + (kSource / "scenarios/acrobot_free_swing.yaml").string() + " -o " +
                    out.string()) == 0);
  for (const char* f : {"trajectory.csv", "summary.json", "scenario.resolved.yaml"})
    CHECK(fs::exists(out / f));
  const Csv csv = ReadCsv(out / "trajectory.csv");
  REQUIRE(csv.header.front() == "t");
  REQUIRE(csv.rows.back()[0] == 4.0);
  REQUIRE(csv.rows.front()[0] == 0.0);

  auto plant = nmpc::MakePlant("acrobot");
  namespace odeint = boost::numeric::odeint;
  std::vector<double> s = {M_PI / 16, M_PI / 16, 0, 0};
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(1);
  const auto ws = plant->MakeWorkspace();
  auto rhs = [&](const std::vector<double>& y, std::vector<double>& dy, double t) {
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(y.data(), 4), f;
    plant->Dynamics(*ws, x, u, t, &f);
    for (int i = 0; i < 4; ++i) dy[i] = f(i);
  };
  odeint::integrate_adaptive(
      odeint::make_controlled(1e-10, 1e-10, odeint::runge_kutta_dopri5<std::vector<double>>()), rhs,
      s, 0.0, 4.0, 1e-4);
  for (int i = 0; i < 4; ++i) CHECK(std::abs(csv.rows.back()[1 + i] - s[i]) < 1e-5);
  const auto summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  CHECK(summary["status"] == "ok");
  CHECK(summary["t_end"] == 4.0);
}

TEST_CASE("e2e: flatness feed-forward stays within 1e-3 m of the lemniscate", "[e2e]") {
  const fs::path out = FreshDir("feedforward");
  REQUIRE(RunBinary("run " + (kSource / "scenarios/quad_lemniscate_feedforward.yaml").string() +
                    " -o " + out.string()) == 0);
  const Csv csv = ReadCsv(out / "trajectory.csv");
  REQUIRE(csv.column("ref_x") > 0);
  double worst = 0.0;
  for (const auto& row : csv.rows)
    for (const char* n : {"x", "y", "z"})
      worst =
          std::max(worst, std::abs(row[csv.column(n)] - row[csv.column(std::string("ref_") + n)]));
  CHECK(worst < 1e-3);
  CHECK(csv.rows.back()[0] == 2.5);
}

TEST_CASE("e2e: planar quadrotor LQR variants reach 1e-4 of zero at 10 s", "[e2e]") {
  for (const char* name : {"planar_quadrotor_lqr_continuous", "planar_quadrotor_lqr_discrete",
                           "planar_quadrotor_lqr_finite_horizon"}) {
    INFO(name);
    const fs::path out = FreshDir(name);
    REQUIRE(RunBinary("run " + (kSource / "scenarios" / (std::string(name) + ".yaml")).string() +
                      " -o " + out.string()) == 0);
    const Csv csv = ReadCsv(out / "trajectory.csv");
    REQUIRE(csv.rows.back()[0] == 10.0);
    for (int i = 1; i <= 6; ++i) CHECK(std::abs(csv.rows.back()[i]) < 1e-4);
  }
}

TEST_CASE("e2e: bad scenarios exit 2 and create nothing", "[e2e]") {
  const fs::path out = FreshDir("bad");
  CHECK(RunBinary("run " + (kSource / "tests/data/bad/x0_wrong_size.yaml").string() + " -o " +
                  out.string()) == 2);
  CHECK_FALSE(fs::exists(out));
  CHECK(RunBinary("validate " + (kSource / "tests/data/bad/unknown_top_key.yaml").string()) == 2);
  CHECK(RunBinary("validate " + (kSource / "scenarios/acrobot_free_swing.yaml").string()) == 0);
  CHECK(RunBinary("run /nonexistent.yaml -o " + out.string()) == 2);
  CHECK(RunBinary("--version") == 0);
}

TEST_CASE("e2e: an existing results directory needs --force, and runs are byte-identical",
          "[e2e]") {
  const fs::path out = FreshDir("force");
  const std::string scenario = (kSource / "scenarios/quad_lemniscate_feedforward.yaml").string();
  REQUIRE(RunBinary("run " + scenario + " -o " + out.string()) == 0);
  const std::string first = ReadText(out / "trajectory.csv");
  CHECK(RunBinary("run " + scenario + " -o " + out.string()) == 2);
  REQUIRE(RunBinary("run " + scenario + " -o " + out.string() + " --force") == 0);
  CHECK(ReadText(out / "trajectory.csv") == first);
  CHECK(RunBinary("run " + scenario + " -o -") == 2);
  // nothing but the results: no staging folders left beside them
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    CHECK(e.path().filename().string().find(out.filename().string() + ".staging") ==
          std::string::npos);
}

TEST_CASE("e2e: quadcopter NMPC tracks the lemniscate with every solve succeeding", "[e2e][nmpc]") {
  struct Case {
    const char* name;
    double rmse_bound;
  };
  for (const Case c : {Case{"quad_lemniscate_dt", 0.01}, Case{"quad_lemniscate_ds", 0.01},
                       Case{"quad_lemniscate_hs", 0.05}}) {
    INFO(c.name);
    const fs::path out = FreshDir(c.name);
    REQUIRE(RunBinary("run " + (kSource / "scenarios" / (std::string(c.name) + ".yaml")).string() +
                      " -o " + out.string()) == 0);
    const auto summary = nlohmann::json::parse(ReadText(out / "summary.json"));
    CHECK(summary["status"] == "ok");
    CHECK(summary["samples"] == 26);
    CHECK(summary["solves"]["count"] == 26);
    CHECK(summary["solves"]["failures"] == 0);
    const double rmse = summary["tracking_rmse"]["position"].get<double>();
    CHECK(rmse <= c.rmse_bound);
    CHECK(rmse > 0.0);
    // solves.csv has one row per solve, all successful.
    std::ifstream in(out / "solves.csv");
    std::string line;
    int rows = 0;
    std::getline(in, line);
    while (std::getline(in, line)) {
      ++rows;
      CHECK(line.find("Solve_Succeeded") != std::string::npos);
    }
    CHECK(rows == 26);
  }
}

TEST_CASE("e2e: pendulum NMPC scenarios of the reference's tests succeed", "[e2e][nmpc]") {
  for (const char* name : {"pendulum_nmpc_dt", "pendulum_nmpc_ds", "pendulum_nmpc_hs"}) {
    INFO(name);
    const fs::path out = FreshDir(name);
    REQUIRE(RunBinary("run " + (kSource / "scenarios" / (std::string(name) + ".yaml")).string() +
                      " -o " + out.string()) == 0);
    const auto summary = nlohmann::json::parse(ReadText(out / "summary.json"));
    CHECK(summary["solves"]["failures"] == 0);
    CHECK(summary["solves"]["count"] == 3);  // t = 0, 0.1 and the final sample at 0.2
  }
}

TEST_CASE("e2e: NMPC results are byte-identical across runs (but timing columns)", "[e2e][nmpc]") {
  const std::string scenario = (kSource / "scenarios/pendulum_nmpc_hs.yaml").string();
  const fs::path a = FreshDir("det_a"), b = FreshDir("det_b");
  REQUIRE(RunBinary("run " + scenario + " -o " + a.string()) == 0);
  REQUIRE(RunBinary("run " + scenario + " -o " + b.string()) == 0);
  CHECK(ReadText(a / "trajectory.csv") == ReadText(b / "trajectory.csv"));
  auto strip_timing = [](const std::string& text) {
    std::stringstream in(text), out;
    for (std::string line; std::getline(in, line);) {
      std::vector<std::string> cells;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
      for (size_t i = 0; i < cells.size() && i < 5; ++i) out << cells[i] << ",";
      out << "\n";
    }
    return out.str();
  };
  CHECK(strip_timing(ReadText(a / "solves.csv")) == strip_timing(ReadText(b / "solves.csv")));
}

TEST_CASE("e2e: controller.threads leaves the quadcopter closed loop byte-identical",
          "[e2e][nmpc][threads]") {
  for (const char* method : {"dt", "ds"}) {
    const std::string scenario =
        (kSource / (std::string("scenarios/quad_lemniscate_") + method + ".yaml")).string();
    const fs::path one = FreshDir(std::string("threads1_") + method),
                   two = FreshDir(std::string("threads2_") + method);
    REQUIRE(RunBinary("run " + scenario + " -o " + one.string() +
                      " -q --set controller.threads=1") == 0);
    REQUIRE(RunBinary("run " + scenario + " -o " + two.string() +
                      " -q --set controller.threads=2") == 0);
    INFO(method);
    CHECK(ReadText(one / "trajectory.csv") == ReadText(two / "trajectory.csv"));
    const auto summary = nlohmann::json::parse(ReadText(two / "summary.json"));
    CHECK(summary["solves"]["failures"] == 0);
  }
}

TEST_CASE("e2e: acrobot swing-up plan, open-loop and stabilized replays", "[e2e][trajopt]") {
  const fs::path out = FreshDir("swingup");
  REQUIRE(RunBinary("trajopt " + (kSource / "scenarios/acrobot_swingup.yaml").string() + " -o " +
                    out.string()) == 0);
  for (const char* f : {"plan.csv", "open_loop.csv", "stabilized.csv", "summary.json"})
    CHECK(fs::exists(out / f));
  const auto summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  CHECK(summary["solve"]["status"] == "Solve_Succeeded");
  CHECK(summary["solve"]["terminal_state_error"].get<double>() <= 1e-6);
  CHECK(summary["solve"]["terminal_control_error"].get<double>() <= 1e-6);
  // |x(tf) - x_goal| per state (the acrobot has no positions).
  const auto worst = [&](const char* replay) {
    double w = 0.0;
    for (const auto& [name, value] : summary["replays"][replay]["goal_error"].items())
      w = std::max(w, value.get<double>());
    return w;
  };
  CHECK(summary["replays"]["open_loop"]["goal_error"].size() == 4);
  CHECK(summary["replays"]["open_loop"]["goal_error_units"]["q1"] == "rad");
  CHECK_FALSE(summary["replays"]["open_loop"].contains("goal_position_error_m"));
  CHECK(worst("open_loop") > 1.0);
  CHECK(worst("stabilized") < 1e-2);
  CHECK(summary["control_parameterisation"] == "linear");
  CHECK(summary["status"] == "ok");
  const Csv plan = ReadCsv(out / "plan.csv");
  CHECK(plan.rows.size() == 42);
  // The stabilized replay stays within |tau| <= 8.
  const Csv stabilized = ReadCsv(out / "stabilized.csv");
  for (const auto& row : stabilized.rows) CHECK(std::abs(row[stabilized.column("tau")]) <= 8.0);
}

TEST_CASE("e2e: output.plans writes every solve's predicted trajectory", "[e2e][nmpc]") {
  const fs::path out = FreshDir("plans");
  REQUIRE(RunBinary("run " + (kSource / "scenarios/pendulum_nmpc_dt.yaml").string() + " -o " +
                    out.string() + " --set output.plans=true") == 0);
  REQUIRE(fs::exists(out / "plans.csv"));
  const Csv plans = ReadCsv(out / "plans.csv");
  const std::vector<std::string> header = {"t_solve", "k", "t", "theta", "omega", "tau"};
  CHECK(plans.header == header);
  CHECK(plans.rows.size() == 3 * 6);  // 3 solves x (N + 1) knots
  // The first knot of each plan is the measured state at its sample time.
  const Csv traj = ReadCsv(out / "trajectory.csv");
  CHECK(std::abs(plans.rows[0][3] - traj.rows[0][1]) < 1e-6);
  CHECK(plans.rows[6][0] == Approx(0.1));
}

TEST_CASE("e2e: scenario.resolved.yaml reruns byte-identically from another directory", "[e2e]") {
  // A pendulum NMPC tracking a reference table given by a relative path.
  const fs::path dir = FreshDir("resolved_src");
  fs::create_directories(dir / "tables");
  {
    std::ofstream csv(dir / "tables" / "ref.csv");
    csv << "t,theta,omega,tau\n0,0,0,0\n1,0.2,0.2,1.9\n3,0.2,0,1.9\n";
    std::ofstream yaml(dir / "pendulum_table.yaml");
    yaml << "name: pendulum_table\n"
            "plant: {type: pendulum, params: {b: 0.1}, x0: [0, 0]}\n"
            "reference: {type: table, file: tables/ref.csv}\n"
            "controller:\n"
            "  type: nmpc\n  method: direct_transcription\n  N: 10\n  dt: 0.1\n"
            "  Q: [10, 1]\n  R: 0.1\n  u_lower: -10\n  u_upper: 10\n"
            "simulation: {t_end: 2}\n";
  }
  const fs::path first = FreshDir("resolved_first"), second = FreshDir("resolved_second");
  REQUIRE(RunBinary("run " + (dir / "pendulum_table.yaml").string() + " -o " + first.string()) ==
          0);

  const std::string resolved = ReadText(first / "scenario.resolved.yaml");
  INFO(resolved);
  CHECK_THAT(resolved, Catch::Contains(
                           (fs::absolute(dir) / "tables" / "ref.csv").lexically_normal().string()));
  for (const char* p : {"m:", "g:", "L:", "b: 0.1"}) CHECK_THAT(resolved, Catch::Contains(p));

  // Rerun the copy from an unrelated working directory.
  const fs::path elsewhere = FreshDir("resolved_elsewhere");
  fs::create_directories(elsewhere);
  fs::copy_file(first / "scenario.resolved.yaml", elsewhere / "again.yaml");
  const std::string cmd = "cd " + fs::temp_directory_path().string() + " && " + NMPC_SIM_BINARY +
                          " run " + (elsewhere / "again.yaml").string() + " -o " + second.string() +
                          " > /dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(ReadText(first / "trajectory.csv") == ReadText(second / "trajectory.csv"));
  // solves.csv: the same statuses, iterations and objectives (the wall times differ).
  const auto without_times = [](const std::string& text) {  // drop the *_wall_s columns
    std::istringstream in(text);
    std::string out, line;
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string field;
      for (int column = 0; std::getline(fields, field, ','); ++column)
        if (column != 5 && column != 6) out += field + ",";  // solve_wall_s, eval_wall_s
      out += "\n";
    }
    return out;
  };
  CHECK_THAT(ReadText(first / "solves.csv"),
             Catch::StartsWith("t,status,iterations,objective,constraint_violation,solve_wall_s,"
                               "eval_wall_s,"));
  const std::string solves1 = without_times(ReadText(first / "solves.csv"));
  CHECK(solves1 == without_times(ReadText(second / "solves.csv")));
  CHECK_THAT(solves1, Catch::Contains("Solve_Succeeded"));

  // The summary records every plant parameter; the trajectory carries the
  // reference controls (the feed-forward) beside the reference states.
  const nlohmann::json s = nlohmann::json::parse(ReadText(first / "summary.json"));
  CHECK(s["plant_params"]["b"] == 0.1);
  CHECK(s["plant_params"]["m"] == 1.0);
  CHECK(s["plant_params"].size() == 4);
  CHECK(s["tracking_rmse_units"]["theta"] == "rad");
  CHECK_FALSE(s["tracking_rmse"].contains("position"));  // a pendulum has no positions
  const Csv traj = ReadCsv(first / "trajectory.csv");
  REQUIRE(traj.column("ref_tau") > 0);
  REQUIRE(traj.column("ref_theta") > 0);
  CHECK(traj.rows[5][traj.column("ref_tau")] == Approx(0.95));  // t = 0.5

  // Sample times are the decimals 0.1 k, written as such.
  for (const char* file : {"trajectory.csv", "solves.csv"}) {
    INFO(file);
    std::istringstream in(ReadText(first / file));
    std::string line;
    std::getline(in, line);  // header
    int rows = 0;
    for (; std::getline(in, line); ++rows) {
      const std::string t = line.substr(0, line.find(','));
      INFO(t);
      CHECK(t.size() <= 3);  // "0", "0.1", ..., "1.9", "2"
    }
    CHECK(rows >= 20);
  }
}

TEST_CASE("e2e: the quadcopter's position RMSE is in metres and the planar quadrotor's too",
          "[e2e]") {
  const fs::path out = FreshDir("rmse_units");
  REQUIRE(RunBinary("run " + (kSource / "scenarios/quad_lemniscate_feedforward.yaml").string() +
                    " -o " + out.string()) == 0);
  const nlohmann::json s = nlohmann::json::parse(ReadText(out / "summary.json"));
  REQUIRE(s["tracking_rmse"].contains("position"));
  CHECK(s["tracking_rmse_units"]["position"] == "m");
  const double x = s["tracking_rmse"]["x"], y = s["tracking_rmse"]["y"],
               z = s["tracking_rmse"]["z"];
  CHECK(s["tracking_rmse"]["position"].get<double>() == Approx(std::sqrt(x * x + y * y + z * z)));
}

namespace {
// The (x, y) of a CSV's last row.
std::pair<double, double> LastPosition(const Csv& csv) {
  const auto& row = csv.rows.back();
  return {row[csv.column("x")], row[csv.column("y")]};
}
}  // namespace

TEST_CASE("e2e: planar quadrotor trajopt replays what each method planned", "[e2e][trajopt]") {
  // Direct transcription and direct shooting hold each control over its
  // interval; Hermite-Simpson interpolates linearly (or holds with
  // control_hold: zero_order). The open-loop replay integrates the continuous
  // plant with the plan's own controls, so it ends where the plan does, up
  // to the plan's discretisation error (RK4 with nh substeps, or collocation).
  const fs::path scenario = kSource / "scenarios/planar_quadrotor_trajopt.yaml";
  for (const std::string method :
       {"hermite_simpson", "direct_transcription", "direct_shooting", "hs_zero_order"}) {
    INFO(method);
    const fs::path out = FreshDir("pq_trajopt_" + method);
    const std::string set = method == "hs_zero_order" ? "--set trajopt.control_hold=zero_order"
                                                      : "--set trajopt.method=" + method;
    REQUIRE(RunBinary("trajopt " + scenario.string() + " " + set + " -o " + out.string()) == 0);
    const auto summary = nlohmann::json::parse(ReadText(out / "summary.json"));
    CHECK(summary["status"] == "ok");
    CHECK(summary["control_parameterisation"] ==
          (method == "hermite_simpson" ? "linear" : "zero_order"));
    const Csv plan = ReadCsv(out / "plan.csv");
    const Csv open_loop = ReadCsv(out / "open_loop.csv");
    REQUIRE(plan.rows.back()[0] == 3.0);
    REQUIRE(open_loop.rows.back()[0] == 3.0);
    const auto [px, py] = LastPosition(plan);
    const auto [ox, oy] = LastPosition(open_loop);
    CHECK(std::hypot(ox - px, oy - py) < 1e-3);
    CHECK(std::hypot(px - 2.0, py - 1.0) < 1e-2);  // the plan reaches the goal
    // The position's distance from the goal, in metres, and the per-state errors.
    CHECK(summary["replays"]["open_loop"]["goal_position_error_m"].get<double>() ==
          Approx(std::hypot(ox - 2.0, oy - 1.0)).margin(1e-12));
    CHECK(summary["replays"]["open_loop"]["goal_error"]["x"].get<double>() ==
          Approx(std::abs(ox - 2.0)).margin(1e-12));
    // The stabilized replay respects the control bounds [0, 10].
    const Csv stabilized = ReadCsv(out / "stabilized.csv");
    for (const auto& row : stabilized.rows)
      for (const char* u : {"u1", "u2"}) {
        CHECK(row[stabilized.column(u)] >= 0.0);
        CHECK(row[stabilized.column(u)] <= 10.0);
      }
    CHECK(summary["replays"]["stabilized"]["saturation"]["samples"] == stabilized.rows.size());
  }
}

TEST_CASE("e2e: trajopt status: failed plan, degraded replay, saturation recorded",
          "[e2e][trajopt]") {
  const std::string scenario = (kSource / "scenarios/planar_quadrotor_trajopt.yaml").string();
  // A plan stopped by its iteration limit: failed, exit 1.
  const fs::path failed = FreshDir("pq_trajopt_failed");
  CHECK(RunBinary("trajopt " + scenario + " --set trajopt.ipopt.max_iter=2 -o " +
                  failed.string()) == 1);
  CHECK(nlohmann::json::parse(ReadText(failed / "summary.json"))["status"] == "failed");
  // A coarse plan riding a velocity bound dx <= 0.8: the plan succeeds, but
  // between the knots the stabilized replay leaves the bound, and its LQR
  // saturates on the way: degraded, exit 3 (0 with --allow-degraded).
  const std::string degrade =
      " --set trajopt.N=10 --set 'trajopt.x_upper=[.inf,.inf,.inf,0.8,.inf,.inf]'";
  const fs::path degraded = FreshDir("pq_trajopt_degraded");
  CHECK(RunBinary("trajopt " + scenario + degrade + " -o " + degraded.string()) == 3);
  const auto summary = nlohmann::json::parse(ReadText(degraded / "summary.json"));
  CHECK(summary["solve"]["success"] == true);
  CHECK(summary["status"] == "degraded");
  CHECK(summary["degradation"]["state_bound_violation_rows"].get<int>() > 0);
  CHECK(summary["degradation"]["first_violated_state"] == "dx");
  const auto& saturation = summary["replays"]["stabilized"]["saturation"];
  CHECK(saturation["saturated_samples"].get<int>() > 0);
  CHECK(saturation["first_saturated_t"].is_number());
  // The recorded controls are the clipped ones.
  const Csv stabilized = ReadCsv(degraded / "stabilized.csv");
  int at_bound = 0;
  for (const auto& row : stabilized.rows)
    for (const char* u : {"u1", "u2"}) {
      CHECK(row[stabilized.column(u)] >= 0.0);
      CHECK(row[stabilized.column(u)] <= 10.0);
      at_bound += row[stabilized.column(u)] == 0.0 || row[stabilized.column(u)] == 10.0;
    }
  CHECK(at_bound >= saturation["saturated_samples"].get<int>());
  const fs::path allowed = FreshDir("pq_trajopt_allowed");
  CHECK(RunBinary("trajopt " + scenario + degrade + " --allow-degraded -o " + allowed.string()) ==
        0);
}

TEST_CASE("e2e: an LQR with u_lower / u_upper saturates and records it", "[e2e][lqr]") {
  const fs::path out = FreshDir("lqr_saturated");
  REQUIRE(RunBinary("run " + (kSource / "scenarios/planar_quadrotor_lqr_continuous.yaml").string() +
                    " --set controller.u_lower=-10 --set controller.u_upper=10 -o " +
                    out.string()) == 0);
  const auto summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  const auto& saturation = summary["saturation"];
  CHECK(saturation["saturated_samples"].get<int>() > 0);
  CHECK(saturation["first_saturated_t"] == 0.0);
  const Csv trajectory = ReadCsv(out / "trajectory.csv");
  CHECK(saturation["samples"] == trajectory.rows.size());
  for (const auto& row : trajectory.rows)
    for (const char* u : {"u1", "u2"}) {
      CHECK(row[trajectory.column(u)] >= -10.0);
      CHECK(row[trajectory.column(u)] <= 10.0);
    }
  // The unclipped law asks for u1 = -21.2 at t = 0; clipped, it still returns to hover.
  CHECK(saturation["max_excess"]["u1"].get<double>() > 10.0);
  for (const auto& [name, value] : summary["final_state"].items())
    CHECK(std::abs(value.get<double>()) < 1e-3);
  // An unclipped LQR records no saturation.
  const fs::path plain = FreshDir("lqr_plain");
  REQUIRE(RunBinary("run " + (kSource / "scenarios/planar_quadrotor_lqr_continuous.yaml").string() +
                    " -o " + plain.string()) == 0);
  CHECK_FALSE(nlohmann::json::parse(ReadText(plain / "summary.json")).contains("saturation"));
}

TEST_CASE("e2e: a direct-transcription plan and its open-loop replay differ by RK4's error only",
          "[e2e][trajopt]") {
  // The replay holds each planned control and integrates the continuous
  // plant tightly; the plan integrates the same held controls with nh RK4
  // substeps. Their gap at t_f is then RK4's global error, O((dt / nh)^4):
  // doubling nh divides it by about 16.
  const std::string scenario = (kSource / "scenarios/planar_quadrotor_trajopt.yaml").string();
  std::vector<double> gap;
  for (int nh : {1, 2, 4}) {
    const fs::path out = FreshDir("pq_trajopt_nh" + std::to_string(nh));
    REQUIRE(RunBinary("trajopt " + scenario + " --set trajopt.method=direct_transcription" +
                      " --set trajopt.nh=" + std::to_string(nh) + " -o " + out.string()) == 0);
    const auto [px, py] = LastPosition(ReadCsv(out / "plan.csv"));
    const auto [ox, oy] = LastPosition(ReadCsv(out / "open_loop.csv"));
    gap.push_back(std::hypot(ox - px, oy - py));
  }
  INFO(gap[0] << " " << gap[1] << " " << gap[2]);
  CHECK(gap[0] / gap[1] > 10.0);
  CHECK(gap[0] / gap[1] < 25.0);
  CHECK(gap[1] / gap[2] > 10.0);
  CHECK(gap[1] / gap[2] < 25.0);
}

TEST_CASE(
    "e2e: controller.model: a mismatched model is what the controller believes, recorded beside "
    "the plant",
    "[e2e]") {
  const std::string scenario = (kSource / "scenarios/quad_lemniscate_hs.yaml").string();
  const fs::path nominal = FreshDir("model_nominal"), heavy = FreshDir("model_heavy");
  REQUIRE(RunBinary("run " + scenario + " -o " + nominal.string()) == 0);
  // The controller believes the quadcopter is 20 % heavier than it is.
  const int code = RunBinary("run " + scenario + " -o " + heavy.string() +
                             " --set 'controller.model={params: {m: 2.4}}'");
  REQUIRE((code == 0 || code == 3));
  const nlohmann::json a = nlohmann::json::parse(ReadText(nominal / "summary.json"));
  const nlohmann::json b = nlohmann::json::parse(ReadText(heavy / "summary.json"));
  CHECK_FALSE(a.contains("controller_model"));
  CHECK(b["plant_params"]["m"] == 2.0);
  CHECK(b["controller_model"]["type"] == "quadcopter");
  CHECK(b["controller_model"]["params"]["m"] == 2.4);
  CHECK(b["controller_model"]["params"]["g"] == 9.81);
  // The flatness feed-forward is the model's (more thrust for the heavier
  // belief), and the mismatch shows in the tracking.
  const Csv ta = ReadCsv(nominal / "trajectory.csv"), tb = ReadCsv(heavy / "trajectory.csv");
  const double ua = ta.rows[0][ta.column("ref_u1")], ub = tb.rows[0][tb.column("ref_u1")];
  CHECK(ub > 1.1 * ua);  // thrust scales with m; the torque terms do not
  CHECK(ub < 1.3 * ua);
  CHECK(b["tracking_rmse"]["position"].get<double>() >
        2 * a["tracking_rmse"]["position"].get<double>());
  CHECK(b["tracking_rmse"]["position"].get<double>() < 1.0);
  // The resolved scenario keeps the model and reruns to the same trajectory.
  CHECK_THAT(ReadText(heavy / "scenario.resolved.yaml"), Catch::Contains("model:"));
}

TEST_CASE(
    "e2e: controller.model of another type: the pendulum as equations controls the built-in "
    "pendulum",
    "[e2e]") {
  const fs::path plain = FreshDir("model_equations_plain"), eq = FreshDir("model_equations_eq");
  REQUIRE(RunBinary("run " + (kSource / "scenarios/pendulum_nmpc_dt.yaml").string() + " -o " +
                    plain.string()) == 0);
  REQUIRE(
      RunBinary(
          "run " + (kSource / "scenarios/pendulum_nmpc_dt.yaml").string() + " -o " + eq.string() +
          " --set 'controller.model={type: equations, states: [theta, omega], controls: [tau], "
          "params: {m: 1, g: 9.81, L: 1, b: 0}, equations: {theta: omega, "
          "omega: \"-(g / L) * sin(theta) - b / (m * L * L) * omega + tau / (m * L * L)\"}}'") ==
      0);
  const Csv a = ReadCsv(plain / "trajectory.csv"), b = ReadCsv(eq / "trajectory.csv");
  REQUIRE(a.rows.size() == b.rows.size());
  double worst = 0;
  for (size_t i = 0; i < a.rows.size(); ++i)
    for (size_t j = 0; j < a.rows[i].size(); ++j)
      worst = std::max(worst, std::abs(a.rows[i][j] - b.rows[i][j]));
  CHECK(worst < 1e-9);
  const nlohmann::json s = nlohmann::json::parse(ReadText(eq / "summary.json"));
  CHECK(s["plant"] == "pendulum");
  CHECK(s["controller_model"]["type"] == "equations");
}
