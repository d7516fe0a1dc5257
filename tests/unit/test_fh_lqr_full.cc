// The reference's finite-horizon LQR in full (issue 16, item 6): the cross
// weight N, desired xd(t), ud(t) other than the nominal, and time-varying
// Q(t), R(t), each against an independent computation: the closed-form
// (Hamiltonian exponential) Riccati solution, and a dense discrete-time LQ
// solution by dynamic programming on a fine grid.
#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <unsupported/Eigen/MatrixFunctions>

#include "nmpc_sim/controllers/finite_horizon_lqr_controller.h"
#include "nmpc_sim/lqr/riccati.h"
#include "nmpc_sim/models/equations_plant.h"
#include "test_support.h"

using namespace nmpc;
using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace fs = std::filesystem;

namespace {
using nmpc_test::ReadText;
using nmpc_test::RunBinary;

double MaxAbs(const MatrixXd& M) { return M.cwiseAbs().maxCoeff(); }

// p' = v, v' = u (A = [0 1; 0 0], B = [0; 1]).
std::shared_ptr<const Plant> DoubleIntegrator() {
  EquationsSpec s;
  s.states = {"p", "v"};
  s.controls = {"u"};
  s.equations = {{"p", "v"}, {"v", "u"}};
  return std::make_shared<EquationsPlant>(s);
}

std::shared_ptr<const NominalTrajectory> Origin() {
  return std::make_shared<NominalTrajectory>(VectorXd::Zero(1), MatrixXd::Zero(1, 2),
                                             MatrixXd::Zero(1, 1));
}

// xd(t) = [sin 2t, 2 cos 2t], ud(t) = 0.5 t.
class Desired final : public Reference {
 public:
  int num_states() const override { return 2; }
  int num_controls() const override { return 1; }
  bool has_state() const override { return true; }
  bool has_control() const override { return true; }
  void State(double t, VectorXd* x) const override {
    x->resize(2);
    *x << std::sin(2 * t), 2 * std::cos(2 * t);
  }
  void Control(double t, VectorXd* u) const override { *u = VectorXd::Constant(1, 0.5 * t); }
};

fs::path FreshDir(const std::string& name) { return nmpc_test::FreshDir("nmpc_sim_fhlqr_", name); }

}  // namespace

TEST_CASE("FH-LQR with a cross weight N matches the closed-form Riccati solution",
          "[lqr][fh_lqr]") {
  // -dS/dt = Q + SA + A'S - (SB + N) R^-1 (B'S + N') is, with
  // At = A - B R^-1 N' and Qt = Q - N R^-1 N', the N-free equation in (At, Qt):
  // S(t) = Y X^-1, [X; Y](t) = exp(H (t - tf)) [I; Qf], H = [At -B R^-1 B'; -Qt -At'].
  const auto plant = DoubleIntegrator();
  MatrixXd A(2, 2), B(2, 1), Q(2, 2), R(1, 1), N(2, 1), Qf(2, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  Q << 2, 0.3, 0.3, 1;
  R << 0.5;
  N << 0.4, -0.2;
  Qf << 3, 0, 0, 1;
  FiniteHorizonLqrProblem problem;
  problem.t0 = 0.0;
  problem.tf = 3.0;
  problem.nominal = Origin();
  problem.Q = FiniteHorizonLqrProblem::Constant(Q);
  problem.R = FiniteHorizonLqrProblem::Constant(R);
  problem.N = FiniteHorizonLqrProblem::Constant(N);
  problem.Qf = Qf;
  FiniteHorizonLqrOptions options;
  options.relative_tolerance = options.absolute_tolerance = 1e-10;
  FiniteHorizonLqrController fh(plant, problem, options);
  const MatrixXd Rinv = R.inverse();
  const MatrixXd At = A - B * Rinv * N.transpose(), Qt = Q - N * Rinv * N.transpose();
  MatrixXd H(4, 4);
  H << At, -B * Rinv * B.transpose(), -Qt, -At.transpose();
  double worst_S = 0, worst_K = 0;
  for (double t : {0.0, 0.4, 1.1, 2.0, 2.9, 3.0}) {
    MatrixXd XY0(4, 2);
    XY0 << MatrixXd::Identity(2, 2), Qf;
    const MatrixXd XY = (H * (t - problem.tf)).exp() * XY0;
    const MatrixXd S_exact = XY.bottomRows(2) * XY.topRows(2).inverse();
    MatrixXd S;
    VectorXd s;
    fh.CostToGo(t, &S, &s);
    worst_S = std::max(worst_S, MaxAbs(S - S_exact) / MaxAbs(S_exact));
    const MatrixXd K_exact = Rinv * (N.transpose() + B.transpose() * S_exact);
    worst_K = std::max(worst_K, MaxAbs(fh.Gain(t) - K_exact) / MaxAbs(K_exact));
  }
  INFO("worst relative S error " << worst_S << ", K error " << worst_K);
  CHECK(worst_S < 1e-8);
  CHECK(worst_K < 1e-8);
  // N matters: the N-free solution is far from it.
  problem.N = nullptr;
  FiniteHorizonLqrController plain(plant, problem, options);
  CHECK(MaxAbs(plain.Gain(0.0) - fh.Gain(0.0)) > 0.1);
  // Far from tf the gain is the CARE's with the same cross term.
  problem.N = FiniteHorizonLqrProblem::Constant(N);
  problem.tf = 40.0;
  FiniteHorizonLqrController long_horizon(plant, problem, options);
  const RiccatiSolution care = SolveContinuousAlgebraicRiccatiEquation(A, B, Q, R, N);
  CHECK(MaxAbs(long_horizon.Gain(0.0) - care.K) < 1e-7);
}

TEST_CASE(
    "FH-LQR with desired xd(t), ud(t), N and time-varying Q(t), R(t) matches a discrete LQ "
    "solution",
    "[lqr][fh_lqr]") {
  const auto plant = DoubleIntegrator();
  const double T = 2.0;
  MatrixXd N(2, 1), Qf(2, 2);
  N << 0.1, 0.05;
  Qf << 2, 0, 0, 1;
  const TimeVaryingMatrix Q = [](double t) {
    MatrixXd M(2, 2);
    M << 1 + t, 0.2, 0.2, 0.5;
    return M;
  };
  const TimeVaryingMatrix R = [](double t) {
    return MatrixXd::Constant(1, 1, 0.2 + 0.1 * std::sin(t));
  };
  const auto desired = std::make_shared<Desired>();
  FiniteHorizonLqrProblem problem;
  problem.t0 = 0.0;
  problem.tf = T;
  problem.nominal = Origin();
  problem.desired = desired;
  problem.Q = Q;
  problem.R = R;
  problem.N = FiniteHorizonLqrProblem::Constant(N);
  problem.Qf = Qf;
  FiniteHorizonLqrOptions options;
  options.relative_tolerance = options.absolute_tolerance = 1e-10;
  FiniteHorizonLqrController fh(plant, problem, options);

  // Independent: x_{k+1} = Ad x_k + Bd u_k (exact ZOH), cost sum_k h l(t_k + h/2)
  // + terminal, by the backward recursion of V_k(x) = x'P_k x + 2 p_k'x + c.
  const int K = 8000;
  const double h = T / K;
  MatrixXd A(2, 2), B(2, 1), Ad, Bd;
  A << 0, 1, 0, 0;
  B << 0, 1;
  DiscretizeZeroOrderHold(A, B, h, &Ad, &Bd);
  VectorXd xd, ud;
  desired->State(T, &xd);
  MatrixXd P = Qf;
  VectorXd p = -Qf * xd;
  MatrixXd G, Hx;
  VectorXd g;
  for (int k = K - 1; k >= 0; --k) {
    const double tm = (k + 0.5) * h;
    desired->State(tm, &xd);
    desired->Control(tm, &ud);
    const MatrixXd Qk = Q(tm), Rk = R(tm);
    const VectorXd qx = h * (-Qk * xd - N * ud), ru = h * (-Rk * ud - N.transpose() * xd);
    G = h * Rk + Bd.transpose() * P * Bd;
    Hx = h * N.transpose() + Bd.transpose() * P * Ad;
    g = ru + Bd.transpose() * p;
    const MatrixXd Ginv = G.inverse();
    const MatrixXd P_new = h * Qk + Ad.transpose() * P * Ad - Hx.transpose() * Ginv * Hx;
    p = qx + Ad.transpose() * p - Hx.transpose() * Ginv * g;
    P = 0.5 * (P_new + P_new.transpose());
  }
  MatrixXd S;
  VectorXd s;
  fh.CostToGo(0.0, &S, &s);
  INFO("S(0) " << S << "\nP_0 " << P << "\ns(0) " << s.transpose() << "\np_0 " << p.transpose());
  CHECK(MaxAbs(S - P) < 2e-3 * MaxAbs(P));
  CHECK((s - p).cwiseAbs().maxCoeff() < 2e-3 * p.cwiseAbs().maxCoeff());
  for (const VectorXd& x :
       {VectorXd(VectorXd::Zero(2)), VectorXd((VectorXd(2) << 0.7, -0.3).finished())}) {
    VectorXd u;
    fh.Compute(0.0, x, &u);
    const VectorXd u_discrete = -G.inverse() * (Hx * x + g);
    INFO("x " << x.transpose() << ": u " << u(0) << ", discrete " << u_discrete(0));
    CHECK(std::abs(u(0) - u_discrete(0)) < 2e-3 * std::max(1.0, std::abs(u_discrete(0))));
  }
  // Each ingredient matters: without the desired trajectory the law at x = 0 is 0.
  problem.desired = nullptr;
  FiniteHorizonLqrController no_desired(plant, problem, options);
  VectorXd u0;
  no_desired.Compute(0.0, VectorXd::Zero(2), &u0);
  CHECK(u0(0) == 0.0);
}

TEST_CASE("finite_horizon_lqr scenario: N, desired_file and weights_file", "[lqr][fh_lqr][e2e]") {
  // The planar quadrotor regulator of the shipped scenario, told to hover at
  // x = 1, y = 0.5 instead of the nominal's origin (desired_file), with a
  // position weight that grows towards the end (weights_file) and a cross term.
  const fs::path dir = FreshDir("scenario");
  fs::create_directories(dir);
  std::ofstream(dir / "desired.csv")
      << "t,x,y,theta,dx,dy,dtheta\n0,1,0.5,0,0,0,0\n10,1,0.5,0,0,0,0\n";
  std::ofstream(dir / "weights.csv") << "t,Q_x,Q_y,R_u1\n0,10,10,0.1\n10,40,40,0.2\n";
  const std::string base =
      "name: fh\n"
      "plant: {type: planar_quadrotor, x0: [0, 0, 0, 0, 0, 0]}\n"
      "reference: {type: constant, state: 0, control: [4.905, 4.905]}\n"
      "controller:\n"
      "  type: finite_horizon_lqr\n"
      "  Q: [10, 10, 10, 1, 1, 0.08]\n"
      "  R: [[0.1, 0.05], [0.05, 0.1]]\n"
      "  tf: 10\n"
      "  nominal_interpolation: linear\n";
  std::ofstream(dir / "full.yaml") << base
                                   << "  N: [[0.1, 0.1], [0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]\n"
                                      "  desired_file: desired.csv\n"
                                      "  weights_file: weights.csv\n"
                                      "simulation: {t_end: 8}\n";
  std::ofstream(dir / "plain.yaml") << base << "simulation: {t_end: 8}\n";
  const fs::path full = dir / "full_out", plain = dir / "plain_out";
  REQUIRE(RunBinary("run " + (dir / "full.yaml").string() + " -o " + full.string()) == 0);
  REQUIRE(RunBinary("run " + (dir / "plain.yaml").string() + " -o " + plain.string()) == 0);
  const auto a = nlohmann::json::parse(ReadText(full / "summary.json"));
  const auto b = nlohmann::json::parse(ReadText(plain / "summary.json"));
  // The plain regulator stays at the origin; the full one flies to the desired hover.
  CHECK(std::abs(b["final_state"]["x"].get<double>()) < 1e-9);
  CHECK(std::abs(a["final_state"]["x"].get<double>() - 1.0) < 0.05);
  CHECK(std::abs(a["final_state"]["y"].get<double>() - 0.5) < 0.05);
  // The resolved scenario keeps the keys and reruns byte-identically.
  const std::string resolved = ReadText(full / "scenario.resolved.yaml");
  CHECK(resolved.find("desired_file") != std::string::npos);
  CHECK(resolved.find("weights_file") != std::string::npos);
  const fs::path rerun = dir / "rerun_out";
  REQUIRE(RunBinary("run " + (full / "scenario.resolved.yaml").string() + " -o " +
                    rerun.string()) == 0);
  CHECK(ReadText(rerun / "trajectory.csv") == ReadText(full / "trajectory.csv"));
}
