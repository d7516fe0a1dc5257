// LQR family: CARE / DARE solvers against the spec's planar-quadrotor gain
// (section 10) and their own Riccati equations, ZOH discretization against a
// tight numerical integration, the nominal trajectory's interpolants, the
// finite-horizon LQR's Riccati ODE against the CARE, and the spec's three
// planar-quadrotor closed loops (section 7.2).
#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>
#include <boost/numeric/odeint.hpp>
#include <catch2/catch.hpp>
#include <unsupported/Eigen/MatrixFunctions>

#include "nmpc_sim/controllers/finite_horizon_lqr_controller.h"
#include "nmpc_sim/controllers/lqr_controller.h"
#include "nmpc_sim/lqr/riccati.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/references/nominal_trajectory.h"
#include "nmpc_sim/simulation/simulator.h"

namespace {

namespace odeint = boost::numeric::odeint;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using nmpc::Controller;
using nmpc::FiniteHorizonLqrController;
using nmpc::FiniteHorizonLqrOptions;
using nmpc::FiniteHorizonLqrProblem;
using nmpc::LqrController;
using nmpc::LqrControllerOptions;
using nmpc::MakePlant;
using nmpc::NominalControl;
using nmpc::NominalInterpolation;
using nmpc::NominalTrajectory;
using nmpc::Plant;
using nmpc::RiccatiSolution;

VectorXd Vec(std::initializer_list<double> v) {
  VectorXd out(v.size());
  int i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

double MaxAbs(const MatrixXd& m) { return m.size() ? m.cwiseAbs().maxCoeff() : 0.0; }

// The spec's section 7.2 test setup.
const double kPi = 3.14159265358979323846;
VectorXd QuadrotorUeq() { return Vec({4.905, 4.905}); }
MatrixXd QuadrotorQ() { return Vec({10.0, 10.0, 10.0, 1.0, 1.0, 0.5 / (2.0 * kPi)}).asDiagonal(); }
MatrixXd QuadrotorR() {
  MatrixXd R(2, 2);
  R << 0.1, 0.05, 0.05, 0.1;
  return R;
}
VectorXd QuadrotorX0() { return Vec({1.5, 1.5, kPi / 4.0, 0.5, 0.5, 0.5}); }

// The spec's section 10 CARE gain.
MatrixXd SpecGain() {
  MatrixXd K(2, 6);
  K << -10, 5.773502691896, 39.780889960471, -9.544775106079, 3.017753473236, 8.964237537928, 10,
      5.773502691896, -39.780889960471, 9.544775106079, 3.017753473236, -8.964237537928;
  return K;
}

std::vector<double> ToStd(const VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}
VectorXd FromStd(const std::vector<double>& v) {
  return Eigen::Map<const VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// Test-local closed-loop integration (Dormand-Prince 5(4), rtol 1e-6,
// atol 1e-8 like the reference simulator). A continuous controller is
// evaluated inside the right-hand side; a sampled one at t0 + k dt with its
// output held in between (the integrator restarts at every sample).
VectorXd SimulateClosedLoop(const Plant& plant, Controller& controller, const VectorXd& x0,
                            double t0, double t_end) {
  std::vector<double> x = ToStd(x0);
  const double dt = controller.sample_period();
  VectorXd u;
  const auto ws = plant.MakeWorkspace();
  auto rhs = [&](const std::vector<double>& s, std::vector<double>& ds, double t) {
    const VectorXd xs = FromStd(s);
    if (dt == 0.0) controller.Compute(t, xs, &u);
    VectorXd f;
    plant.Dynamics(*ws, xs, u, t, &f);
    ds = ToStd(f);
  };
  auto integrate = [&](double a, double b) {
    odeint::integrate_adaptive(
        odeint::make_controlled(1e-8, 1e-6, odeint::runge_kutta_dopri5<std::vector<double>>()), rhs,
        x, a, b, 1e-4);
  };
  if (dt == 0.0) {
    integrate(t0, t_end);
  } else {
    const int samples = static_cast<int>(std::llround((t_end - t0) / dt));
    for (int k = 0; k < samples; ++k) {
      const double a = t0 + k * dt, b = t0 + (k + 1) * dt;
      controller.Compute(a, FromStd(x), &u);
      integrate(a, b);
    }
  }
  return FromStd(x);
}

// Sorted eigenvalues (by real part, then imaginary part) for comparisons.
std::vector<std::complex<double>> SortedEigenvalues(const MatrixXd& M) {
  const Eigen::VectorXcd e = M.eigenvalues();
  std::vector<std::complex<double>> v(e.data(), e.data() + e.size());
  std::sort(v.begin(), v.end(), [](auto a, auto b) {
    if (std::abs(a.real() - b.real()) > 1e-9) return a.real() < b.real();
    return a.imag() < b.imag();
  });
  return v;
}

// A small unstable, coupled test system with a cross term.
void CoupledSystem(MatrixXd* A, MatrixXd* B, MatrixXd* Q, MatrixXd* R, MatrixXd* N) {
  A->resize(4, 4);
  *A << 0.2, 1.0, 0.0, -0.3, -1.0, 0.1, 0.5, 0.0, 0.3, 0.0, 0.4, 1.2, 0.0, -0.7, 0.2, -0.5;
  B->resize(4, 2);
  *B << 1.0, 0.0, 0.0, 0.3, 0.5, 1.0, 0.0, -0.4;
  *Q = Vec({2.0, 1.0, 3.0, 0.5}).asDiagonal();
  R->resize(2, 2);
  *R << 1.0, 0.2, 0.2, 0.5;
  N->resize(4, 2);
  *N << 0.1, 0.0, 0.0, 0.2, -0.1, 0.1, 0.05, 0.0;
}

}  // namespace

TEST_CASE("CARE gain of the planar quadrotor matches the spec", "[lqr]") {
  auto plant = MakePlant("planar_quadrotor");
  LqrController lqr(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(), QuadrotorR());
  CHECK(lqr.type_name() == "lqr");
  CHECK(lqr.sample_period() == 0.0);
  // The linearization (spec section 7.2).
  MatrixXd A_expected = MatrixXd::Zero(6, 6), B_expected = MatrixXd::Zero(6, 2);
  A_expected(0, 3) = A_expected(1, 4) = A_expected(2, 5) = 1.0;
  A_expected(3, 2) = -9.81;
  B_expected.row(4) << 1.0, 1.0;
  B_expected.row(5) << 0.5, -0.5;
  CHECK(MaxAbs(lqr.A() - A_expected) < 1e-14);
  CHECK(MaxAbs(lqr.B() - B_expected) < 1e-14);

  const double gain_error = MaxAbs(lqr.K() - SpecGain());
  const double residual = lqr.riccati_solution().residual;
  const double residual_check = nmpc::ContinuousRiccatiResidual(lqr.A(), lqr.B(), QuadrotorQ(),
                                                                QuadrotorR(), MatrixXd(), lqr.S());
  INFO("K error " << gain_error << ", relative residual " << residual << " (recomputed "
                  << residual_check << "), iterations " << lqr.riccati_solution().iterations
                  << ", refinement steps " << lqr.riccati_solution().refinement_steps);
  CHECK(gain_error < 1e-9);
  CHECK(residual <= 1e-9);
  CHECK(residual_check <= 1e-9);
  CHECK(MaxAbs(lqr.S() - lqr.S().transpose()) == 0.0);
  CHECK(lqr.S().llt().info() == Eigen::Success);

  // Closed-loop eigenvalues -3.0178 +- 1.5621i, -2.6064 +- 1.1308i,
  // -1.8758 +- 2.9386i (spec section 10, 4-5 digits).
  const auto eig = SortedEigenvalues(lqr.A() - lqr.B() * lqr.K());
  const std::vector<std::complex<double>> expected = {{-3.0178, -1.5621}, {-3.0178, 1.5621},
                                                      {-2.6064, -1.1308}, {-2.6064, 1.1308},
                                                      {-1.8758, -2.9386}, {-1.8758, 2.9386}};
  REQUIRE(eig.size() == 6);
  for (int i = 0; i < 6; ++i) {
    INFO("eigenvalue " << i << ": " << eig[i] << " vs " << expected[i]);
    CHECK(std::abs(eig[i] - expected[i]) < 1e-4);
  }

  // u = u_eq - K (x - x_eq).
  VectorXd u;
  lqr.Compute(0.0, QuadrotorX0(), &u);
  CHECK(MaxAbs(u - (QuadrotorUeq() - lqr.K() * QuadrotorX0())) < 1e-14);
}

TEST_CASE("CARE with a cross term satisfies its Riccati equation", "[lqr]") {
  MatrixXd A, B, Q, R, N;
  CoupledSystem(&A, &B, &Q, &R, &N);
  const RiccatiSolution sol = nmpc::SolveContinuousAlgebraicRiccatiEquation(A, B, Q, R, N);
  INFO("relative residual " << sol.residual << ", iterations " << sol.iterations);
  CHECK(sol.residual <= 1e-9);
  CHECK(nmpc::ContinuousRiccatiResidual(A, B, Q, R, N, sol.S) <= 1e-9);
  CHECK(MaxAbs(sol.K - R.llt().solve(B.transpose() * sol.S + N.transpose())) < 1e-12);
  CHECK((A - B * sol.K).eigenvalues().real().maxCoeff() < 0.0);
  // The cross term matters: without it the solution differs.
  const RiccatiSolution plain = nmpc::SolveContinuousAlgebraicRiccatiEquation(A, B, Q, R);
  CHECK(MaxAbs(plain.S - sol.S) > 1e-3);
  // Residual of the raw equation, unnormalized, as an independent check.
  const MatrixXd SB_N = sol.S * B + N;
  const MatrixXd res =
      A.transpose() * sol.S + sol.S * A - SB_N * R.inverse() * SB_N.transpose() + Q;
  CHECK(MaxAbs(res) < 1e-11 * std::max(1.0, MaxAbs(sol.S)));
}

TEST_CASE("DARE solutions satisfy their Riccati equation", "[lqr]") {
  SECTION("planar quadrotor, ZOH 0.1 s") {
    auto plant = MakePlant("planar_quadrotor");
    LqrControllerOptions options;
    options.sample_period = 0.1;
    LqrController dlqr(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(), QuadrotorR(),
                       MatrixXd(), options);
    CHECK(dlqr.type_name() == "discrete_lqr");
    CHECK(dlqr.sample_period() == 0.1);
    const MatrixXd& Ad = dlqr.A_discrete();
    const MatrixXd& Bd = dlqr.B_discrete();
    const MatrixXd& S = dlqr.S();
    const MatrixXd R = QuadrotorR(), Q = QuadrotorQ();
    const double residual = nmpc::DiscreteRiccatiResidual(Ad, Bd, Q, R, MatrixXd(), S);
    INFO("DARE relative residual " << dlqr.riccati_solution().residual << " (recomputed "
                                   << residual << "), iterations "
                                   << dlqr.riccati_solution().iterations);
    CHECK(dlqr.riccati_solution().residual <= 1e-9);
    CHECK(residual <= 1e-9);
    // The gain is the DARE's K, and with it S = Q + K'RK + (A-BK)'S(A-BK).
    const MatrixXd K = (R + Bd.transpose() * S * Bd).ldlt().solve(Bd.transpose() * S * Ad);
    CHECK(MaxAbs(dlqr.K() - K) < 1e-9 * std::max(1.0, MaxAbs(K)));
    const MatrixXd Acl = Ad - Bd * dlqr.K();
    const MatrixXd joseph = Q + dlqr.K().transpose() * R * dlqr.K() + Acl.transpose() * S * Acl;
    CHECK(MaxAbs(joseph - S) / MaxAbs(S) < 1e-9);
    CHECK(Acl.eigenvalues().cwiseAbs().maxCoeff() < 1.0);
    // Independent check: the Riccati difference equation iterated to its fixed point.
    MatrixXd P = Q;
    for (int k = 0; k < 5000; ++k) {
      const MatrixXd L = Ad.transpose() * P * Bd;
      P = Q + Ad.transpose() * P * Ad -
          L * (R + Bd.transpose() * P * Bd).ldlt().solve(L.transpose());
      P = 0.5 * (P + P.transpose());
    }
    CHECK(MaxAbs(P - S) / MaxAbs(S) < 1e-9);
  }
  SECTION("coupled system with a cross term") {
    MatrixXd A, B, Q, R, N;
    CoupledSystem(&A, &B, &Q, &R, &N);
    MatrixXd Ad, Bd;
    nmpc::DiscretizeZeroOrderHold(A, B, 0.2, &Ad, &Bd);
    const RiccatiSolution sol = nmpc::SolveDiscreteAlgebraicRiccatiEquation(Ad, Bd, Q, R, N);
    INFO("relative residual " << sol.residual << ", iterations " << sol.iterations);
    CHECK(sol.residual <= 1e-9);
    CHECK(nmpc::DiscreteRiccatiResidual(Ad, Bd, Q, R, N, sol.S) <= 1e-9);
    const MatrixXd K =
        (R + Bd.transpose() * sol.S * Bd).ldlt().solve(Bd.transpose() * sol.S * Ad + N.transpose());
    CHECK(MaxAbs(sol.K - K) < 1e-10 * std::max(1.0, MaxAbs(K)));
    CHECK((Ad - Bd * sol.K).eigenvalues().cwiseAbs().maxCoeff() < 1.0);
  }
}

TEST_CASE("Riccati solvers reject bad problems with clear errors", "[lqr]") {
  // Mode 1 is unstable and uncontrollable.
  MatrixXd A(2, 2), B(2, 1), Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  A << 1.0, 0.0, 0.0, -1.0;
  B << 0.0, 1.0;
  CHECK_THROWS_AS(nmpc::SolveContinuousAlgebraicRiccatiEquation(A, B, Q, R), std::runtime_error);
  CHECK_THROWS_WITH(nmpc::SolveContinuousAlgebraicRiccatiEquation(A, B, Q, R),
                    Catch::Contains("stabiliz"));
  MatrixXd Ad(2, 2);
  Ad << 1.5, 0.0, 0.0, 0.5;
  CHECK_THROWS_AS(nmpc::SolveDiscreteAlgebraicRiccatiEquation(Ad, B, Q, R), std::runtime_error);
  CHECK_THROWS_WITH(nmpc::SolveDiscreteAlgebraicRiccatiEquation(Ad, B, Q, R),
                    Catch::Contains("stabiliz"));
  // R not positive definite.
  MatrixXd A2(2, 2);
  A2 << 0.0, 1.0, 0.0, 0.0;
  const MatrixXd R_bad = -MatrixXd::Identity(1, 1);
  CHECK_THROWS_WITH(nmpc::SolveContinuousAlgebraicRiccatiEquation(A2, B, Q, R_bad),
                    Catch::Contains("R is not positive definite"));
  CHECK_THROWS_WITH(nmpc::SolveDiscreteAlgebraicRiccatiEquation(A2, B, Q, R_bad),
                    Catch::Contains("R is not positive definite"));
  CHECK_THROWS_AS(nmpc::SolveContinuousAlgebraicRiccatiEquation(A2, B, Q, R_bad),
                  std::runtime_error);
  // Size mismatch and invalid options.
  CHECK_THROWS_AS(nmpc::SolveContinuousAlgebraicRiccatiEquation(A2, B, MatrixXd::Identity(3, 3), R),
                  std::invalid_argument);
  nmpc::RiccatiOptions bad;
  bad.tolerance = 0.0;
  std::string error;
  CHECK_FALSE(bad.IsValid(&error));
  CHECK_FALSE(error.empty());
  CHECK(nmpc::RiccatiOptions().IsValid(nullptr));
  // An LQR about a point that is not an equilibrium.
  auto plant = MakePlant("planar_quadrotor");
  CHECK_THROWS_AS(
      LqrController(*plant, VectorXd::Zero(6), Vec({1.0, 1.0}), QuadrotorQ(), QuadrotorR()),
      std::invalid_argument);
}

TEST_CASE("ZOH discretization matches a tight numerical integration", "[lqr]") {
  auto acrobot = MakePlant("acrobot");
  VectorXd f;
  MatrixXd A, B;
  acrobot->Linearize(*acrobot->MakeWorkspace(), Vec({0.3, -0.2, 0.5, -0.4}), Vec({1.0}), 0.0, &f,
                     &A, &B);
  for (double dt : {0.01, 0.1, 0.5}) {
    MatrixXd Ad, Bd;
    nmpc::DiscretizeZeroOrderHold(A, B, dt, &Ad, &Bd);
    // Integrate d/dt [Phi Gamma] = A [Phi Gamma] + [0 B], from [I 0].
    const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
    MatrixXd Y0(n, n + m);
    Y0 << MatrixXd::Identity(n, n), MatrixXd::Zero(n, m);
    std::vector<double> y(Y0.data(), Y0.data() + Y0.size());
    auto rhs = [&](const std::vector<double>& s, std::vector<double>& ds, double) {
      const Eigen::Map<const MatrixXd> Y(s.data(), n, n + m);
      MatrixXd dY = A * Y;
      dY.rightCols(m) += B;
      ds.assign(dY.data(), dY.data() + dY.size());
    };
    odeint::integrate_adaptive(
        odeint::make_controlled(1e-14, 1e-13, odeint::runge_kutta_dopri5<std::vector<double>>()),
        rhs, y, 0.0, dt, 1e-5);
    const Eigen::Map<const MatrixXd> Y(y.data(), n, n + m);
    const double error = std::max(MaxAbs(Ad - Y.leftCols(n)), MaxAbs(Bd - Y.rightCols(m)));
    INFO("dt " << dt << ": ZOH error " << error);
    CHECK(error < 1e-11);
  }
  MatrixXd Ad, Bd;
  CHECK_THROWS_AS(nmpc::DiscretizeZeroOrderHold(A, B, 0.0, &Ad, &Bd), std::invalid_argument);
}

TEST_CASE("linearizations agree with central differences of the dynamics", "[lqr]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (const std::string& type : nmpc::PlantTypeNames()) {
    auto plant = MakePlant(type);
    const int nx = plant->num_states(), nu = plant->num_controls();
    const auto ws = plant->MakeWorkspace();
    for (int trial = 0; trial < 3; ++trial) {
      VectorXd x(nx), u(nu);
      for (int i = 0; i < nx; ++i) x(i) = 0.5 * uniform(rng);
      for (int i = 0; i < nu; ++i) u(i) = 4.0 + uniform(rng);
      VectorXd f;
      MatrixXd A, B;
      plant->Linearize(*ws, x, u, 0.0, &f, &A, &B);
      MatrixXd A_fd(nx, nx), B_fd(nx, nu);
      const double h = 1e-6;
      VectorXd fp, fm;
      for (int j = 0; j < nx; ++j) {
        VectorXd xp = x, xm = x;
        xp(j) += h;
        xm(j) -= h;
        plant->Dynamics(*ws, xp, u, 0.0, &fp);
        plant->Dynamics(*ws, xm, u, 0.0, &fm);
        A_fd.col(j) = (fp - fm) / (2 * h);
      }
      for (int j = 0; j < nu; ++j) {
        VectorXd up = u, um = u;
        up(j) += h;
        um(j) -= h;
        plant->Dynamics(*ws, x, up, 0.0, &fp);
        plant->Dynamics(*ws, x, um, 0.0, &fm);
        B_fd.col(j) = (fp - fm) / (2 * h);
      }
      INFO(type << " trial " << trial);
      CHECK(MaxAbs(A - A_fd) / std::max(1.0, MaxAbs(A)) < 1e-7);
      CHECK(MaxAbs(B - B_fd) / std::max(1.0, MaxAbs(B)) < 1e-7);
    }
  }
}

TEST_CASE("nominal trajectory: linear interpolation is exact on a line", "[lqr]") {
  // x(t) = a + b t (2 states), u(t) = c + d t (1 control), uneven knots.
  const VectorXd times = Vec({0.0, 0.3, 1.0, 1.5});
  const VectorXd a = Vec({1.0, -2.0}), b = Vec({0.5, 3.0});
  MatrixXd states(4, 2), controls(4, 1);
  for (int k = 0; k < 4; ++k) {
    states.row(k) = (a + b * times(k)).transpose();
    controls(k, 0) = 2.0 - times(k);
  }
  NominalTrajectory nominal(times, states, controls);
  CHECK(nominal.interpolation() == NominalInterpolation::kLinear);
  CHECK(nominal.has_state());
  CHECK(nominal.has_control());
  VectorXd x, xdot, u;
  for (double t : {0.0, 0.1, 0.3, 0.77, 1.0, 1.2, 1.5}) {
    nominal.Evaluate(t, &x, &xdot, &u);
    CHECK(MaxAbs(x - (a + b * t)) < 1e-14);
    CHECK(MaxAbs(xdot - b) < 1e-13);
    CHECK(std::abs(u(0) - (2.0 - t)) < 1e-14);
  }
  // Holds outside the knots, with zero derivative.
  nominal.Evaluate(2.0, &x, &xdot, &u);
  CHECK(MaxAbs(x - states.row(3).transpose()) == 0.0);
  CHECK(MaxAbs(xdot) == 0.0);
  CHECK(u(0) == controls(3, 0));
  nominal.Evaluate(-1.0, &x, &xdot, &u);
  CHECK(MaxAbs(x - states.row(0).transpose()) == 0.0);
  CHECK(MaxAbs(xdot) == 0.0);
  // Slope jump at an interior knot: the right segment's slope.
  MatrixXd kinked(3, 1);
  kinked << 0.0, 1.0, 0.0;
  NominalTrajectory tent(Vec({0.0, 1.0, 2.0}), kinked, MatrixXd::Zero(3, 1));
  tent.StateDerivative(1.0, &xdot);
  CHECK(xdot(0) == -1.0);
  tent.StateDerivative(0.0, &xdot);
  CHECK(xdot(0) == 1.0);
  tent.StateDerivative(2.0, &xdot);  // t_N: the last segment
  CHECK(xdot(0) == -1.0);
  // The Reference interface.
  const nmpc::Reference& reference = nominal;
  reference.State(0.77, &x);
  CHECK(MaxAbs(x - (a + b * 0.77)) < 1e-14);
  // Bad input.
  CHECK_THROWS_AS(NominalTrajectory(Vec({0.0, 0.0}), MatrixXd::Zero(2, 1), MatrixXd::Zero(2, 1)),
                  std::invalid_argument);
  CHECK_THROWS_AS(NominalTrajectory(times, states, controls, NominalInterpolation::kCubic),
                  std::invalid_argument);
  CHECK_THROWS_AS(NominalTrajectory(times, states.topRows(3), controls), std::invalid_argument);
}

TEST_CASE("nominal trajectory: cubic Hermite is exact on a cubic", "[lqr]") {
  // x(t) = [1 - t + 2 t^2 - 0.5 t^3, 3 t^3], exact knot derivatives.
  auto value = [](double t) { return Vec({1 - t + 2 * t * t - 0.5 * t * t * t, 3 * t * t * t}); };
  auto slope = [](double t) { return Vec({-1 + 4 * t - 1.5 * t * t, 9 * t * t}); };
  const VectorXd times = Vec({-0.5, 0.2, 0.9, 2.0});
  MatrixXd states(4, 2), derivatives(4, 2), controls(4, 2);
  for (int k = 0; k < 4; ++k) {
    states.row(k) = value(times(k)).transpose();
    derivatives.row(k) = slope(times(k)).transpose();
    controls.row(k) << times(k), 1.0 - 2.0 * times(k);
  }
  NominalTrajectory nominal(times, states, controls, NominalInterpolation::kCubic, derivatives);
  VectorXd x, xdot, u;
  for (double t : {-0.5, -0.1, 0.2, 0.55, 0.9, 1.3, 1.999, 2.0}) {
    nominal.Evaluate(t, &x, &xdot, &u);
    INFO("t = " << t);
    CHECK(MaxAbs(x - value(t)) < 1e-13);
    CHECK(MaxAbs(xdot - slope(t)) < 1e-12);
    CHECK(MaxAbs(u - Vec({t, 1.0 - 2.0 * t})) < 1e-14);  // controls linear
  }
  nominal.Evaluate(3.0, &x, &xdot, &u);
  CHECK(MaxAbs(x - value(2.0)) < 1e-14);
  CHECK(MaxAbs(xdot) == 0.0);
  CHECK(MaxAbs(u - Vec({2.0, -3.0})) < 1e-14);
  // The Hermite-Simpson midpoint: (x_k + x_k+1)/2 + h (f_k - f_k+1)/8.
  const double h = times(2) - times(1), tc = 0.5 * (times(1) + times(2));
  nominal.State(tc, &x);
  const VectorXd midpoint = 0.5 * (states.row(1) + states.row(2)).transpose() +
                            h / 8.0 * (derivatives.row(1) - derivatives.row(2)).transpose();
  CHECK(MaxAbs(x - midpoint) < 1e-14);
  // FromCollocation takes the knot derivatives from the plant.
  auto pendulum = MakePlant("pendulum");
  MatrixXd px(2, 2), pu(2, 1);
  px << 0.1, 0.2, 0.3, -0.1;
  pu << 0.5, -0.5;
  const NominalTrajectory collocation =
      NominalTrajectory::FromCollocation(*pendulum, Vec({0.0, 0.1}), px, pu);
  VectorXd f;
  pendulum->Dynamics(*pendulum->MakeWorkspace(), px.row(1).transpose(), pu.row(1).transpose(), 0.1,
                     &f);
  collocation.StateDerivative(0.1, &xdot);
  CHECK(MaxAbs(xdot - f) < 1e-14);
  CHECK(nmpc::ParseNominalInterpolation("cubic") == NominalInterpolation::kCubic);
  CHECK_THROWS_AS(nmpc::ParseNominalInterpolation("spline"), std::invalid_argument);
}

TEST_CASE("time-invariant FH-LQR converges to the CARE solution", "[lqr]") {
  std::shared_ptr<const Plant> plant = MakePlant("planar_quadrotor");
  LqrController lqr(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(), QuadrotorR());
  FiniteHorizonLqrProblem problem;
  problem.t0 = 0.0;
  problem.tf = 20.0;
  problem.nominal = std::make_shared<NominalTrajectory>(Vec({0.0}), MatrixXd::Zero(1, 6),
                                                        QuadrotorUeq().transpose());
  problem.Q = FiniteHorizonLqrProblem::Constant(QuadrotorQ());
  problem.R = FiniteHorizonLqrProblem::Constant(QuadrotorR());
  problem.Qf = QuadrotorQ();
  SECTION("tight tolerances") {
    FiniteHorizonLqrOptions options;
    options.relative_tolerance = options.absolute_tolerance = 1e-10;
    FiniteHorizonLqrController fh(plant, problem, options);
    MatrixXd S;
    VectorXd s;
    fh.CostToGo(0.0, &S, &s);
    const double error = MaxAbs(S - lqr.S()) / MaxAbs(lqr.S());
    INFO("relative S(t0) error " << error << ", steps " << fh.num_accepted_steps());
    CHECK(error < 1e-7);
    CHECK(MaxAbs(s) == 0.0);
    CHECK(MaxAbs(fh.Gain(0.0) - lqr.K()) < 1e-6);
    // S(tf) = Qf, and the clipped read-out holds it beyond tf.
    fh.CostToGo(25.0, &S, &s);
    CHECK(MaxAbs(S - QuadrotorQ()) < 1e-14);
  }
  SECTION("default tolerances (1e-5)") {
    FiniteHorizonLqrController fh(plant, problem);
    MatrixXd S;
    VectorXd s;
    fh.CostToGo(0.0, &S, &s);
    const double error = MaxAbs(S - lqr.S()) / MaxAbs(lqr.S());
    INFO("relative S(t0) error " << error << ", steps " << fh.num_accepted_steps());
    CHECK(error < 1e-4);
    const auto times = fh.solution_times();
    REQUIRE(times.size() >= 2);
    CHECK(times.front() == 0.0);
    CHECK(times.back() == 20.0);
    for (size_t i = 1; i < times.size(); ++i) CHECK(times[i] - times[i - 1] <= 0.1 + 1e-12);
  }
  SECTION("a desired offset enters through s") {
    // Translation invariance: tracking xd = [1, -0.5, 0, ...] about the
    // origin nominal is the CARE law u = u_eq - K (x - xd) far from tf.
    const VectorXd xd = Vec({1.0, -0.5, 0.0, 0.0, 0.0, 0.0});
    problem.desired =
        std::make_shared<NominalTrajectory>(Vec({0.0}), xd.transpose(), QuadrotorUeq().transpose());
    FiniteHorizonLqrOptions options;
    options.relative_tolerance = options.absolute_tolerance = 1e-10;
    FiniteHorizonLqrController fh(plant, problem, options);
    VectorXd u;
    fh.Compute(0.0, QuadrotorX0(), &u);
    const VectorXd u_care = QuadrotorUeq() - lqr.K() * (QuadrotorX0() - xd);
    INFO("u " << u.transpose() << " vs CARE " << u_care.transpose());
    CHECK(MaxAbs(u - u_care) < 1e-6);
  }
}

TEST_CASE("FH-LQR S(t) matches the closed-form Riccati solution", "[lqr]") {
  // For xdot = Ax + Bu the Riccati ODE -dS/dt = A'S + SA - S B R^-1 B'S + Q,
  // S(tf) = Qf, is solved by S(t) = Y X^-1 with
  // [X; Y](t) = exp(H (t - tf)) [I; Qf], H = [A -B R^-1 B'; -Q -A'].
  std::shared_ptr<const Plant> plant = MakePlant("planar_quadrotor");
  LqrController lqr(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(), QuadrotorR());
  const MatrixXd& A = lqr.A();
  const MatrixXd& B = lqr.B();
  const MatrixXd Qf = 3.0 * MatrixXd::Identity(6, 6);
  MatrixXd H(12, 12);
  H << A, -B * QuadrotorR().inverse() * B.transpose(), -QuadrotorQ(), -A.transpose();
  FiniteHorizonLqrProblem problem;
  problem.t0 = 0.0;
  problem.tf = 2.0;
  problem.nominal = std::make_shared<NominalTrajectory>(Vec({0.0}), MatrixXd::Zero(1, 6),
                                                        QuadrotorUeq().transpose());
  problem.Q = FiniteHorizonLqrProblem::Constant(QuadrotorQ());
  problem.R = FiniteHorizonLqrProblem::Constant(QuadrotorR());
  problem.Qf = Qf;
  for (double tolerance : {1e-5, 1e-10}) {
    FiniteHorizonLqrOptions options;
    options.relative_tolerance = options.absolute_tolerance = tolerance;
    FiniteHorizonLqrController fh(plant, problem, options);
    double worst = 0.0;
    for (double t : {0.0, 0.3, 0.777, 1.2, 1.5, 1.9, 1.99, 2.0}) {
      MatrixXd XY0(12, 6);
      XY0 << MatrixXd::Identity(6, 6), Qf;
      const MatrixXd XY = (H * (t - problem.tf)).exp() * XY0;
      const MatrixXd S_exact = XY.bottomRows(6) * XY.topRows(6).inverse();
      MatrixXd S;
      VectorXd s;
      fh.CostToGo(t, &S, &s);
      worst = std::max(worst, MaxAbs(S - S_exact) / MaxAbs(S_exact));
    }
    INFO("tolerance " << tolerance << ": worst relative S(t) error " << worst << " over "
                      << fh.num_accepted_steps() << " steps");
    CHECK(worst < 10.0 * tolerance);
  }
}

TEST_CASE("FH-LQR stabilizes a time-varying acrobot trajectory", "[lqr]") {
  // The nominal: the acrobot falling from near upright under u0(t) =
  // 0.5 sin(2t), integrated tightly and stored at 41 knots with their plant
  // derivatives (cubic Hermite), so c(t) = f(x0, u0) - x0dot is small but not
  // zero. The FH-LQR must hold a perturbed start on it; open loop diverges.
  std::shared_ptr<const Plant> acrobot = MakePlant("acrobot");
  const int knots = 41;
  const double tf = 2.0;
  VectorXd times(knots);
  MatrixXd states(knots, 4), controls(knots, 1);
  auto u_nominal = [](double t) { return 0.5 * std::sin(2.0 * t); };
  std::vector<double> y = ToStd(Vec({kPi - 0.1, 0.05, 0.0, 0.0}));
  const auto ws = acrobot->MakeWorkspace();
  auto open_loop = [&](const std::vector<double>& s, std::vector<double>& ds, double t) {
    VectorXd f;
    acrobot->Dynamics(*ws, FromStd(s), Vec({u_nominal(t)}), t, &f);
    ds = ToStd(f);
  };
  for (int k = 0; k < knots; ++k) {
    times(k) = tf * k / (knots - 1);
    if (k > 0)
      odeint::integrate_adaptive(
          odeint::make_controlled(1e-12, 1e-12, odeint::runge_kutta_dopri5<std::vector<double>>()),
          open_loop, y, times(k - 1), times(k), 1e-4);
    states.row(k) = FromStd(y).transpose();
    controls(k, 0) = u_nominal(times(k));
  }
  auto nominal = std::make_shared<NominalTrajectory>(
      NominalTrajectory::FromCollocation(*acrobot, times, states, controls));
  FiniteHorizonLqrProblem problem;
  problem.t0 = 0.0;
  problem.tf = tf;
  problem.nominal = nominal;
  problem.Q = FiniteHorizonLqrProblem::Constant(Vec({10.0, 10.0, 1.0, 1.0}).asDiagonal());
  problem.R = [](double t) { return MatrixXd::Constant(1, 1, 1.0 + 0.5 * t); };  // time-varying
  problem.Qf = problem.Q(tf);
  FiniteHorizonLqrController fh(acrobot, problem);
  const VectorXd perturbation = Vec({0.02, -0.02, 0.0, 0.0});
  const VectorXd x_start = states.row(0).transpose() + perturbation;
  const VectorXd x_end = SimulateClosedLoop(*acrobot, fh, x_start, 0.0, tf);
  const VectorXd nominal_end = states.row(knots - 1).transpose();
  // Open loop from the same perturbed start.
  std::vector<double> z = ToStd(x_start);
  odeint::integrate_adaptive(
      odeint::make_controlled(1e-10, 1e-10, odeint::runge_kutta_dopri5<std::vector<double>>()),
      open_loop, z, 0.0, tf, 1e-4);
  const double closed_deviation = MaxAbs(x_end - nominal_end);
  const double open_deviation = MaxAbs(FromStd(z) - nominal_end);
  // From the nominal's own start, the closed loop stays on it.
  const VectorXd x_end_exact = SimulateClosedLoop(*acrobot, fh, states.row(0).transpose(), 0.0, tf);
  const double tracking = MaxAbs(x_end_exact - nominal_end);
  INFO("deviation at tf: closed loop "
       << closed_deviation << " (" << (x_end - nominal_end).transpose() << "), open loop "
       << open_deviation << ", unperturbed closed loop " << tracking);
  // A linear nominal through the same knots has a discontinuous x0dot, hence
  // c(t): the integration breaks at the knots (default) and agrees with
  // stepping across them.
  auto linear = std::make_shared<NominalTrajectory>(times, states, controls);
  problem.nominal = linear;
  FiniteHorizonLqrController with_breaks(acrobot, problem);
  FiniteHorizonLqrOptions no_break_options;
  no_break_options.break_at_knots = false;
  FiniteHorizonLqrController without_breaks(acrobot, problem, no_break_options);
  FiniteHorizonLqrOptions tight_options;
  tight_options.relative_tolerance = tight_options.absolute_tolerance = 1e-10;
  FiniteHorizonLqrController tight(acrobot, problem, tight_options);
  MatrixXd S1, S2, S3;
  VectorXd s1, s2, s3;
  double S_scale = 0.0, s_scale = 0.0, S_err1 = 0.0, S_err2 = 0.0, s_err1 = 0.0, s_err2 = 0.0;
  for (double t : {0.0, 0.33, 1.01, 1.5, 1.97}) {
    with_breaks.CostToGo(t, &S1, &s1);
    without_breaks.CostToGo(t, &S2, &s2);
    tight.CostToGo(t, &S3, &s3);
    S_scale = std::max(S_scale, MaxAbs(S3));
    s_scale = std::max(s_scale, MaxAbs(s3));
    S_err1 = std::max(S_err1, MaxAbs(S1 - S3));
    S_err2 = std::max(S_err2, MaxAbs(S2 - S3));
    s_err1 = std::max(s_err1, MaxAbs(s1 - s3));
    s_err2 = std::max(s_err2, MaxAbs(s2 - s3));
  }
  const double error_breaks = std::max(S_err1 / S_scale, s_err1 / s_scale);
  const double error_no_breaks = std::max(S_err2 / S_scale, s_err2 / s_scale);
  INFO("linear nominal: with breaks "
       << with_breaks.num_accepted_steps() << " accepted / " << with_breaks.num_rejected_steps()
       << " rejected, error " << error_breaks << "; without " << without_breaks.num_accepted_steps()
       << " / " << without_breaks.num_rejected_steps() << ", error " << error_no_breaks);
  CHECK(error_breaks < 1e-3);
  CHECK(error_no_breaks < 1e-2);
  CHECK(with_breaks.num_rejected_steps() <= without_breaks.num_rejected_steps());
  CHECK(open_deviation > 0.1);
  CHECK(closed_deviation < 0.1 * open_deviation);
  CHECK(tracking < 1e-3);
}

TEST_CASE("planar quadrotor closed loops reach the origin (spec 7.2)", "[lqr]") {
  auto plant = MakePlant("planar_quadrotor");
  const VectorXd x0 = QuadrotorX0();
  SECTION("continuous LQR") {
    LqrController lqr(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(), QuadrotorR());
    const VectorXd x10 = SimulateClosedLoop(*plant, lqr, x0, 0.0, 10.0);
    INFO("||x(10)||_inf = " << MaxAbs(x10));
    CHECK(MaxAbs(x10) < 1e-4);
  }
  SECTION("discrete LQR, ZOH 0.1 s") {
    LqrControllerOptions options;
    options.sample_period = 0.1;
    LqrController dlqr(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(), QuadrotorR(),
                       MatrixXd(), options);
    const VectorXd x10 = SimulateClosedLoop(*plant, dlqr, x0, 0.0, 10.0);
    INFO("||x(10)||_inf = " << MaxAbs(x10));
    CHECK(MaxAbs(x10) < 1e-4);
  }
  SECTION("finite-horizon LQR over [0, 10]") {
    std::shared_ptr<const Plant> shared = MakePlant("planar_quadrotor");
    FiniteHorizonLqrProblem problem;
    problem.t0 = 0.0;
    problem.tf = 10.0;
    problem.nominal = std::make_shared<NominalTrajectory>(Vec({0.0}), MatrixXd::Zero(1, 6),
                                                          QuadrotorUeq().transpose());
    problem.Q = FiniteHorizonLqrProblem::Constant(QuadrotorQ());
    problem.R = FiniteHorizonLqrProblem::Constant(QuadrotorR());
    problem.N = FiniteHorizonLqrProblem::Constant(MatrixXd::Zero(6, 2));
    problem.Qf = QuadrotorQ();
    FiniteHorizonLqrController fh(shared, problem);
    CHECK(fh.type_name() == "finite_horizon_lqr");
    CHECK(fh.sample_period() == 0.0);
    const VectorXd x10 = SimulateClosedLoop(*plant, fh, x0, 0.0, 10.0);
    INFO("||x(10)||_inf = " << MaxAbs(x10) << ", Riccati steps " << fh.num_accepted_steps()
                            << " accepted, " << fh.num_rejected_steps() << " rejected");
    CHECK(MaxAbs(x10) < 1e-4);
  }
}

TEST_CASE("the project simulator agrees on the LQR closed loops", "[lqr]") {
  // Cross-check of the test-local loop above against nmpc::Simulate (same
  // Dormand-Prince tolerances, sampled controllers held between samples).
  std::shared_ptr<const Plant> plant = MakePlant("planar_quadrotor");
  nmpc::SimulatorOptions options;
  options.t0 = 0.0;
  options.t_end = 10.0;
  LqrController lqr(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(), QuadrotorR());
  LqrControllerOptions discrete_options;
  discrete_options.sample_period = 0.1;
  LqrController dlqr(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(), QuadrotorR(),
                     MatrixXd(), discrete_options);
  for (LqrController* controller : {&lqr, &dlqr}) {
    const nmpc::SimulationResult result =
        nmpc::Simulate(*plant, *controller, QuadrotorX0(), options);
    INFO(controller->type_name() << ": " << result.message);
    REQUIRE(result.ok);
    REQUIRE(!result.states.empty());
    CHECK(result.times.back() == 10.0);
    const VectorXd local = SimulateClosedLoop(*plant, *controller, QuadrotorX0(), 0.0, 10.0);
    INFO("||x(10)||_inf = " << MaxAbs(result.states.back()) << ", local loop " << MaxAbs(local));
    CHECK(MaxAbs(result.states.back()) < 1e-4);
    CHECK(MaxAbs(result.states.back() - local) < 1e-6);
  }
}

TEST_CASE("nominal trajectory: a zero-order-hold control is held over each interval", "[lqr]") {
  const VectorXd times = Vec({0.0, 0.5, 1.0});
  MatrixXd states(3, 1), controls(3, 1);
  states << 0.0, 1.0, 4.0;
  controls << 2.0, -1.0, 7.0;
  NominalTrajectory held(times, states, controls, NominalInterpolation::kLinear, MatrixXd(),
                         NominalControl::kZeroOrder);
  CHECK(held.control() == NominalControl::kZeroOrder);
  VectorXd x, xdot, u;
  for (double t : {0.0, 0.2, 0.4999}) {
    held.Control(t, &u);
    CHECK(u(0) == 2.0);
  }
  held.Control(0.5, &u);  // right-continuous
  CHECK(u(0) == -1.0);
  held.Evaluate(0.5, &x, &xdot, &u, /*left_limit=*/true);
  CHECK(u(0) == 2.0);
  held.Control(std::nextafter(1.0, 0.0), &u);
  CHECK(u(0) == -1.0);
  held.Control(1.0, &u);  // t_N: the last knot's control, and held after
  CHECK(u(0) == 7.0);
  held.Control(2.0, &u);
  CHECK(u(0) == 7.0);
  held.State(0.25, &x);  // states interpolate as before
  CHECK(x(0) == 0.5);

  // Cubic: each interval uses f(x_k, u_k) at its start and f(x_k+1, u_k) at
  // its end (the derivative jumps at the knots, as the held plant's does).
  auto pendulum = MakePlant("pendulum");
  MatrixXd px(3, 2), pu(3, 1);
  px << 0.1, 0.2, 0.3, -0.1, 0.2, 0.0;
  pu << 0.5, -0.5, 1.5;
  const NominalTrajectory cubic = NominalTrajectory::FromCollocation(
      *pendulum, Vec({0.0, 0.1, 0.2}), px, pu, NominalControl::kZeroOrder);
  VectorXd f_left, f_right;
  const auto ws = pendulum->MakeWorkspace();
  pendulum->Dynamics(*ws, px.row(1).transpose(), pu.row(0).transpose(), 0.1, &f_left);
  pendulum->Dynamics(*ws, px.row(1).transpose(), pu.row(1).transpose(), 0.1, &f_right);
  REQUIRE(MaxAbs(f_left - f_right) > 0.1);
  cubic.Evaluate(0.1, nullptr, &xdot, &u, /*left_limit=*/true);
  CHECK(MaxAbs(xdot - f_left) < 1e-14);
  CHECK(u(0) == 0.5);
  cubic.Evaluate(0.1, nullptr, &xdot, &u);
  CHECK(MaxAbs(xdot - f_right) < 1e-14);
  CHECK(u(0) == -0.5);
  CHECK_THROWS_AS(
      NominalTrajectory(times, states, controls, NominalInterpolation::kCubic, MatrixXd::Zero(3, 1),
                        NominalControl::kZeroOrder, MatrixXd::Zero(2, 1)),
      std::invalid_argument);
}

TEST_CASE("LQR controllers clip their law to u_lower / u_upper", "[lqr]") {
  std::shared_ptr<const Plant> plant = MakePlant("planar_quadrotor");
  LqrControllerOptions options;
  options.u_bounds.lower = Vec({0.0, 0.0});
  options.u_bounds.upper = Vec({6.0, 6.0});
  LqrController lqr(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(), QuadrotorR(),
                    MatrixXd(), options);
  REQUIRE(lqr.control_bounds() != nullptr);
  VectorXd raw, u;
  lqr.ComputeUnclipped(0.0, QuadrotorX0(), &raw);
  lqr.Compute(0.0, QuadrotorX0(), &u);
  REQUIRE((raw.array() < 0.0 || raw.array() > 6.0).any());
  for (int i = 0; i < 2; ++i) CHECK(u(i) == std::min(std::max(raw(i), 0.0), 6.0));
  // Inside the bounds the law is unchanged.
  lqr.Compute(0.0, VectorXd::Zero(6), &u);
  CHECK(MaxAbs(u - QuadrotorUeq()) < 1e-12);
  // Bounds that admit nothing, or of the wrong size, are refused.
  options.u_bounds.lower = Vec({7.0, 0.0});
  CHECK_THROWS_AS(LqrController(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(),
                                QuadrotorR(), MatrixXd(), options),
                  std::invalid_argument);
  options.u_bounds.lower = Vec({0.0});
  CHECK_THROWS_AS(LqrController(*plant, VectorXd::Zero(6), QuadrotorUeq(), QuadrotorQ(),
                                QuadrotorR(), MatrixXd(), options),
                  std::invalid_argument);

  // The finite-horizon LQR: clipped, and its breaks are a held nominal's knots.
  FiniteHorizonLqrProblem problem;
  problem.t0 = 0.0;
  problem.tf = 2.0;
  MatrixXd controls(3, 2);
  controls << QuadrotorUeq().transpose(), QuadrotorUeq().transpose(), QuadrotorUeq().transpose();
  problem.nominal = std::make_shared<NominalTrajectory>(Vec({0.0, 1.0, 2.0}), MatrixXd::Zero(3, 6),
                                                        controls, NominalInterpolation::kLinear,
                                                        MatrixXd(), NominalControl::kZeroOrder);
  problem.Q = FiniteHorizonLqrProblem::Constant(QuadrotorQ());
  problem.R = FiniteHorizonLqrProblem::Constant(QuadrotorR());
  problem.Qf = QuadrotorQ();
  problem.u_bounds.lower = Vec({0.0, 0.0});
  problem.u_bounds.upper = Vec({6.0, 6.0});
  FiniteHorizonLqrController fh(plant, problem);
  CHECK(fh.break_times() == std::vector<double>({0.0, 1.0, 2.0}));
  fh.ComputeUnclipped(0.5, QuadrotorX0(), &raw);
  fh.Compute(0.5, QuadrotorX0(), &u);
  REQUIRE((raw.array() < 0.0 || raw.array() > 6.0).any());
  for (int i = 0; i < 2; ++i) CHECK(u(i) == std::min(std::max(raw(i), 0.0), 6.0));
}
