// Path constraints, soft slacks and the control-rate term end to end: the
// shipped obstacle plan keeps out of its disc at every knot in every method
// (and without the constraint the plan goes through it), a soft constraint
// survives an infeasible instant that fails the hard one, and R_du measurably
// reduces the control increments of an NMPC closed loop.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/ocp/path_constraints.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/runner/controllers/nmpc_entry.h"
#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/runner/run_trajopt.h"
#include "nmpc_sim/runner/solver_options.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/solvers/ipopt_solver.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = NMPC_SIM_SOURCE_DIR;

using nmpc_test::Csv;
using nmpc_test::ReadCsv;

fs::path FreshDir(const std::string& name) { return nmpc_test::FreshDir("nmpc_sim_path_", name); }

// The smallest distance of the plan's knots from (1.0, 0.6).
double ClosestApproach(const fs::path& plan) {
  const Csv csv = ReadCsv(plan);
  const int x = csv.Column("x"), y = csv.Column("y");
  double d = INFINITY;
  for (const auto& row : csv.rows) d = std::min(d, std::hypot(row[x] - 1.0, row[y] - 0.6));
  return d;
}

}  // namespace

TEST_CASE("the obstacle plan keeps out of the disc at every knot, in every method",
          "[path][scenario]") {
  const nmpc::Scenario base =
      nmpc::LoadScenario((kSource / "scenarios/planar_quadrotor_obstacle.yaml").string());
  REQUIRE(base.trajopt);
  REQUIRE(base.trajopt->constraints.size() == 1);
  const double radius = std::sqrt(*base.trajopt->constraints[0].lower);
  for (const char* method : {"hermite_simpson", "direct_transcription", "direct_shooting"}) {
    INFO(method);
    nmpc::Scenario s = base;
    s.trajopt->method = method;
    const fs::path with = FreshDir(std::string("with_") + method);
    REQUIRE(nmpc::RunTrajopt(s, {with.string(), false, {}}).ok);
    const double d = ClosestApproach(with / "plan.csv");
    // Outside the disc at every knot (Ipopt's tolerance), and on its
    // boundary somewhere: the constraint is active.
    CHECK(d >= radius - 1e-6);
    CHECK(d <= radius + 1e-3);
    // Without it the plan goes through the disc: the constraint changed it.
    s.trajopt->constraints.clear();
    const fs::path without = FreshDir(std::string("without_") + method);
    REQUIRE(nmpc::RunTrajopt(s, {without.string(), false, {}}).ok);
    CHECK(ClosestApproach(without / "plan.csv") < 0.5 * radius);
    fs::remove_all(with);
    fs::remove_all(without);
  }
  // Hermite-Simpson with the midpoints constrained too: the continuous
  // replay cuts less of the disc between knots.
  double replay_approach[2];
  for (int mid = 0; mid < 2; ++mid) {
    nmpc::Scenario s = base;
    if (mid) s.trajopt->constraints[0].at = "knots_and_midpoints";
    const fs::path dir = FreshDir("midpoints" + std::to_string(mid));
    REQUIRE(nmpc::RunTrajopt(s, {dir.string(), false, {}}).ok);
    CHECK(ClosestApproach(dir / "plan.csv") >= radius - 1e-6);
    replay_approach[mid] = ClosestApproach(dir / "stabilized.csv");
    fs::remove_all(dir);
  }
  INFO("replay closest approach: knots " << replay_approach[0] << ", with midpoints "
                                         << replay_approach[1]);
  CHECK(replay_approach[1] > replay_approach[0] + 1e-4);
}

TEST_CASE("a soft path constraint survives an infeasible instant that fails the hard one",
          "[path]") {
  // The pendulum from rest at theta = 0 with |tau| <= 10 cannot reach
  // theta >= 0.5 by t = 0.1 (it needs about 100 rad/s^2): the first knot's
  // constraint is infeasible; from t = 0.4 on it can be met.
  auto plant = nmpc::MakePlant("pendulum");
  nmpc::OptimalControlProblem p;
  p.plant = plant.get();
  p.N = 10;
  p.dt = 0.1;
  p.Q = Eigen::MatrixXd::Identity(2, 2);
  p.QN = p.Q;
  p.R = 0.1 * Eigen::MatrixXd::Identity(1, 1);
  p.u_lower = Eigen::VectorXd::Constant(1, -10.0);
  p.u_upper = Eigen::VectorXd::Constant(1, 10.0);
  const Eigen::VectorXd x0 = Eigen::Vector2d(0.0, 0.0);
  for (const char* method : {"direct_transcription", "direct_shooting", "hermite_simpson"}) {
    for (int soft = 0; soft < 2; ++soft) {
      INFO(method << (soft ? " soft" : " hard"));
      nmpc::PathConstraintSpec c;
      c.expr = "theta";
      c.lower = 0.5;
      c.soft = soft == 1;
      c.weight = 100.0;
      p.path_constraints = std::make_shared<const nmpc::PathConstraints>(
          std::vector<nmpc::PathConstraintSpec>{c}, *plant);
      auto tr = nmpc::MakeTranscription(method, p);
      tr->SetProblemData(0.0, x0, Eigen::MatrixXd::Zero(p.N + 1, 2),
                         Eigen::MatrixXd::Zero(tr->num_control_reference_rows(), 1));
      nmpc::IpoptSolver::Options options;
      options.max_iter = 200;
      nmpc::IpoptSolver solver(tr.get(), options);
      const Eigen::MatrixXd X = x0.transpose().replicate(p.N + 1, 1);
      const nmpc::IpoptSolver::Summary s =
          solver.Solve(tr->MakeGuess(X, Eigen::MatrixXd::Zero(tr->num_control_knots(), 1)));
      if (!soft) {
        CHECK_FALSE(s.success);
        continue;
      }
      REQUIRE(s.success);
      Eigen::MatrixXd Xs, U;
      tr->Extract(solver.solution(), &Xs, &U);
      // The first knot falls short, its slack pays for exactly that, and
      // the plan meets the bound later (the exact l1 penalty).
      CHECK(Xs(1, 0) < 0.5 - 1e-3);
      CHECK(U(0, 0) > 5.0);
      const Eigen::VectorXd slacks = solver.solution().tail(tr->num_slacks());
      CHECK(slacks(0) == Approx(0.5 - Xs(1, 0)).margin(1e-6));
      CHECK(Xs(p.N, 0) >= 0.5 - 1e-6);
    }
  }
}

TEST_CASE("R_du reduces the control increments of the NMPC closed loop", "[path][scenario]") {
  for (const char* method : {"direct_transcription", "direct_shooting", "hermite_simpson"}) {
    INFO(method);
    nmpc::Scenario s = nmpc::LoadScenario((kSource / "scenarios/pendulum_nmpc_dt.yaml").string());
    s.controller->As<nmpc::NmpcSpec>().method = method;
    s.simulation.t_end = 2.0;
    if (std::string(method) == "direct_shooting") {
      s.controller->As<nmpc::NmpcSpec>().x_bounds_soft =
          nmpc::SoftSpec{1000.0, "l1"};  // DS: soft state bounds
    }
    double increments[2];
    for (int with = 0; with < 2; ++with) {
      if (with)
        s.controller->As<nmpc::NmpcSpec>().R_du =
            s.controller->As<nmpc::NmpcSpec>().R;  // 0.1, as R
      if (with) s.controller->As<nmpc::NmpcSpec>().R_du.values *= 50.0;
      const fs::path dir = FreshDir(std::string("rdu_") + method + std::to_string(with));
      REQUIRE(nmpc::RunScenario(s, {dir.string(), false, {}}).ok);
      const Csv csv = ReadCsv(dir / "trajectory.csv");
      const int u = csv.Column("tau");
      double sum = 0.0;
      for (std::size_t k = 1; k < csv.rows.size(); ++k)
        sum += std::abs(csv.rows[k][u] - csv.rows[k - 1][u]);
      increments[with] = sum;
      fs::remove_all(dir);
    }
    INFO("sum |u_k - u_k-1|: without " << increments[0] << ", with R_du " << increments[1]);
    CHECK(increments[1] < 0.7 * increments[0]);
  }
}

TEST_CASE("constraints, soft settings and R_du survive the resolved scenario", "[path][scenario]") {
  nmpc::Scenario s =
      nmpc::LoadScenario((kSource / "scenarios/planar_quadrotor_obstacle.yaml").string());
  s.trajopt->constraints.push_back({"u1 - u2", -2.0, 2.0, nmpc::SoftSpec{5.0, "l2"}});
  s.trajopt->x_lower.is_set = true;
  s.trajopt->x_lower.values = Eigen::VectorXd::Constant(1, -3.0);
  s.trajopt->x_bounds_soft = nmpc::SoftSpec{100.0, "l1"};
  const std::string yaml = nmpc::WriteScenarioYaml(s);
  const nmpc::Scenario back = nmpc::LoadScenarioFromString(yaml, "resolved.yaml");
  REQUIRE(back.trajopt->constraints.size() == 2);
  const nmpc::ConstraintSpec& c = back.trajopt->constraints[1];
  CHECK(c.expr == "u1 - u2");
  CHECK(*c.lower == -2.0);
  CHECK(*c.upper == 2.0);
  REQUIRE(c.soft);
  CHECK(c.soft->weight == 5.0);
  CHECK(c.soft->penalty == "l2");
  CHECK_FALSE(back.trajopt->constraints[0].upper);
  CHECK_FALSE(back.trajopt->constraints[0].soft);
  REQUIRE(back.trajopt->x_bounds_soft);
  CHECK(back.trajopt->x_bounds_soft->weight == 100.0);
  REQUIRE(back.trajopt->R_du.is_set);
  CHECK(back.trajopt->R_du.values(0, 0) == 0.1);
}

TEST_CASE("x_bounds_soft turns the state bounds into soft path rows", "[path]") {
  nmpc::Scenario s = nmpc::LoadScenario((kSource / "scenarios/pendulum_nmpc_dt.yaml").string());
  auto plant = nmpc::MakePlant("pendulum");
  nmpc::NmpcSpec n = s.controller->As<nmpc::NmpcSpec>();
  nmpc::OptimalControlProblem hard = nmpc::MakeOptimalControlProblem(n, *plant, n.dt);
  CHECK_FALSE(hard.path_constraints);
  n.x_bounds_soft = nmpc::SoftSpec{50.0, "l1"};
  nmpc::OptimalControlProblem soft = nmpc::MakeOptimalControlProblem(n, *plant, n.dt);
  REQUIRE(soft.path_constraints);
  CHECK(soft.path_constraints->size() == 2);  // theta and omega, both bounded both ways
  CHECK(soft.x_lower.size() == 0);            // no variable bounds: the rows impose them
  CHECK(soft.x_upper.size() == 0);
  auto tr = nmpc::MakeTranscription("direct_transcription", soft);
  // Knots 1..N, two rows each, two l1 slacks per row (lower and upper).
  CHECK(tr->num_path_rows() == 2 * n.N);
  CHECK(tr->num_slacks() == 4 * n.N);
  Eigen::VectorXd lo, up;
  tr->ConstraintBounds(&lo, &up);
  CHECK(lo(tr->path_row_offset()) == Approx(-M_PI / 2));
  CHECK(up(tr->path_row_offset() + 1) == 5.0);
}
