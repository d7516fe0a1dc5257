// The path constraints' report in summary.json: per constraint, the largest
// violation along the rows it can be evaluated on (a trajopt's plan knots
// and replays, a run's closed-loop rows), checked against the written CSVs;
// a hard constraint the closed loop violates degrades the run, a soft one
// is only reported; a constraint that is not finite at the initial point is
// refused before any solve.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/ocp/path_constraints.h"
#include "nmpc_sim/runner/controllers/nmpc_entry.h"
#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/runner/run_status.h"
#include "nmpc_sim/runner/run_trajopt.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = NMPC_SIM_SOURCE_DIR;
constexpr double kBobMass = 1.0;  // kg, the plant's bob (set explicitly)

nlohmann::json ReadJson(const fs::path& p) { return nlohmann::json::parse(nmpc_test::ReadText(p)); }

// max over the CSV's rows of lower - g(row) (0 when all are inside).
template <class G>
double LargestShortfall(const nmpc_test::Csv& csv, double lower, G g) {
  double worst = 0.0;
  for (const auto& row : csv.rows) worst = std::max(worst, lower - g(row));
  return worst;
}

}  // namespace

TEST_CASE(
    "the obstacle plan's path constraint report: the plan keeps out, the replays are measured",
    "[path][scenario]") {
  const nmpc::Scenario s =
      nmpc::LoadScenario((kSource / "scenarios/planar_quadrotor_obstacle.yaml").string());
  const fs::path dir = nmpc_test::FreshDir("nmpc_sim_pviol_", "obstacle");
  REQUIRE(nmpc::RunTrajopt(s, {dir.string(), false, {}}).ok);
  const nlohmann::json j = ReadJson(dir / "summary.json");
  REQUIRE(j.contains("path_constraints"));
  REQUIRE(j["path_constraints"].size() == 1);
  const nlohmann::json& c = j["path_constraints"][0];
  CHECK(c["expr"] == "(x - 1.0)^2 + (y - 0.6)^2");
  CHECK(c["lower"].get<double>() == 0.1225);
  CHECK(c["upper"].is_null());
  CHECK(c["soft"] == false);
  CHECK(c["max_violation"].get<double>() >= 0.0);
  CHECK(c["max_violation"].get<double>() <= 1e-6);
  CHECK(c["first_violation_time"].is_null());
  auto g = [](const nmpc_test::Csv& csv) {
    const int x = csv.column("x"), y = csv.column("y");
    REQUIRE(x >= 0);
    REQUIRE(y >= 0);
    return [x, y](const std::vector<double>& r) {
      return (r[x] - 1.0) * (r[x] - 1.0) + (r[y] - 0.6) * (r[y] - 0.6);
    };
  };
  const nmpc_test::Csv plan = nmpc_test::ReadCsv(dir / "plan.csv");
  CHECK(c["max_violation"].get<double>() ==
        Approx(LargestShortfall(plan, 0.1225, g(plan))).margin(1e-9));
  // The plan keeps out, so the run is not degraded; the continuous replays
  // cut the disc between knots: measured from their own rows, as their CSVs
  // show, and reported without degrading the run.
  CHECK(j["status"] == "ok");
  CHECK(j["degradation"]["path_constraint_violation_rows"] == 0);
  for (const char* replay : {"open_loop", "stabilized"}) {
    INFO(replay);
    REQUIRE(j["replays"].contains(replay));
    const nlohmann::json& r = j["replays"][replay]["path_constraints"][0];
    const nmpc_test::Csv csv = nmpc_test::ReadCsv(dir / (std::string(replay) + ".csv"));
    CHECK(r["max_violation"].get<double>() ==
          Approx(LargestShortfall(csv, 0.1225, g(csv))).margin(1e-6));
    CHECK(r["max_violation"].get<double>() > 1e-4);
    CHECK(j["replays"][replay]["path_constraint_violation_rows"].get<int>() > 0);
  }
  fs::remove_all(dir);
}

TEST_CASE("a closed loop that violates a hard path constraint is degraded; a soft one is reported",
          "[path][scenario]") {
  // The pendulum NMPC from theta = 1 to rest, kept at theta >= 0.9: the
  // controller's model has 80 % of the bob's mass, so the torque that holds
  // the model on the boundary lets the real pendulum sag below it.
  nmpc::Scenario base = nmpc::LoadScenario((kSource / "scenarios/pendulum_nmpc_dt.yaml").string());
  base.simulation.t_end = 2.0;
  nmpc::ConstraintSpec c;
  c.expr = "theta";
  c.lower = 0.9;
  base.controller->As<nmpc::NmpcSpec>().constraints = {c};
  for (int soft = 0; soft < 2; ++soft) {
    INFO((soft ? "soft" : "hard"));
    nmpc::Scenario s = base;
    if (soft) s.controller->As<nmpc::NmpcSpec>().constraints[0].soft = nmpc::SoftSpec{100.0, "l1"};
    s.controller->model = nmpc::PlantSpec{};
    s.plant.params["m"] = kBobMass;
    s.controller->model->params["m"] = 0.8 * kBobMass;
    const fs::path dir = nmpc_test::FreshDir("nmpc_sim_pviol_", soft ? "soft" : "hard");
    const nmpc::RunReport report = nmpc::RunScenario(s, {dir.string(), false, {}});
    REQUIRE(report.ok);
    const nlohmann::json j = ReadJson(dir / "summary.json");
    INFO(j.dump(2));
    CHECK(j["degradation"]["failed_solves"] == 0);
    const nlohmann::json& p = j["path_constraints"][0];
    const nmpc_test::Csv csv = nmpc_test::ReadCsv(dir / "trajectory.csv");
    const int theta = csv.column("theta");
    REQUIRE(theta >= 0);
    const double shortfall =
        LargestShortfall(csv, 0.9, [theta](const std::vector<double>& r) { return r[theta]; });
    CHECK(shortfall > 1e-3);
    CHECK(p["max_violation"].get<double>() == Approx(shortfall).margin(1e-6));
    CHECK(p["first_violation_time"].is_number());
    CHECK(p["soft"] == (soft == 1));
    if (soft) {
      CHECK(j["degradation"]["path_constraint_violation_rows"] == 0);
      CHECK(j["status"] == "ok");
    } else {
      CHECK(j["degradation"]["path_constraint_violation_rows"].get<int>() > 0);
      CHECK(j["status"] == "degraded");
      CHECK(report.status == nmpc::RunStatus::kDegraded);
    }
    fs::remove_all(dir);
  }
}

TEST_CASE("CheckPathConstraintRows: which rows each constraint is read on, soft never counted",
          "[path]") {
  auto plant = nmpc::MakePlant("pendulum");
  nmpc::PathConstraintSpec state_only, with_u, soft;
  state_only.expr = "theta";
  state_only.upper = 1.0;
  with_u.expr = "tau";
  with_u.lower = 0.0;
  soft.expr = "omega";
  soft.upper = 0.0;
  soft.soft = true;
  soft.weight = 1.0;
  const nmpc::PathConstraints c({state_only, with_u, soft}, *plant);
  // Row 1 breaks theta <= 1 by 0.5 and tau >= 0 by 2, but has no control:
  // only theta counts there; row 2 breaks tau by 3 with its control; omega
  // (soft) is above 0 on every row.
  const std::vector<double> t = {0.0, 0.1, 0.2};
  const std::vector<Eigen::VectorXd> x = {Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(1.5, 1.0),
                                          Eigen::Vector2d(0.5, 2.0)};
  const std::vector<Eigen::VectorXd> u = {Eigen::VectorXd::Constant(1, 1.0),
                                          Eigen::VectorXd::Constant(1, -2.0),
                                          Eigen::VectorXd::Constant(1, -3.0)};
  nmpc::Degradation d;
  const nlohmann::ordered_json j =
      nmpc::CheckPathConstraintRows(c, t, x, u, {true, false, true}, &d);
  REQUIRE(j.size() == 3);
  CHECK(j[0]["max_violation"].get<double>() == Approx(0.5));
  CHECK(j[0]["first_violation_time"].get<double>() == 0.1);
  CHECK(j[1]["max_violation"].get<double>() == Approx(3.0));
  CHECK(j[1]["first_violation_time"].get<double>() == 0.2);
  CHECK(j[2]["max_violation"].get<double>() == Approx(2.0));
  CHECK(j[2]["first_violation_time"].get<double>() == 0.0);
  CHECK(j[2]["soft"] == true);
  // Hard violations at rows 1 and 2 only (row 0's is soft).
  CHECK(d.path_constraint_violation_rows == 2);
  CHECK(d.first_path_constraint_violation_t == 0.1);
  CHECK(d.any());
  // A non-finite value is an infinite violation, written "inf".
  nmpc::PathConstraintSpec log_spec;
  log_spec.expr = "log(theta)";
  log_spec.upper = 0.0;
  const nmpc::PathConstraints l({log_spec}, *plant);
  nmpc::Degradation d2;
  const nlohmann::ordered_json k =
      nmpc::CheckPathConstraintRows(l, {0.0}, {Eigen::Vector2d(-1.0, 0.0)}, {}, {false}, &d2);
  CHECK(k[0]["max_violation"] == "inf");
  CHECK(d2.path_constraint_violation_rows == 1);
}
