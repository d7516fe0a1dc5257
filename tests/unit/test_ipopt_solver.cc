// IpoptSolver: the reference's pendulum NMPC problems (spec 7.1) solve with
// Solve_Succeeded, options are checked by Ipopt's registry, the banner never
// prints, and warm starts reuse the application. Time limits are per solve,
// non-finite evaluations stop the solve, unloadable linear solvers are
// refused, and the library leaves Ipopt's clock alone.
#include <sys/resource.h>
#include <time.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "nmpc_sim/models/autodiff_plant.h"
#include "nmpc_sim/models/pendulum.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/solvers/ipopt_solver.h"
#include "nmpc_sim/solvers/linear_solver_probe.h"

// libipopt's clock (IpUtils.hpp; Number is double).
namespace Ipopt {
double CpuTime();
}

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

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double UserCpuSeconds() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_utime.tv_sec + 1e-6 * r.ru_utime.tv_usec;
}

// Spends `seconds` of this process's CPU time.
void BurnCpu(double seconds) {
  const double until = ProcessCpuSeconds() + seconds;
  volatile double sink = 0.0;
  while (ProcessCpuSeconds() < until)
    for (int i = 0; i < 10000; ++i) sink = sink + std::sqrt(static_cast<double>(i));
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

TEST_CASE("Ipopt max_cpu_time limits each solve, not the application's total", "[ipopt][limits]") {
  // Ipopt 3.11 measures its own max_cpu_time from the application's first
  // solve: after 0.3 s of CPU spent between two solves, a limit of 0.2 s
  // would stop the second (quick) solve at once. Per solve, it does not.
  auto plant = MakePlant("pendulum");
  for (const bool via_options_map : {false, true}) {
    INFO("via options map: " << via_options_map);
    auto tr = MakeTranscription("direct_transcription", PendulumProblem(*plant, true));
    IpoptSolver::Options o;
    if (via_options_map) o.options["max_cpu_time"] = 0.2;
    else o.max_cpu_time = 0.2;
    IpoptSolver solver(tr.get(), o);
    tr->SetProblemData(0.0, Eigen::Vector2d(1, 0), Eigen::MatrixXd::Zero(6, 2),
                       Eigen::MatrixXd::Zero(5, 1));
    const Eigen::VectorXd zeros = Eigen::VectorXd::Zero(tr->num_variables());
    const IpoptSolver::Summary first = solver.Solve(zeros);
    INFO(first.BriefReport());
    REQUIRE(first.success);
    BurnCpu(0.3);
    const IpoptSolver::Summary second = solver.Solve(zeros);
    INFO(second.BriefReport());
    CHECK(second.status == "Solve_Succeeded");
    CHECK(second.iterations == first.iterations);
  }
}

TEST_CASE("Ipopt time limits stop a solve with their own status and keep the iterate",
          "[ipopt][limits]") {
  auto plant = MakePlant("pendulum");
  auto tr = MakeTranscription("direct_transcription", PendulumProblem(*plant, true));
  tr->SetProblemData(0.0, Eigen::Vector2d(1, 0), Eigen::MatrixXd::Zero(6, 2),
                     Eigen::MatrixXd::Zero(5, 1));
  const Eigen::VectorXd zeros = Eigen::VectorXd::Zero(tr->num_variables());
  SECTION("CPU") {
    IpoptSolver::Options o;
    o.max_cpu_time = 1e-9;
    IpoptSolver solver(tr.get(), o);
    for (int k = 0; k < 2; ++k) {
      const IpoptSolver::Summary s = solver.Solve(zeros);
      CHECK(s.status == "Maximum_CpuTime_Exceeded");
      CHECK_FALSE(s.success);
      CHECK(s.has_iterate);
      CHECK(solver.solution().allFinite());
    }
  }
  SECTION("wall") {
    IpoptSolver::Options o;
    o.max_wall_time = 1e-9;
    IpoptSolver solver(tr.get(), o);
    const IpoptSolver::Summary s = solver.Solve(zeros);
    CHECK(s.status == "Maximum_WallTime_Exceeded");
    CHECK_FALSE(s.success);
    CHECK(s.has_iterate);
    CHECK(s.iterations == 0);
  }
  SECTION("a negative or non-finite wall limit is refused") {
    IpoptSolver::Options o;
    std::string error;
    o.max_wall_time = -1.0;
    CHECK_FALSE(o.IsValid(&error));
    o.max_wall_time = INFINITY;
    CHECK_FALSE(o.IsValid(&error));
  }
}

TEST_CASE("Ipopt: a non-finite evaluation stops the solve instead of reaching the linear solver",
          "[ipopt][nonfinite]") {
  // A pendulum of length 1e-300: g / L and 1 / (m L^2) overflow, so the
  // dynamics (constraints), their Jacobian and Hessian are +-inf or NaN.
  for (const std::string method : {"direct_transcription", "direct_shooting", "hermite_simpson"}) {
    INFO(method);
    auto plant = MakePlant("pendulum", {{"L", 1e-300}});
    auto tr = MakeTranscription(method, PendulumProblem(*plant, method != "direct_shooting"));
    IpoptSolver solver(tr.get(), IpoptSolver::Options());
    tr->SetProblemData(0.0, Eigen::Vector2d(1, 0), Eigen::MatrixXd::Zero(6, 2),
                       Eigen::MatrixXd::Zero(tr->num_control_reference_rows(), 1));
    const IpoptSolver::Summary s = solver.Solve(Eigen::VectorXd::Zero(tr->num_variables()));
    INFO(s.BriefReport());
    CHECK_FALSE(s.success);
  }
}

TEST_CASE("Ipopt linear solvers that cannot be loaded are refused", "[ipopt][linear_solver]") {
  std::string error;
  CHECK(nmpc::LinearSolverLoads("mumps", &error));
  // Debian's build has no HSL library (libhsl.so). ma97 is the one whose
  // trial solve would end the process (Ipopt 3.11's stub calls exit).
  for (const std::string name : {"ma27", "ma57", "ma77", "ma86", "ma97", "pardiso", "wsmp"}) {
    INFO(name);
    REQUIRE_FALSE(nmpc::LinearSolverLoads(name, &error));
    CHECK_THAT(error, Catch::Contains("cannot load linear solver '" + name + "'"));
    CHECK_THAT(error, Catch::EndsWith("expected mumps"));
    // Why: the HSL library is missing, or this Ipopt was built without it.
    CHECK_THAT(error, Catch::Contains(name[0] == 'm' ? "libhsl.so" : "Invalid_Option"));
  }
  IpoptSolver::Options o;
  o.linear_solver = "ma27";
  CHECK_FALSE(o.IsValid(&error));
  o.linear_solver = "mumps";
  o.options["linear_solver"] = std::string("ma57");
  CHECK_FALSE(o.IsValid(&error));
  CHECK_THAT(error, Catch::Contains("'ma57'"));
}

TEST_CASE("the library leaves Ipopt's clock alone", "[ipopt][clock]") {
  // libipopt's CpuTime is the process's user CPU time (getrusage); the
  // nmpc-sim executable replaces it with the monotonic clock
  // (apps/nmpc-sim/ipopt_clock.cc), a program linking the library does not.
  const double before = UserCpuSeconds();
  const double ipopt = Ipopt::CpuTime();
  const double after = UserCpuSeconds();
  CHECK(ipopt >= before - 0.02);
  CHECK(ipopt <= after + 0.02);
}

TEST_CASE(
    "Ipopt is never handed NaN or Inf: a callback that produces one reports an evaluation error",
    "[ipopt][harden]") {
  // A pendulum with a massless bob (built around the factory's range check):
  // omega' = tau / (m L^2) is Inf or NaN at every point, in the constraints,
  // their Jacobian and the Lagrangian's Hessian.
  for (const double mass : {0.0, 1e-310}) {
    INFO("m = " << mass);
    nmpc::PendulumParameters p;
    p.m = mass;
    const nmpc::AutoDiffPlant<nmpc::PendulumModel> plant(p);
    for (const std::string method :
         {"direct_transcription", "direct_shooting", "hermite_simpson"}) {
      INFO(method);
      auto tr = MakeTranscription(method, PendulumProblem(plant, false));
      IpoptSolver solver(tr.get(), IpoptSolver::Options());
      tr->SetProblemData(0.0, Eigen::Vector2d(1, 0), Eigen::MatrixXd::Zero(6, 2),
                         Eigen::MatrixXd::Zero(tr->num_control_reference_rows(), 1));
      const IpoptSolver::Summary s =
          solver.Solve(Eigen::VectorXd::Constant(tr->num_variables(), 0.5));
      CHECK_FALSE(s.success);
      CHECK(s.status == "Invalid_Number_Detected");
      CHECK(s.nonfinite_evaluations > 0);
      CHECK_THAT(s.BriefReport(), Catch::Contains("non-finite evaluations refused"));
    }
  }
}
