// IpoptSolver: the reference's pendulum NMPC problems (spec 7.1) solve with
// Solve_Succeeded, options are checked by Ipopt's registry, the banner never
// prints, and warm starts reuse the application.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/ocp/make_transcription.h"
#include "nmpc_sim/solvers/ipopt_solver.h"

using nmpc::IpoptSolver;
using nmpc::MakePlant;
using nmpc::MakeTranscription;
using nmpc::OptimalControlProblem;

namespace {

OptimalControlProblem PendulumProblem(const nmpc::Plant& plant, bool state_bounds) {
  OptimalControlProblem p;
  p.plant = &plant;
  p.N = 5;
  p.nh = 2;
  p.dt = 0.1;
  p.Q = Eigen::MatrixXd::Identity(2, 2);
  p.QN = p.Q;
  p.R = 0.1 * Eigen::MatrixXd::Identity(1, 1);
  if (state_bounds) {
    p.x_lower = Eigen::Vector2d(-M_PI / 2, -5);
    p.x_upper = Eigen::Vector2d(M_PI / 2, 5);
  }
  p.u_lower = Eigen::VectorXd::Constant(1, -10);
  p.u_upper = Eigen::VectorXd::Constant(1, 10);
  return p;
}

double MaxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// Captures everything written to file descriptor 1 while `body` runs.
template <typename F>
std::string CaptureStdout(F body) {
  std::fflush(stdout);
  char path[] = "/tmp/nmpc_ipopt_stdout_XXXXXX";
  const int fd = mkstemp(path);
  const int saved = dup(1);
  dup2(fd, 1);
  body();
  std::fflush(stdout);
  dup2(saved, 1);
  close(saved);
  close(fd);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::remove(path);
  return ss.str();
}

}  // namespace

TEST_CASE("Ipopt solves the reference's pendulum NMPC problems", "[ipopt]") {
  auto plant = MakePlant("pendulum");
  for (const std::string method : {"direct_transcription", "direct_shooting", "hermite_simpson"}) {
    INFO(method);
    auto tr = MakeTranscription(method, PendulumProblem(*plant, method != "direct_shooting"));
    IpoptSolver solver(tr.get(), IpoptSolver::Options());
    // Two samples, as the reference's 0 -> 0.2 s closed loop (t = 0, 0.1), cold
    // from zeros like the reference.
    Eigen::VectorXd x0 = Eigen::Vector2d(1, 0);
    for (int sample = 0; sample < 2; ++sample) {
      tr->SetProblemData(0.1 * sample, x0, Eigen::MatrixXd::Zero(6, 2),
                         Eigen::MatrixXd::Zero(tr->num_control_reference_rows(), 1));
      IpoptSolver::Summary s;
      const std::string out =
          CaptureStdout([&] { s = solver.Solve(Eigen::VectorXd::Zero(tr->num_variables())); });
      INFO(s.BriefReport());
      CHECK(out.empty());
      CHECK(s.status == "Solve_Succeeded");
      CHECK(s.success);
      CHECK(s.iterations > 0);
      CHECK(s.constraint_violation < 1e-8);
      CHECK(s.eval_wall_s <= s.solve_wall_s);
      CHECK(std::isfinite(s.objective));
      Eigen::VectorXd c(tr->num_constraints());
      tr->Constraints(solver.solution(), c);
      CHECK(MaxAbs(c) < 1e-8);
      const Eigen::VectorXd u0 = tr->FirstControl(solver.solution());
      CHECK(std::abs(u0(0)) <= 10.0 + 1e-9);
      // Advance the state with the plan's first interval.
      Eigen::MatrixXd X, U;
      tr->Extract(solver.solution(), &X, &U);
      x0 = X.row(1).transpose();
    }
  }
}

TEST_CASE("Ipopt solves the reference's Hermite-Simpson trajectory optimisation", "[ipopt]") {
  auto plant = MakePlant("pendulum");
  OptimalControlProblem p = PendulumProblem(*plant, true);
  p.dt = 0.2 / 5;
  auto tr = MakeTranscription("hermite_simpson", p);
  IpoptSolver solver(tr.get(), IpoptSolver::Options());
  tr->SetProblemData(0.0, Eigen::Vector2d(1, 0), Eigen::MatrixXd::Zero(6, 2),
                     Eigen::MatrixXd::Zero(6, 1));
  const Eigen::VectorXd z0 = tr->MakeGuess(
      Eigen::MatrixXd(Eigen::RowVector2d(1, 0).replicate(6, 1)), Eigen::MatrixXd::Zero(6, 1));
  const IpoptSolver::Summary s = solver.Solve(z0);
  INFO(s.BriefReport());
  CHECK(s.status == "Solve_Succeeded");
}

TEST_CASE("Ipopt options are checked against Ipopt's registry", "[ipopt]") {
  IpoptSolver::Options o;
  std::string error;
  REQUIRE(o.IsValid(&error));
  o.options["no_such_option"] = 3;
  REQUIRE_FALSE(o.IsValid(&error));
  CHECK(error == "unknown Ipopt option 'no_such_option'");
  o.options.clear();
  o.options["mu_strategy"] = std::string("sometimes");
  REQUIRE_FALSE(o.IsValid(&error));
  CHECK(error.find("mu_strategy") != std::string::npos);
  o.options.clear();
  o.options["max_iter"] = std::string("12.5");
  REQUIRE_FALSE(o.IsValid(&error));
  o.options.clear();
  o.options["tol"] = -1.0;
  REQUIRE_FALSE(o.IsValid(&error));
  o.options.clear();
  // Strings are converted to the registered type; ints are accepted for numbers.
  o.options["bound_push"] = std::string("1e-4");
  o.options["acceptable_iter"] = std::string("10");
  o.options["mu_init"] = 1;
  o.options["max_iter"] = 50.0;
  o.options["hessian_approximation"] = std::string("exact");
  CHECK(o.IsValid(&error));
  auto plant = MakePlant("pendulum");
  auto tr = MakeTranscription("direct_shooting", PendulumProblem(*plant, false));
  o.options["linear_solver"] = std::string("no_such_solver");
  CHECK_THROWS_AS(IpoptSolver(tr.get(), o), std::invalid_argument);
}

TEST_CASE("Ipopt warm start with multipliers reuses the application", "[ipopt]") {
  auto plant = MakePlant("pendulum");
  for (const std::string method : {"direct_transcription", "hermite_simpson", "direct_shooting"}) {
    INFO(method);
    auto tr = MakeTranscription(method, PendulumProblem(*plant, method != "direct_shooting"));
    IpoptSolver solver(tr.get(), IpoptSolver::Options());
    tr->SetProblemData(0.0, Eigen::Vector2d(1, 0), Eigen::MatrixXd::Zero(6, 2),
                       Eigen::MatrixXd::Zero(tr->num_control_reference_rows(), 1));
    const IpoptSolver::Summary cold = solver.Solve(Eigen::VectorXd::Zero(tr->num_variables()));
    REQUIRE(cold.success);
    const Eigen::VectorXd z = solver.solution();
    const IpoptSolver::Multipliers mult = solver.multipliers();
    // Re-solving the same problem from its own primal-dual solution.
    const IpoptSolver::Summary warm = solver.Solve(z, &mult);
    INFO(cold.BriefReport() << " / " << warm.BriefReport());
    CHECK(warm.success);
    CHECK(warm.warm_started);
    CHECK(warm.iterations < cold.iterations);
    CHECK(warm.iterations <= 3);
    CHECK(MaxAbs(solver.solution() - z) < 1e-6);
  }
}

TEST_CASE("Ipopt failure is reported, not thrown", "[ipopt]") {
  auto plant = MakePlant("pendulum");
  auto tr = MakeTranscription("direct_transcription", PendulumProblem(*plant, true));
  IpoptSolver::Options o;
  o.max_iter = 1;
  IpoptSolver solver(tr.get(), o);
  tr->SetProblemData(0.0, Eigen::Vector2d(1, 0), Eigen::MatrixXd::Zero(6, 2),
                     Eigen::MatrixXd::Zero(5, 1));
  const IpoptSolver::Summary s = solver.Solve(Eigen::VectorXd::Zero(tr->num_variables()));
  CHECK(s.status == "Maximum_Iterations_Exceeded");
  CHECK_FALSE(s.success);
  CHECK(s.iterations == 1);
  CHECK(solver.solution().allFinite());
  CHECK(s.BriefReport().find("Maximum_Iterations_Exceeded") != std::string::npos);
}
