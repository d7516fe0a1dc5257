// Transcriptions: the spec's pendulum values (section 10), and exact sparse
// derivatives against central differences of the NLP's own functions on the
// pendulum and the quadcopter.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <new>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include <catch2/catch.hpp>

#include "equation_models.h"
#include "nmpc_sim/models/autodiff_plant.h"
#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/ocp/direct_shooting.h"
#include "nmpc_sim/ocp/direct_transcription.h"
#include "nmpc_sim/ocp/hermite_simpson.h"
#include "nmpc_sim/ocp/interval_workers.h"
#include "nmpc_sim/ocp/path_constraints.h"
#include "nmpc_sim/ocp/rk4_step.h"
#include "nmpc_sim/ocp/transcription_registry.h"

// Counting global allocator: lets a test assert that the evaluation
// callbacks never touch the heap.
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
// The nothrow forms too: with every new and delete of one family replaced,
// no allocation can reach a delete of another (AddressSanitizer intercepts
// the ones not replaced, and reported operator new(nothrow) vs free here).
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size ? size : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }

using nmpc::MakePlant;
using nmpc::MakeTranscription;
using nmpc::OptimalControlProblem;
using nmpc::Plant;
using nmpc::Transcription;

namespace {

double MaxAbs(const Eigen::MatrixXd& m) { return m.size() ? m.cwiseAbs().maxCoeff() : 0.0; }

// A unicycle with a speed-dependent turn rate: 3 states, 2 controls, a size
// no transcription has fixed-size arithmetic for (their dynamic-size paths).
struct UnicycleTestModel {
  static constexpr int kNumStates = 3;
  static constexpr int kNumControls = 2;
  static constexpr bool kTimeInvariant = true;
  struct Parameters {};
  static const char* TypeName() { return "unicycle_test"; }
  static std::vector<std::string> StateNames() { return {"px", "py", "heading"}; }
  static std::vector<std::string> ControlNames() { return {"speed", "turn"}; }
  static std::vector<std::string> StateUnits() { return {"m", "m", "rad"}; }
  static std::vector<std::string> ControlUnits() { return {"m/s", "rad/s"}; }
  static std::vector<nmpc::ParameterInfo> Describe(const Parameters&) { return {}; }
  static bool Assign(const std::string&, double, Parameters*) { return false; }
  template <typename T>
  static void Rhs(const Parameters&, const Eigen::Matrix<T, 3, 1>& x,
                  const Eigen::Matrix<T, 2, 1>& u, double, Eigen::Matrix<T, 3, 1>* xdot) {
    using std::cos;
    using std::sin;
    (*xdot)(0) = u(0) * cos(x(2));
    (*xdot)(1) = u(0) * sin(x(2));
    (*xdot)(2) = u(1) * (1.0 + 0.2 * u(0) * u(0)) - 0.1 * x(0) * x(1);
  }
};

// The spec's pendulum test problem (section 7.1 / 10).
OptimalControlProblem PendulumProblem(const Plant& plant) {
  OptimalControlProblem p;
  p.plant = &plant;
  p.N = 5;
  p.nh = 2;
  p.dt = 0.1;
  p.Q = Eigen::MatrixXd::Identity(2, 2);
  p.QN = p.Q;
  p.R = 0.1 * Eigen::MatrixXd::Identity(1, 1);
  p.x_lower = Eigen::Vector2d(-M_PI / 2, -5);
  p.x_upper = Eigen::Vector2d(M_PI / 2, 5);
  p.u_lower = Eigen::VectorXd::Constant(1, -10);
  p.u_upper = Eigen::VectorXd::Constant(1, 10);
  return p;
}

// Direct shooting has no state variables, so the spec states its pendulum
// problem without state bounds.
OptimalControlProblem WithoutStateBounds(OptimalControlProblem p) {
  p.x_lower.setConstant(-std::numeric_limits<double>::infinity());
  p.x_upper.setConstant(std::numeric_limits<double>::infinity());
  return p;
}

void SetZeroReference(Transcription* tr) {
  tr->SetProblemData(0.0, Eigen::Vector2d(1, 0), Eigen::MatrixXd::Zero(6, 2),
                     Eigen::MatrixXd::Zero(tr->num_control_reference_rows(), 1));
}

Eigen::MatrixXd Z2States() {
  Eigen::MatrixXd X(6, 2);
  for (int k = 0; k <= 5; ++k) X.row(k) << 1 - 0.1 * k, -0.2 * k;
  return X;
}
Eigen::MatrixXd Z2Controls(int rows) {
  Eigen::MatrixXd U(rows, 1);
  for (int k = 0; k < rows; ++k) U(k, 0) = 0.5 * (k + 1);
  return U;
}

Eigen::VectorXd Constraints(Transcription* tr, const Eigen::VectorXd& z) {
  Eigen::VectorXd c(tr->num_constraints());
  tr->Constraints(z, c);
  return c;
}

void RequireClose(const Eigen::VectorXd& got, const std::vector<double>& want, double tol) {
  REQUIRE(got.size() == static_cast<int>(want.size()));
  for (int i = 0; i < got.size(); ++i) {
    INFO("entry " << i);
    CHECK(std::abs(got(i) - want[i]) <= tol);
  }
}

Eigen::MatrixXd DenseJacobian(Transcription* tr, const Eigen::VectorXd& z) {
  Eigen::VectorXd v(tr->num_jacobian_nonzeros());
  tr->JacobianValues(z, v);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(tr->num_constraints(), tr->num_variables());
  for (int i = 0; i < v.size(); ++i) J(tr->jacobian_rows()[i], tr->jacobian_cols()[i]) += v(i);
  return J;
}

Eigen::MatrixXd DenseHessian(Transcription* tr, const Eigen::VectorXd& z, double sigma,
                             const Eigen::VectorXd& lambda) {
  Eigen::VectorXd v(tr->num_hessian_nonzeros());
  tr->HessianValues(z, sigma, lambda, v);
  const int n = tr->num_variables();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < v.size(); ++i) {
    const int r = tr->hessian_rows()[i], c = tr->hessian_cols()[i];
    H(r, c) += v(i);
    if (r != c) H(c, r) += v(i);
  }
  return H;
}

Eigen::VectorXd Gradient(Transcription* tr, const Eigen::VectorXd& z) {
  Eigen::VectorXd g(tr->num_variables());
  tr->Gradient(z, g);
  return g;
}

void CheckStructures(const Transcription& tr) {
  std::set<std::pair<int, int>> seen;
  for (int i = 0; i < tr.num_jacobian_nonzeros(); ++i) {
    const int r = tr.jacobian_rows()[i], c = tr.jacobian_cols()[i];
    REQUIRE(r >= 0);
    REQUIRE(r < tr.num_constraints());
    REQUIRE(c >= 0);
    REQUIRE(c < tr.num_variables());
    REQUIRE(seen.insert({r, c}).second);
  }
  seen.clear();
  for (int i = 0; i < tr.num_hessian_nonzeros(); ++i) {
    const int r = tr.hessian_rows()[i], c = tr.hessian_cols()[i];
    REQUIRE(c >= 0);
    REQUIRE(r >= c);
    REQUIRE(r < tr.num_variables());
    REQUIRE(seen.insert({r, c}).second);
  }
}

// Gradient, Jacobian and Lagrangian Hessian against central differences
// (relative error <= 1e-6); FD entries outside the declared structure would
// show up as errors because the dense matrices are built from the triplets.
void CheckDerivatives(Transcription* tr, const Eigen::VectorXd& z, double sigma,
                      const Eigen::VectorXd& lambda) {
  CheckStructures(*tr);
  const int n = tr->num_variables(), m = tr->num_constraints();
  const Eigen::VectorXd g = Gradient(tr, z);
  const Eigen::MatrixXd J = DenseJacobian(tr, z);
  const Eigen::MatrixXd H = DenseHessian(tr, z, sigma, lambda);
  Eigen::VectorXd g_fd(n);
  Eigen::MatrixXd J_fd(m, n), H_fd(n, n);
  for (int j = 0; j < n; ++j) {
    const double h1 = 1e-6 * std::max(1.0, std::abs(z(j)));
    const double h2 = 1e-5 * std::max(1.0, std::abs(z(j)));
    Eigen::VectorXd zp = z, zm = z;
    zp(j) += h1;
    zm(j) -= h1;
    g_fd(j) = (tr->Objective(zp) - tr->Objective(zm)) / (2 * h1);
    J_fd.col(j) = (Constraints(tr, zp) - Constraints(tr, zm)) / (2 * h1);
    zp = z;
    zm = z;
    zp(j) += h2;
    zm(j) -= h2;
    const Eigen::VectorXd lp =
        sigma * Gradient(tr, zp) + DenseJacobian(tr, zp).transpose() * lambda;
    const Eigen::VectorXd lm =
        sigma * Gradient(tr, zm) + DenseJacobian(tr, zm).transpose() * lambda;
    H_fd.col(j) = (lp - lm) / (2 * h2);
  }
  const double g_err = MaxAbs(g - g_fd) / std::max(1.0, MaxAbs(g));
  const double J_err = MaxAbs(J - J_fd) / std::max(1.0, MaxAbs(J));
  const double H_err = MaxAbs(H - H_fd) / std::max(1.0, MaxAbs(H));
  INFO(tr->method_name() << ": gradient " << g_err << ", jacobian " << J_err << ", hessian "
                         << H_err);
  CHECK(g_err <= 1e-6);
  CHECK(J_err <= 1e-6);
  CHECK(H_err <= 1e-6);
}

struct RandomCase {
  Eigen::VectorXd z, lambda;
  double sigma;
};

// Random data and a random point: states around `x_center`, controls
// around `u_center`, both perturbed by `spread`.
RandomCase Randomize(Transcription* tr, const Eigen::VectorXd& x_center,
                     const Eigen::VectorXd& u_center, double spread, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const int nx = tr->num_states(), nu = tr->num_controls(), N = tr->horizon();
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = spread * uni(rng);
    return m;
  };
  Eigen::MatrixXd X_ref = rnd(N + 1, nx).rowwise() + x_center.transpose();
  Eigen::MatrixXd U_ref =
      rnd(tr->num_control_reference_rows(), nu).rowwise() + u_center.transpose();
  Eigen::VectorXd x0 = x_center + rnd(nx, 1);
  tr->SetProblemData(0.37, x0, X_ref, U_ref);
  Eigen::MatrixXd X = rnd(N + 1, nx).rowwise() + x_center.transpose();
  Eigen::MatrixXd U = rnd(tr->num_control_knots(), nu).rowwise() + u_center.transpose();
  RandomCase rc;
  rc.z = tr->MakeGuess(X, U);
  rc.lambda = rnd(tr->num_constraints(), 1);
  rc.sigma = 0.5 + 0.5 * std::abs(uni(rng));
  return rc;
}

OptimalControlProblem RandomWeights(const Plant& plant, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.1, 1.0);
  const int nx = plant.num_states(), nu = plant.num_controls();
  OptimalControlProblem p;
  p.plant = &plant;
  p.N = 4;
  p.nh = 2;
  p.dt = 0.1;
  Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(nx, nx, [&]() { return uni(rng); });
  p.Q = a * a.transpose() / nx;
  p.QN = 3.0 * Eigen::MatrixXd::Identity(nx, nx);
  p.R = Eigen::MatrixXd::Identity(nu, nu) * 0.1;
  p.R(0, nu - 1) = p.R(nu - 1, 0) = 0.02;
  return p;
}

// Yields until done() holds or a second has passed (a worker holding its
// index in the hand-off tests; the bound keeps a failing test from hanging).
template <typename Done>
void YieldUntil(Done done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (!done() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
}

}  // namespace

TEST_CASE("problem validation reports bad sizes", "[ocp]") {
  auto plant = MakePlant("pendulum");
  OptimalControlProblem p = PendulumProblem(*plant);
  std::string error;
  REQUIRE(p.IsValid(&error));
  p.R = Eigen::MatrixXd::Identity(2, 2);
  REQUIRE_FALSE(p.IsValid(&error));
  CHECK(error.find("R must be 1x1") != std::string::npos);
  p = PendulumProblem(*plant);
  p.u_lower(0) = 20;
  REQUIRE_FALSE(p.IsValid(&error));
  p = PendulumProblem(*plant);
  p.N = 0;
  REQUIRE_FALSE(p.IsValid(&error));
  CHECK_THROWS_AS(MakeTranscription("direct_shooting", p), std::invalid_argument);
  p = PendulumProblem(*plant);
  p.terminal_state_constraint = true;
  CHECK_THROWS_AS(MakeTranscription("direct_shooting", p), std::invalid_argument);
  // The library's constructors enforce the validator's capability rules:
  // direct shooting has no state variables to bound, so finite bounds throw.
  CHECK_THROWS_WITH(MakeTranscription("direct_shooting", PendulumProblem(*plant)),
                    Catch::Contains("state bounds"));
  CHECK_NOTHROW(MakeTranscription("direct_shooting", WithoutStateBounds(PendulumProblem(*plant))));
  CHECK_THROWS_AS(MakeTranscription("nope", p), std::invalid_argument);
}

TEST_CASE("pendulum problem sizes match spec 3.6", "[ocp]") {
  auto plant = MakePlant("pendulum");
  const OptimalControlProblem p = PendulumProblem(*plant);
  auto dt = MakeTranscription("direct_transcription", p);
  auto ds = MakeTranscription("direct_shooting", WithoutStateBounds(p));
  auto hs = MakeTranscription("hermite_simpson", p);
  CHECK(dt->num_variables() == 17);
  CHECK(dt->num_constraints() == 12);
  CHECK(ds->num_variables() == 5);
  CHECK(ds->num_constraints() == 0);
  CHECK(hs->num_variables() == 18);
  CHECK(hs->num_constraints() == 12);  // spec's 15 minus the 3 identically-zero terminal rows
  OptimalControlProblem pt = p;
  pt.terminal_state_constraint = pt.terminal_control_constraint = true;
  CHECK(MakeTranscription("hermite_simpson", pt)->num_constraints() == 15);
  auto quad = MakePlant("quadcopter");
  OptimalControlProblem q = RandomWeights(*quad, 1);
  q.N = 10;
  CHECK(MakeTranscription("direct_transcription", q)->num_variables() == 172);
  CHECK(MakeTranscription("direct_transcription", q)->num_constraints() == 132);
  CHECK(MakeTranscription("direct_shooting", q)->num_variables() == 40);
  CHECK(MakeTranscription("hermite_simpson", q)->num_variables() == 176);
  CHECK(MakeTranscription("hermite_simpson", q)->num_constraints() == 12 * 11);
}

TEST_CASE("direct transcription matches the spec's pendulum values", "[ocp]") {
  auto plant = MakePlant("pendulum");
  nmpc::DirectTranscription tr(PendulumProblem(*plant));
  SetZeroReference(&tr);
  Eigen::VectorXd z = tr.MakeGuess(Eigen::MatrixXd(Eigen::RowVector2d(1, 0).replicate(6, 1)),
                                   Eigen::MatrixXd::Zero(5, 1));
  CHECK(std::abs(tr.Objective(z) - 6.0) <= 1e-12);
  std::vector<double> want = {0, 0};
  for (int k = 0; k < 5; ++k) {
    want.push_back(0.04108973722);
    want.push_back(0.818068040984);
  }
  RequireClose(Constraints(&tr, z), want, 1e-9);

  z = tr.MakeGuess(Z2States(), Z2Controls(5));
  CHECK(std::abs(tr.Objective(z) - 7.125) <= 1e-12);
  RequireClose(
      Constraints(&tr, z),
      {0, 0, -0.061398958995, 0.568525134936, -0.046955268402, 0.45534146213, -0.032934539129,
       0.333423391815, -0.019297205516, 0.203636899599, -0.005999655632, 0.066929559716},
      1e-9);
}

TEST_CASE("direct transcription with x_0 fixed by bounds drops the x_0 rows", "[ocp]") {
  auto plant = MakePlant("pendulum");
  OptimalControlProblem p = PendulumProblem(*plant);
  nmpc::DirectTranscription rows(p);
  p.initial_state = OptimalControlProblem::InitialState::kBounds;
  nmpc::DirectTranscription bounds(p);
  SetZeroReference(&rows);
  SetZeroReference(&bounds);
  REQUIRE(bounds.num_variables() == rows.num_variables());
  REQUIRE(bounds.num_constraints() == rows.num_constraints() - 2);
  const Eigen::VectorXd z = rows.MakeGuess(Z2States(), Z2Controls(5));
  const Eigen::VectorXd c_rows = Constraints(&rows, z), c_bounds = Constraints(&bounds, z);
  CHECK(MaxAbs(c_bounds - c_rows.tail(c_rows.size() - 2)) <= 1e-15);
  CHECK(std::abs(bounds.Objective(z) - rows.Objective(z)) <= 1e-15);
  // x_0's bounds are the measured state; the other bounds are the problem's.
  Eigen::VectorXd lo_rows, up_rows, lo, up;
  rows.VariableBounds(&lo_rows, &up_rows);
  bounds.VariableBounds(&lo, &up);
  const int x0 = bounds.state_offset(0);
  CHECK(lo.segment(x0, 2) == bounds.x0());
  CHECK(up.segment(x0, 2) == bounds.x0());
  lo.segment(x0, 2) = lo_rows.segment(x0, 2);
  up.segment(x0, 2) = up_rows.segment(x0, 2);
  CHECK(lo == lo_rows);
  CHECK(up == up_rows);
}

TEST_CASE("direct shooting matches the spec's pendulum values", "[ocp]") {
  auto plant = MakePlant("pendulum");
  nmpc::DirectShooting tr(WithoutStateBounds(PendulumProblem(*plant)));
  SetZeroReference(&tr);
  Eigen::MatrixXd X, U;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(5);
  CHECK(std::abs(tr.Objective(z) - 27.91522962946675) <= 1e-9);
  tr.Extract(z, &X, &U);
  CHECK(std::abs(X(5, 0) - 0.104263405438) <= 1e-9);
  CHECK(std::abs(X(5, 1) - -2.985417300257) <= 1e-9);
  z = tr.MakeGuess(Eigen::MatrixXd(), Z2Controls(5));
  CHECK(std::abs(tr.Objective(z) - 22.335625224446318) <= 1e-9);
  tr.Extract(z, &X, &U);
  CHECK(std::abs(X(5, 0) - 0.226361890931) <= 1e-9);
  CHECK(std::abs(X(5, 1) - -2.387002369443) <= 1e-9);
}

TEST_CASE("Hermite-Simpson matches the spec's pendulum values", "[ocp]") {
  auto plant = MakePlant("pendulum");
  OptimalControlProblem p = PendulumProblem(*plant);
  {
    nmpc::HermiteSimpson tr(p);
    SetZeroReference(&tr);
    Eigen::VectorXd z = tr.MakeGuess(Eigen::MatrixXd(Eigen::RowVector2d(1, 0).replicate(6, 1)),
                                     Eigen::MatrixXd::Zero(6, 1));
    CHECK(std::abs(tr.Objective(z) - 6.0) <= 1e-12);
    std::vector<double> want = {0, 0};
    for (int k = 0; k < 5; ++k) {
      want.push_back(0.0);
      want.push_back(-12.382245541448);
    }
    RequireClose(Constraints(&tr, z), want, 1e-9);  // the reference's 3 zero rows are not declared
  }
  p.terminal_state_constraint = p.terminal_control_constraint = true;
  nmpc::HermiteSimpson tr(p);
  SetZeroReference(&tr);
  Eigen::MatrixXd U = Z2Controls(6);
  U(5, 0) = 3.0;
  Eigen::VectorXd z = tr.MakeGuess(Z2States(), U);
  CHECK(std::abs(tr.Objective(z) - 8.025) <= 1e-12);
  RequireClose(Constraints(&tr, z),
               {0, 0, 1.336620082781, -7.853663764739, 1.035660328353, -6.191648871583,
                0.734781403251, -4.41905968105, 0.433992089403, -2.546113566308, 0.133300273371,
                -0.58403063374, -0.5, 1.0, -3.0},
               1e-9);
}

TEST_CASE("RK4 step derivatives match central differences", "[ocp]") {
  auto plant = MakePlant("quadcopter");
  nmpc::Rk4Step step(*plant, 0.1, 2);
  const auto ws = plant->MakeWorkspace();
  Eigen::VectorXd x(12), u(4), lambda(12), next, next2;
  x << 0.1, -0.2, 0.3, 0.1, -0.2, 0.3, 0.5, -0.4, 0.3, 0.2, -0.1, 0.05;
  u << 4, 5, 6, 5.5;
  lambda << 0.3, -1, 0.5, 0.2, 0.7, -0.4, 1.1, -0.6, 0.25, 0.9, -0.8, 0.1;
  Eigen::MatrixXd A, B, H;
  step.Linearize(*ws, x, u, 0.2, &next, &A, &B);
  step.Evaluate(*ws, x, u, 0.2, &next2);
  CHECK(MaxAbs(next - next2) == 0.0);
  step.WeightedHessian(*ws, x, u, 0.2, lambda, &H);
  const double h = 1e-5;
  Eigen::MatrixXd J(12, 16), H_fd(16, 16);
  J << A, B;
  for (int j = 0; j < 16; ++j) {
    Eigen::VectorXd xp = x, xm = x, up = u, um = u;
    if (j < 12) {
      xp(j) += h;
      xm(j) -= h;
    } else {
      up(j - 12) += h;
      um(j - 12) -= h;
    }
    Eigen::MatrixXd Ap, Bp, Am, Bm;
    Eigen::VectorXd np, nm;
    step.Linearize(*ws, xp, up, 0.2, &np, &Ap, &Bp);
    step.Linearize(*ws, xm, um, 0.2, &nm, &Am, &Bm);
    Eigen::MatrixXd Jp(12, 16), Jm(12, 16);
    Jp << Ap, Bp;
    Jm << Am, Bm;
    CHECK(MaxAbs((np - nm) / (2 * h) - J.col(j)) / std::max(1.0, MaxAbs(J)) < 1e-8);
    H_fd.col(j) = (Jp - Jm).transpose() * lambda / (2 * h);
  }
  CHECK(MaxAbs(H - H_fd) / std::max(1.0, MaxAbs(H)) < 1e-7);
  CHECK(MaxAbs(H - H.transpose()) < 1e-12);
}

TEST_CASE("an RK4 step's results depend on its arguments only, not on the call order", "[ocp]") {
  // WeightedHessian takes its point: after Linearize at another point (or at
  // none) it is the Hessian at its own arguments, bit for bit what a fresh
  // step gives there, with any workspace of the plant.
  auto plant = MakePlant("quadcopter");
  const auto ws = plant->MakeWorkspace(), other_ws = plant->MakeWorkspace();
  Eigen::VectorXd x1 = Eigen::VectorXd::LinSpaced(12, -0.3, 0.4), x2 = x1.reverse();
  const Eigen::VectorXd u1 = Eigen::VectorXd::LinSpaced(4, 4.0, 6.0), u2 = u1.reverse();
  const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(12, 1.0, -1.0);
  Eigen::VectorXd next;
  Eigen::MatrixXd A, B, H_fresh1, H_fresh2, H;
  {
    nmpc::Rk4Step fresh(*plant, 0.1, 2);
    fresh.WeightedHessian(*ws, x1, u1, 0.2, lambda, &H_fresh1);
  }
  {
    nmpc::Rk4Step fresh(*plant, 0.1, 2);
    fresh.WeightedHessian(*ws, x2, u2, 0.5, lambda, &H_fresh2);
  }
  REQUIRE(MaxAbs(H_fresh1 - H_fresh2) > 0.0);
  nmpc::Rk4Step step(*plant, 0.1, 2);
  step.Linearize(*ws, x1, u1, 0.2, &next, &A, &B);
  step.WeightedHessian(*other_ws, x2, u2, 0.5, lambda, &H);  // not the linearised point
  CHECK(H == H_fresh2);
  step.WeightedHessian(*ws, x1, u1, 0.2, lambda, &H);
  CHECK(H == H_fresh1);
  step.Linearize(*ws, x2, u2, 0.5, &next, &A, &B);
  step.WeightedHessian(*ws, x2, u2, 0.7, lambda, &H);  // another t0 is another point
  nmpc::Rk4Step fresh(*plant, 0.1, 2);
  Eigen::MatrixXd H_fresh3;
  fresh.WeightedHessian(*ws, x2, u2, 0.7, lambda, &H_fresh3);
  CHECK(H == H_fresh3);
}

TEST_CASE("RK4 step: fixed-size and dynamic-size arithmetic agree", "[ocp]") {
  for (const std::string& type : nmpc::PlantTypeNames()) {
    INFO(type);
    auto plant = MakePlant(type);
    const int nx = plant->num_states(), nu = plant->num_controls();
    nmpc::Rk4Step fixed(*plant, 0.1, 2);
    nmpc::Rk4Step dynamic(*plant, 0.1, 2, nmpc::Rk4Step::Arithmetic::kDynamicSize);
    CHECK(fixed.fixed_size());
    CHECK(!dynamic.fixed_size());
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(nx, -0.4, 0.3);
    const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(nu, 1.0, 3.0);
    const Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(nx, 0.7, -0.9);
    const auto ws = plant->MakeWorkspace();
    Eigen::VectorXd n1, n2;
    Eigen::MatrixXd A1, B1, A2, B2, H1, H2;
    fixed.Linearize(*ws, x, u, 0.3, &n1, &A1, &B1);
    dynamic.Linearize(*ws, x, u, 0.3, &n2, &A2, &B2);
    // An Evaluate at another point must not disturb the remembered stages.
    fixed.Evaluate(*ws, x * 2.0, u * 0.5, 0.0, &n2);
    fixed.WeightedHessian(*ws, x, u, 0.3, lambda, &H1);
    dynamic.WeightedHessian(*ws, x, u, 0.3, lambda, &H2);
    dynamic.Linearize(*ws, x, u, 0.3, &n2, &A2, &B2);
    const double scale = std::max(1.0, MaxAbs(H2));
    CHECK(MaxAbs(n1 - n2) <= 1e-14);
    CHECK(MaxAbs(A1 - A2) <= 1e-13);
    CHECK(MaxAbs(B1 - B2) <= 1e-13);
    CHECK(MaxAbs(H1 - H2) <= 1e-13 * scale);
    CHECK(MaxAbs(H1) > 0.0);
  }
}

namespace {
// Van der Pol with a time-varying gain on u and a time-varying stiffness.
nmpc::EquationsSpec TimeVaryingEquations() {
  nmpc::EquationsSpec s = equation_models::VanDerPol();
  s.equations[1].second = "damp*v - p*(1 + 0.5*sin(3*t)) + u*cos(t)";
  return s;
}
}  // namespace

TEST_CASE("transcription derivatives match finite differences", "[ocp]") {
  REQUIRE_FALSE(nmpc::EquationsPlant(TimeVaryingEquations()).time_invariant());
  // Every registered method; its variants are the options it supports.
  const std::vector<std::string> methods = nmpc::TranscriptionMethodNames();
  struct PlantCase {
    std::shared_ptr<const Plant> plant;
    Eigen::VectorXd x_center, u_center;
    double spread;
  };
  std::vector<PlantCase> plants = {
      {MakePlant("pendulum"), Eigen::Vector2d(0.5, -0.3), Eigen::VectorXd::Constant(1, 0.5), 0.8},
      {MakePlant("quadcopter"), Eigen::VectorXd::Zero(12), Eigen::VectorXd::Constant(4, 4.905),
       0.3},
      {MakePlant("acrobot"), Eigen::Vector4d(0.3, -0.2, 0.1, 0.4),
       Eigen::VectorXd::Constant(1, 0.5), 0.5},
      {MakePlant("planar_quadrotor"), Eigen::VectorXd::Zero(6), Eigen::Vector2d(4.905, 4.905), 0.3},
      {std::make_shared<nmpc::AutoDiffPlant<UnicycleTestModel>>(), Eigen::Vector3d(0.3, -0.2, 0.4),
       Eigen::Vector2d(1.0, 0.5), 0.6},
      // Plants written as equations: one of the shipped ones, the issue's
      // Van der Pol, and one reading t (its stages differ in t).
      {std::make_shared<nmpc::EquationsPlant>(equation_models::Quadcopter()),
       Eigen::VectorXd::Zero(12), Eigen::VectorXd::Constant(4, 4.905), 0.3},
      {std::make_shared<nmpc::EquationsPlant>(equation_models::VanDerPol()),
       Eigen::Vector2d(0.5, -0.3), Eigen::VectorXd::Constant(1, 0.5), 0.8},
      {std::make_shared<nmpc::EquationsPlant>(TimeVaryingEquations()), Eigen::Vector2d(0.5, -0.3),
       Eigen::VectorXd::Constant(1, 0.5), 0.8},
  };
  unsigned seed = 11;
  for (const PlantCase& pc : plants) {
    const Plant* plant = pc.plant.get();
    for (const std::string& method : methods) {
      for (int variant = 0; variant < 4; ++variant) {
        OptimalControlProblem p = RandomWeights(*plant, seed);
        const nmpc::TranscriptionCapabilities& c = *nmpc::CapabilitiesOf(method);
        if (variant == 2 && !c.initial_state_option && !c.terminal_control_constraint) continue;
        if (variant == 3 && !c.control_hold_option) continue;
        if (variant == 1) p.dt_weighted = true;
        if (variant == 2 && c.initial_state_option)
          p.initial_state = OptimalControlProblem::InitialState::kBounds;
        else if (variant == 2) p.terminal_state_constraint = p.terminal_control_constraint = true;
        if (variant == 3) p.control_hold = OptimalControlProblem::ControlHold::kZeroOrder;
        // The terminal state row with the state knots' own variables.
        if (variant == 1 && c.terminal_state_constraint && !c.terminal_control_constraint)
          p.terminal_state_constraint = true;
        auto tr = MakeTranscription(method, p);
        for (int trial = 0; trial < 2; ++trial) {
          INFO(plant->type_name() << " " << method << " variant " << variant << " trial " << trial);
          RandomCase rc = Randomize(tr.get(), pc.x_center, pc.u_center, pc.spread, ++seed);
          CheckDerivatives(tr.get(), rc.z, rc.sigma, rc.lambda);
        }
      }
    }
  }
}

namespace {
// Path constraints over the plant's first two states and first control:
// state-only (soft l1 two-sided; soft l2), reading a control and t (hard),
// and a soft l1 one on a control expression (two slacks). With midpoints
// (Hermite-Simpson) the first two are also imposed at the midpoints.
std::shared_ptr<const nmpc::PathConstraints> TestPathConstraints(const Plant& plant,
                                                                 bool midpoints = false) {
  const std::string s0 = plant.state_names()[0], s1 = plant.state_names()[1];
  const std::string c0 = plant.control_names()[0];
  std::vector<nmpc::PathConstraintSpec> specs(4);
  specs[0].expr = "sin(" + s0 + ")*" + s1 + " + " + s0 + "^2";
  specs[0].lower = -1;
  specs[0].upper = 2;
  specs[0].soft = true;
  specs[0].weight = 3;
  specs[1].expr = c0 + "^2 + " + s0 + "*" + c0 + " + 0.1*t*" + s1;
  specs[1].upper = 3;
  specs[2].expr = s1;
  specs[2].lower = -1;
  specs[2].soft = true;
  specs[2].weight = 2;
  specs[2].penalty = nmpc::PathConstraintSpec::Penalty::kL2;
  specs[3].expr = "exp(0.1*" + s0 + ")*" + c0;
  specs[3].lower = -4;
  specs[3].upper = 4;
  specs[3].soft = true;
  specs[3].weight = 1.5;
  specs[0].at_midpoints = specs[1].at_midpoints = midpoints;
  return std::make_shared<const nmpc::PathConstraints>(specs, plant);
}
}  // namespace

TEST_CASE(
    "transcription derivatives with path constraints, slacks and R_du match finite "
    "differences",
    "[ocp][path]") {
  const std::vector<std::string> methods = {"direct_transcription", "direct_shooting",
                                            "hermite_simpson"};
  struct PlantCase {
    std::shared_ptr<const Plant> plant;
    Eigen::VectorXd x_center, u_center;
    double spread;
  };
  std::vector<PlantCase> plants = {
      {MakePlant("pendulum"), Eigen::Vector2d(0.5, -0.3), Eigen::VectorXd::Constant(1, 0.5), 0.8},
      {MakePlant("planar_quadrotor"), Eigen::VectorXd::Zero(6), Eigen::Vector2d(4.905, 4.905), 0.3},
      {std::make_shared<nmpc::AutoDiffPlant<UnicycleTestModel>>(), Eigen::Vector3d(0.3, -0.2, 0.4),
       Eigen::Vector2d(1.0, 0.5), 0.6},
      {std::make_shared<nmpc::EquationsPlant>(equation_models::VanDerPol()),
       Eigen::Vector2d(0.5, -0.3), Eigen::VectorXd::Constant(1, 0.5), 0.8},
  };
  unsigned seed = 101;
  for (const PlantCase& pc : plants) {
    const Plant* plant = pc.plant.get();
    const int nu = plant->num_controls();
    for (const std::string& method : methods) {
      for (int variant = 0; variant < (method == "hermite_simpson" ? 4 : 2); ++variant) {
        OptimalControlProblem p = RandomWeights(*plant, seed);
        p.path_constraints = TestPathConstraints(*plant, variant >= 2);
        if (variant == 3) p.control_hold = OptimalControlProblem::ControlHold::kZeroOrder;
        p.R_du = 0.3 * Eigen::MatrixXd::Identity(nu, nu);
        p.R_du(0, nu - 1) += 0.05;
        p.R_du(nu - 1, 0) += 0.05;
        if (variant == 1) p.dt_weighted = true;
        if (variant == 1 && method != "direct_shooting") p.terminal_state_constraint = true;
        auto tr = MakeTranscription(method, p);
        REQUIRE(tr->num_path_rows() > 0);
        REQUIRE(tr->num_slacks() > 0);
        for (int trial = 0; trial < 2; ++trial) {
          INFO(plant->type_name() << " " << method << " variant " << variant << " trial " << trial);
          RandomCase rc = Randomize(tr.get(), pc.x_center, pc.u_center, pc.spread, ++seed);
          std::mt19937 rng(seed);
          std::uniform_real_distribution<double> uni(-1.0, 1.0);
          for (int j = 0; j < tr->num_slacks(); ++j) rc.z(tr->slack_offset() + j) = uni(rng);
          tr->SetPreviousControl(trial == 0 ? Eigen::VectorXd() : Eigen::VectorXd(pc.u_center));
          CheckDerivatives(tr.get(), rc.z, rc.sigma, rc.lambda);
        }
      }
    }
  }
}

TEST_CASE("zero-order-hold Hermite-Simpson is consistent with a held control", "[ocp]") {
  // For a constant control the two holds coincide; for a varying control the
  // zero-order defects vanish on the exact ZOH trajectory to O(h^5) per interval.
  auto plant = MakePlant("pendulum");
  OptimalControlProblem p = PendulumProblem(*plant);
  p.N = 4;
  p.dt = 0.05;
  p.control_hold = OptimalControlProblem::ControlHold::kZeroOrder;
  nmpc::HermiteSimpson zoh(p);
  p.control_hold = OptimalControlProblem::ControlHold::kLinear;
  nmpc::HermiteSimpson lin(p);
  p.nh = 50;
  nmpc::DirectTranscription exact(p);  // fine RK4 as the ZOH truth
  Eigen::MatrixXd U(5, 1);
  U << 1.0, -2.0, 3.0, 0.5, 0.5;
  Eigen::MatrixXd X(5, 2);
  Eigen::VectorXd x = Eigen::Vector2d(0.3, 0.0);
  nmpc::Rk4Step fine(*plant, p.dt, 50);
  const auto ws = plant->MakeWorkspace();
  for (int k = 0; k <= 4; ++k) {
    X.row(k) = x.transpose();
    if (k < 4) {
      Eigen::VectorXd next;
      fine.Evaluate(*ws, x, U.row(k).transpose(), k * p.dt, &next);
      x = next;
    }
  }
  for (Transcription* tr : std::vector<Transcription*>{&zoh, &lin})
    tr->SetProblemData(0.0, X.row(0).transpose(), Eigen::MatrixXd::Zero(5, 2),
                       Eigen::MatrixXd::Zero(5, 1));
  const double zoh_defect = MaxAbs(Constraints(&zoh, zoh.MakeGuess(X, U)));
  const double lin_defect = MaxAbs(Constraints(&lin, lin.MakeGuess(X, U)));
  INFO("zoh " << zoh_defect << " linear " << lin_defect);
  CHECK(zoh_defect < 1e-4);
  CHECK(lin_defect > 100 * zoh_defect);
}

TEST_CASE("warm-start shift drops the first knot and repeats the last", "[ocp]") {
  auto plant = MakePlant("pendulum");
  auto tr = MakeTranscription("direct_transcription", PendulumProblem(*plant));
  Eigen::VectorXd z = tr->MakeGuess(Z2States(), Z2Controls(5));
  Eigen::MatrixXd X, U;
  tr->Extract(tr->Shift(z), &X, &U);
  CHECK(U(0, 0) == 1.0);
  CHECK(U(4, 0) == 2.5);
  CHECK(X(0, 0) == Approx(0.9));
  CHECK(X(5, 1) == Approx(-1.0));
  CHECK(tr->FirstControl(z)(0) == 0.5);
}

TEST_CASE("evaluation callbacks do not allocate", "[ocp]") {
  const std::shared_ptr<const Plant> plants[] = {
      MakePlant("quadcopter"),
      std::make_shared<nmpc::EquationsPlant>(equation_models::Quadcopter())};
  for (const auto& plant : plants)
    for (const std::string& method : nmpc::TranscriptionMethodNames())
      for (int path = 0; path < 2; ++path) {
        INFO(plant->type_name() << (path ? " with path constraints and R_du" : ""));
        OptimalControlProblem p = RandomWeights(*plant, 3);
        p.N = 10;
        if (path) {
          p.path_constraints = TestPathConstraints(*plant, method == "hermite_simpson");
          p.R_du = Eigen::MatrixXd::Identity(4, 4);
        }
        auto tr = MakeTranscription(method, p);
        if (path) tr->SetPreviousControl(Eigen::VectorXd::Constant(4, 4.9));
        RandomCase rc = Randomize(tr.get(), Eigen::VectorXd::Zero(12),
                                  Eigen::VectorXd::Constant(4, 4.9), 0.2, 5);
        Eigen::VectorXd g(tr->num_variables()), c(tr->num_constraints()),
            jv(tr->num_jacobian_nonzeros()), hv(tr->num_hessian_nonzeros());
        const long before = g_allocations.load();
        double J = tr->Objective(rc.z);
        tr->Gradient(rc.z, g);
        tr->Constraints(rc.z, c);
        tr->JacobianValues(rc.z, jv);
        tr->HessianValues(rc.z, 1.0, rc.lambda, hv);
        const long after = g_allocations.load();
        INFO(method << " allocations: " << (after - before));
        CHECK(after == before);
        CHECK(std::isfinite(J));
      }
}

TEST_CASE("interval workers run every index once, and the caller takes a late worker's share",
          "[ocp][threads]") {
  for (int threads : {1, 2, 3, 5}) {
    nmpc::IntervalWorkers workers(threads);
    CHECK(workers.num_threads() == threads);
    for (int count : {0, 1, 2, 7, 10, 64}) {
      for (int repeat = 0; repeat < 50; ++repeat) {  // many hand-offs, sleeping and spinning
        std::vector<std::atomic<int>> hits(count);
        std::vector<std::thread::id> owner(count);
        workers.ForEach(count, [&](int i) {
          hits[i].fetch_add(1);
          owner[i] = std::this_thread::get_id();
        });
        INFO("threads " << threads << " count " << count);
        for (int i = 0; i < count; ++i) REQUIRE(hits[i].load() == 1);
        if (threads == 1)
          for (int i = 0; i < count; ++i) CHECK(owner[i] == std::this_thread::get_id());
      }
    }
  }
  // The caller never waits for a worker's unstarted indices: while the
  // worker is held up in the one index it claimed, the caller runs all the
  // others (with fixed blocks it would wait for the worker's whole block,
  // and each of the worker's indices would be held up in turn).
  {
    nmpc::IntervalWorkers two(2);
    const std::thread::id caller = std::this_thread::get_id();
    for (int repeat = 0; repeat < 5; ++repeat) {
      const int count = 10;
      std::atomic<int> on_caller{0}, on_worker{0};
      two.ForEach(count, [&](int) {
        if (std::this_thread::get_id() == caller) {
          ++on_caller;
          return;
        }
        ++on_worker;
        YieldUntil([&] { return on_caller.load() >= count - 1; });
      });
      CHECK(on_worker.load() <= 1);
      CHECK(on_caller.load() + on_worker.load() == count);
    }
  }
  {
    // A loop longer than one job (a block word holds 16-bit indices).
    nmpc::IntervalWorkers two(2);
    const int count = 3 * 0xffff + 17;
    std::vector<std::atomic<int>> hits(count);
    two.ForEach(count, [&](int i) { hits[i].fetch_add(1); });
    int wrong = 0;
    for (int i = 0; i < count; ++i) wrong += hits[i].load() != 1;
    CHECK(wrong == 0);
  }
  CHECK_THROWS_AS(nmpc::IntervalWorkers(0), std::invalid_argument);
  CHECK_THROWS_AS(nmpc::IntervalWorkers(nmpc::IntervalWorkers::kMaxThreads + 1),
                  std::invalid_argument);
  // An exception on the calling thread propagates once every index has run
  // (a worker's would terminate the program, so only the caller throws).
  // A worker holds its first index until the caller has run one, so that
  // it cannot take all of them (it may take the caller's from the back).
  nmpc::IntervalWorkers two(2);
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> ran{0};
  std::atomic<bool> caller_ran{false};
  CHECK_THROWS_AS(two.ForEach(4,
                              [&](int) {
                                ++ran;
                                if (std::this_thread::get_id() == caller) {
                                  caller_ran = true;
                                  throw std::runtime_error("x");
                                }
                                YieldUntil([&] { return caller_ran.load(); });
                              }),
                  std::runtime_error);
  CHECK(ran.load() == 4);
  std::atomic<int> after{0};  // indices may run on either thread
  two.ForEach(4, [&](int i) {
    if (i < 2) ++after;
  });  // and the workers stay usable
  CHECK(after.load() == 2);
}

TEST_CASE("transcription values are bit-for-bit the same for any thread count", "[ocp][threads]") {
  const std::shared_ptr<const Plant> plants[] = {
      MakePlant("quadcopter"),
      std::make_shared<nmpc::EquationsPlant>(equation_models::Quadcopter())};
  for (const auto& plant : plants)
    for (const std::string& method : nmpc::TranscriptionMethodNames()) {
      INFO(plant->type_name());
      OptimalControlProblem p = RandomWeights(*plant, 7);
      p.N = 7;  // uneven blocks
      std::vector<Eigen::VectorXd> reference;
      for (int threads : {1, 2, 3}) {
        auto tr = MakeTranscription(method, p);
        tr->SetNumThreads(threads);
        CHECK(tr->num_threads() == threads);
        std::vector<Eigen::VectorXd> out;
        for (int trial = 0; trial < 3; ++trial) {
          RandomCase rc = Randomize(tr.get(), Eigen::VectorXd::Zero(12),
                                    Eigen::VectorXd::Constant(4, 4.9), 0.3, 40 + trial);
          Eigen::VectorXd g(tr->num_variables()), c(tr->num_constraints()),
              jv(tr->num_jacobian_nonzeros()), hv(tr->num_hessian_nonzeros());
          tr->Gradient(rc.z, g);
          tr->Constraints(rc.z, c);
          tr->JacobianValues(rc.z, jv);
          tr->HessianValues(rc.z, rc.sigma, rc.lambda, hv);
          out.push_back(Eigen::VectorXd::Constant(1, tr->Objective(rc.z)));
          out.insert(out.end(), {g, c, jv, hv});
        }
        if (threads == 1) {
          reference = out;
          continue;
        }
        INFO(method << " with " << threads << " threads");
        REQUIRE(out.size() == reference.size());
        for (std::size_t i = 0; i < out.size(); ++i) {
          REQUIRE(out[i].size() == reference[i].size());
          if (out[i].size() == 0) continue;  // DS has no constraints (and memcmp no null pointers)
          CHECK(std::memcmp(out[i].data(), reference[i].data(), sizeof(double) * out[i].size()) ==
                0);
        }
      }
    }
}

TEST_CASE("evaluation callbacks do not allocate with worker threads", "[ocp][threads]") {
  const std::shared_ptr<const Plant> plants[] = {
      MakePlant("quadcopter"),
      std::make_shared<nmpc::EquationsPlant>(equation_models::Quadcopter())};
  for (const auto& plant : plants)
    for (const std::string& method : {"direct_transcription", "direct_shooting"}) {
      INFO(plant->type_name());
      OptimalControlProblem p = RandomWeights(*plant, 3);
      p.N = 10;
      auto tr = MakeTranscription(method, p);
      tr->SetNumThreads(2);
      RandomCase rc =
          Randomize(tr.get(), Eigen::VectorXd::Zero(12), Eigen::VectorXd::Constant(4, 4.9), 0.2, 5);
      Eigen::VectorXd g(tr->num_variables()), c(tr->num_constraints()),
          jv(tr->num_jacobian_nonzeros()), hv(tr->num_hessian_nonzeros());
      auto evaluate = [&] {
        tr->Objective(rc.z);
        tr->Gradient(rc.z, g);
        tr->Constraints(rc.z, c);
        tr->JacobianValues(rc.z, jv);
        tr->HessianValues(rc.z, 1.0, rc.lambda, hv);
      };
      // Every slot's plant workspace was made and sized by SetNumThreads, so
      // even the first evaluation does not allocate (nor grow a tape on a
      // worker while the calling thread waits).
      for (int round = 0; round < 2; ++round) {
        const long before = g_allocations.load();
        evaluate();
        const long after = g_allocations.load();
        INFO(method << " round " << round << " allocations: " << (after - before));
        CHECK(after == before);
        rc.z *= 1.01;
      }
    }
}

TEST_CASE("interval workers give each running body its thread's slot, never shared",
          "[ocp][threads]") {
  // body(i, slot): slot 0 is the calling thread; a slot runs one body at a
  // time and always on the same thread (so a per-slot workspace is never
  // used by two threads at once).
  for (int threads : {1, 2, 4}) {
    nmpc::IntervalWorkers workers(threads);
    std::vector<std::atomic<int>> busy(threads);
    std::vector<std::thread::id> slot_thread(threads);
    std::vector<std::atomic<bool>> seen(threads);
    std::mutex mutex;
    bool overlap = false, moved = false, out_of_range = false;
    for (int repeat = 0; repeat < 20; ++repeat)
      workers.ForEach(16, [&](int, int slot) {
        if (slot < 0 || slot >= threads) {
          std::lock_guard<std::mutex> lock(mutex);
          out_of_range = true;
          return;
        }
        if (busy[slot].fetch_add(1) != 0) overlap = true;
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (!seen[slot]) slot_thread[slot] = std::this_thread::get_id();
          else if (slot_thread[slot] != std::this_thread::get_id()) moved = true;
          seen[slot] = true;
        }
        std::this_thread::yield();
        busy[slot].fetch_sub(1);
      });
    INFO("threads " << threads);
    CHECK_FALSE(out_of_range);
    CHECK_FALSE(overlap);
    CHECK_FALSE(moved);
    if (seen[0]) CHECK(slot_thread[0] == std::this_thread::get_id());
  }
}

TEST_CASE("the transcription table's NLP size is each transcription's layout", "[ocp]") {
  auto plant = MakePlant("quadcopter");
  for (const std::string& method : nmpc::TranscriptionMethodNames())
    for (int N : {1, 7, 20}) {
      INFO(method << " N = " << N);
      OptimalControlProblem p = RandomWeights(*plant, 3);
      p.N = N;
      auto tr = MakeTranscription(method, p);
      const nmpc::TranscriptionCapabilities* caps = nmpc::CapabilitiesOf(method);
      REQUIRE(caps != nullptr);
      CHECK(caps->NlpVariables(N, 12, 4) == tr->num_variables());
    }
}
