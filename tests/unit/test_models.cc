// Plants: right-hand sides against the spec's values (section 10), and the
// AutoDiff Jacobians and weighted Hessians against central differences.
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "equation_models.h"
#include "nmpc_sim/models/acrobot.h"
#include "nmpc_sim/models/autodiff_plant.h"
#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/hessian_structure.h"
#include "nmpc_sim/models/lanes.h"
#include "nmpc_sim/models/pendulum.h"
#include "nmpc_sim/models/planar_quadrotor.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/models/plant_registry.h"
#include "nmpc_sim/models/plant_wrapper.h"
#include "nmpc_sim/models/quadcopter.h"
#include "nmpc_sim/models/tape_ad.h"
#include "nmpc_sim/ocp/rk4_step.h"
#include "nmpc_sim/runner/controllers/nmpc_entry.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/scenario/scenario_plant.h"

using nmpc::MakePlant;
using nmpc::Plant;

namespace {

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(v.size());
  int i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

double MaxAbs(const Eigen::MatrixXd& m) { return m.size() ? m.cwiseAbs().maxCoeff() : 0.0; }

// Central differences of f and of mu' J in v = [x; u].
void CheckDerivatives(const Plant& plant, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  const int nx = plant.num_states(), nu = plant.num_controls(), nv = nx + nu;
  const auto ws = plant.MakeWorkspace();
  Eigen::VectorXd f, f_lin;
  Eigen::MatrixXd fx, fu, jac, hess;
  plant.Linearize(*ws, x, u, 0.0, &f_lin, &fx, &fu);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Eigen::VectorXd mu(nx);
  for (int i = 0; i < nx; ++i) mu(i) = normal(rng);
  plant.WeightedHessian(*ws, x, u, 0.0, mu, &f, &jac, &hess);
  Eigen::MatrixXd hess_only;
  plant.WeightedHessianOnly(*ws, x, u, 0.0, mu, &hess_only);
  REQUIRE(MaxAbs(hess_only - hess) <= 1e-15 * std::max(1.0, MaxAbs(hess)));
  plant.Dynamics(*ws, x, u, 0.0, &f);
  REQUIRE(MaxAbs(f - f_lin) == 0.0);
  REQUIRE(MaxAbs(jac.leftCols(nx) - fx) == 0.0);
  REQUIRE(MaxAbs(jac.rightCols(nu) - fu) == 0.0);

  auto eval = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out;
    plant.Dynamics(*ws, v.head(nx), v.tail(nu), 0.0, &out);
    return out;
  };
  auto weighted_gradient = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd fv;
    Eigen::MatrixXd a, b;
    plant.Linearize(*ws, v.head(nx), v.tail(nu), 0.0, &fv, &a, &b);
    Eigen::MatrixXd j(nx, nv);
    j << a, b;
    return Eigen::VectorXd(j.transpose() * mu);
  };
  Eigen::VectorXd v(nv);
  v << x, u;
  const double h = 1e-6;
  Eigen::MatrixXd jac_fd(nx, nv), hess_fd(nv, nv);
  for (int j = 0; j < nv; ++j) {
    Eigen::VectorXd vp = v, vm = v;
    vp(j) += h;
    vm(j) -= h;
    jac_fd.col(j) = (eval(vp) - eval(vm)) / (2 * h);
    hess_fd.col(j) = (weighted_gradient(vp) - weighted_gradient(vm)) / (2 * h);
  }
  const double jscale = std::max(1.0, MaxAbs(jac));
  const double hscale = std::max(1.0, MaxAbs(hess));
  CHECK(MaxAbs(jac - jac_fd) / jscale < 1e-6);
  CHECK(MaxAbs(hess - hess_fd) / hscale < 1e-6);
  CHECK(MaxAbs(hess - hess.transpose()) < 1e-12);
}

}  // namespace

TEST_CASE("quadcopter right-hand side matches the spec", "[models]") {
  auto plant = MakePlant("quadcopter");
  REQUIRE(plant->num_states() == 12);
  REQUIRE(plant->num_controls() == 4);
  const Eigen::VectorXd x = Vec({0.1, -0.2, 0.3, 0.1, -0.2, 0.3, 0.5, -0.4, 0.3, 0.2, -0.1, 0.05});
  const Eigen::VectorXd u = Vec({4, 5, 6, 5.5});
  const Eigen::VectorXd expected =
      Vec({0.5, -0.4, 0.3, 0.2, -0.1, 0.05, -1.633287062907, -1.576367979387, 0.185495853819,
           0.132223417657, 0.653326541168, 0.176677397464});
  Eigen::VectorXd xdot;
  plant->Dynamics(*plant->MakeWorkspace(), x, u, 0.0, &xdot);
  CHECK(MaxAbs(xdot - expected) < 1e-10);
  CheckDerivatives(*plant, x, u);

  // Hover: u_i = m g / (4 k) = 4.905 balances gravity.
  plant->Dynamics(*plant->MakeWorkspace(), Eigen::VectorXd::Zero(12),
                  Eigen::VectorXd::Constant(4, 4.905), 0.0, &xdot);
  CHECK(MaxAbs(xdot) < 1e-12);
}

TEST_CASE("acrobot right-hand side matches the spec", "[models]") {
  const Eigen::VectorXd x = Vec({0.3, -0.2, 0.5, -0.4});
  const Eigen::VectorXd u = Vec({1.0});
  Eigen::VectorXd xdot;
  auto notebook = MakePlant("acrobot");
  notebook->Dynamics(*notebook->MakeWorkspace(), x, u, 0.0, &xdot);
  CHECK(MaxAbs(xdot - Vec({0.5, -0.4, -8.844795475089, 15.415314233261})) < 1e-10);
  CheckDerivatives(*notebook, x, u);

  // The spec's "class defaults" have negative inertias, which the factory
  // (rightly) rejects; the equations are checked on the model directly.
  nmpc::AcrobotModel::Parameters spec_class;
  spec_class.m1 = 2.4367;
  spec_class.m2 = 0.6178;
  spec_class.l1 = 0.2563;
  spec_class.lc1 = 1.6738;
  spec_class.lc2 = 1.5651;
  spec_class.I1 = -4.7443;
  spec_class.I2 = -1.0068;
  spec_class.g = 9.81;
  auto class_defaults = std::make_shared<nmpc::AutoDiffPlant<nmpc::AcrobotModel>>(spec_class);
  CHECK_THROWS_WITH(
      MakePlant("acrobot", {{"I1", -4.7443}}),
      Catch::Contains("parameter I1 (inertia of link 1 about the shoulder) must be > 0"));
  class_defaults->Dynamics(*class_defaults->MakeWorkspace(), x, u, 0.0, &xdot);
  CHECK(MaxAbs(xdot - Vec({0.5, -0.4, 2.856264057369, -2.232116392021})) < 1e-10);

  // The torque is applied (the reference's scalar-torque bug is not reproduced).
  Eigen::VectorXd xdot0;
  notebook->Dynamics(*notebook->MakeWorkspace(), x, Vec({0.0}), 0.0, &xdot0);
  CHECK(std::abs(xdot(3) - xdot0(3)) > 1e-3);
}

TEST_CASE("pendulum and planar quadrotor dynamics and derivatives", "[models]") {
  auto pendulum = MakePlant("pendulum", {{"b", 0.3}});
  Eigen::VectorXd xdot;
  pendulum->Dynamics(*pendulum->MakeWorkspace(), Vec({1.0, 0.5}), Vec({2.0}), 0.0, &xdot);
  CHECK(xdot(0) == Approx(0.5));
  CHECK(xdot(1) == Approx(-9.81 * std::sin(1.0) - 0.3 * 0.5 + 2.0).epsilon(1e-14));
  CheckDerivatives(*pendulum, Vec({1.0, 0.5}), Vec({2.0}));

  auto pq = MakePlant("planar_quadrotor");
  pq->Dynamics(*pq->MakeWorkspace(), Eigen::VectorXd::Zero(6), Vec({4.905, 4.905}), 0.0, &xdot);
  CHECK(MaxAbs(xdot) < 1e-12);
  Eigen::VectorXd f;
  Eigen::MatrixXd A, B;
  pq->Linearize(*pq->MakeWorkspace(), Eigen::VectorXd::Zero(6), Vec({4.905, 4.905}), 0.0, &f, &A,
                &B);
  CHECK(A(0, 3) == 1.0);
  CHECK(A(3, 2) == Approx(-9.81));
  CHECK(B(4, 0) == 1.0);
  CHECK(B(5, 1) == -0.5);
  CheckDerivatives(*pq, Vec({0.1, 0.2, 0.7, -0.3, 0.4, 0.5}), Vec({3.0, 6.0}));
}

TEST_CASE("equation plants' derivatives match central differences", "[models][expr]") {
  const nmpc::EquationsPlant vdp(equation_models::VanDerPol());
  CheckDerivatives(vdp, Vec({0.7, -1.2}), Vec({0.4}));
  const nmpc::EquationsPlant pendulum(equation_models::Pendulum(1.0, 9.81, 1.0, 0.3));
  CheckDerivatives(pendulum, Vec({1.0, 0.5}), Vec({2.0}));
  const nmpc::EquationsPlant acrobot(equation_models::Acrobot());
  CheckDerivatives(acrobot, Vec({0.3, -0.2, 0.1, 0.4}), Vec({0.5}));
  const nmpc::EquationsPlant pq(equation_models::PlanarQuadrotor());
  CheckDerivatives(pq, Vec({0.1, 0.2, 0.7, -0.3, 0.4, 0.5}), Vec({3.0, 6.0}));
  const nmpc::EquationsPlant quad(equation_models::Quadcopter());
  CheckDerivatives(quad, Vec({0.1, -0.2, 0.3, 0.2, -0.3, 0.4, 0.5, -0.1, 0.2, 0.3, -0.2, 0.1}),
                   Vec({4.0, 5.0, 6.0, 4.5}));
}

// The factory over shipped scenarios: every equations plant under scenarios/
// (the shipped plants as equations, and the systems written only as
// equations: cart-pole, car, CSTR) is checked as it is read, so a new
// scenario is tested by being shipped. Points: x0 and two random points
// about it (steps scaled to each state's size), random controls about the
// middle of the scenario's control bounds where it has them.
TEST_CASE("every shipped equations plant's derivatives match central differences",
          "[models][expr]") {
  namespace fs = std::filesystem;
  const fs::path source = NMPC_SIM_SOURCE_DIR;
  int plants = 0;
  for (const fs::path dir : {source / "scenarios", source / "scenarios" / "equations"}) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() != ".yaml") continue;
      const nmpc::Scenario s = nmpc::LoadScenario(entry.path().string());
      if (s.plant.type != "equations") continue;
      INFO(entry.path().filename().string());
      const auto plant = nmpc::MakeScenarioPlant(s.plant);
      const int nx = plant->num_states(), nu = plant->num_controls();
      Eigen::VectorXd x0 = s.plant.x0.values;
      if (x0.size() != nx) x0 = Eigen::VectorXd::Zero(nx);
      Eigen::VectorXd u_mid = Eigen::VectorXd::Zero(nu);
      const nmpc::VectorSpec* lower = nullptr;
      const nmpc::VectorSpec* upper = nullptr;
      if (const auto* n = s.controller ? s.controller->Find<nmpc::NmpcSpec>() : nullptr)
        lower = &n->u_lower, upper = &n->u_upper;
      if (s.trajopt) lower = &s.trajopt->u_lower, upper = &s.trajopt->u_upper;
      if (lower && lower->is_set && upper && upper->is_set)
        u_mid = (lower->Resolve(nu, 0.0) + upper->Resolve(nu, 0.0)) / 2;
      std::mt19937 rng(11);
      std::normal_distribution<double> normal;
      for (int k = 0; k < 3; ++k) {
        Eigen::VectorXd x = x0, u = u_mid;
        if (k > 0) {
          for (int i = 0; i < nx; ++i) x(i) += 0.2 * (1 + 0.05 * std::abs(x0(i))) * normal(rng);
          for (int i = 0; i < nu; ++i) u(i) += 0.5 * (1 + 0.05 * std::abs(u_mid(i))) * normal(rng);
        }
        INFO("point " << k);
        CheckDerivatives(*plant, x, u);
      }
      ++plants;
    }
  }
  CHECK(plants >= 9);  // 5 under scenarios/equations, 4 systems
}

// The factory over the registry: every registered plant (a program's own
// included: tests/registry_dummies) at three points, the states spread over
// [-0.4, 0.3] and the controls over [1, 3] (off any equilibrium, so that
// every term of the dynamics is exercised), then shifted.
TEST_CASE("every registered plant's derivatives match central differences", "[models]") {
  for (const nmpc::PlantRegistration& r : nmpc::RegisteredPlants()) {
    INFO(r.name);
    auto plant = r.make({});
    const int nx = plant->num_states(), nu = plant->num_controls();
    for (int k = 0; k < 3; ++k) {
      INFO("point " << k);
      const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(nx, -0.4, 0.3).array() + 0.2 * k;
      const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(nu, 1.0, 3.0).array() - 0.5 * k;
      CheckDerivatives(*plant, x, u);
    }
  }
}

TEST_CASE("every plant names its states and controls with one unit each, and ranges its parameters",
          "[models]") {
  for (const std::string& type : nmpc::PlantTypeNames()) {
    INFO(type);
    auto plant = MakePlant(type);
    CHECK(plant->state_names().size() == static_cast<size_t>(plant->num_states()));
    CHECK(plant->state_units().size() == static_cast<size_t>(plant->num_states()));
    CHECK(plant->control_names().size() == static_cast<size_t>(plant->num_controls()));
    CHECK(plant->control_units().size() == static_cast<size_t>(plant->num_controls()));
    for (const auto& u : plant->state_units()) CHECK_FALSE(u.empty());
    for (const auto& u : plant->control_units()) CHECK_FALSE(u.empty());
    for (const nmpc::ParameterInfo& p : plant->parameters()) {
      INFO(p.name);
      CHECK(p.Admits(p.value));  // the defaults are inside their own ranges
      CHECK_FALSE(p.Admits(std::numeric_limits<double>::quiet_NaN()));
      CHECK_FALSE(p.Admits(std::numeric_limits<double>::infinity()));
      CHECK_FALSE(p.Admits(1e308));
      CHECK_FALSE(p.Admits(-1.0));  // no parameter of a shipped plant may be negative
      CHECK_THROWS_AS(MakePlant(type, {{p.name, -1.0}}), std::invalid_argument);
    }
  }
}

TEST_CASE("unknown plants and parameters are rejected", "[models]") {
  CHECK_THROWS_AS(MakePlant("hovercraft"), std::invalid_argument);
  CHECK_THROWS_AS(MakePlant("pendulum", {{"mass", 1.0}}), std::invalid_argument);
}

TEST_CASE("AD sparsity: Jacobian structure and nonlinear variables cover every nonzero",
          "[models]") {
  for (const std::string& type : nmpc::PlantTypeNames()) {
    INFO(type);
    auto plant = MakePlant(type);
    const int nx = plant->num_states(), nu = plant->num_controls(), nv = nx + nu;
    const std::vector<std::vector<int>> structure = nmpc::JacobianStructure(*plant);
    const std::vector<int> nonlinear = nmpc::NonlinearVariables(*plant);
    REQUIRE(static_cast<int>(structure.size()) == nx);
    Eigen::MatrixXd seen_j = Eigen::MatrixXd::Zero(nx, nv), seen_h = Eigen::MatrixXd::Zero(nv, nv);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    const auto ws = plant->MakeWorkspace();
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd x(nx), u(nu), mu(nx), f;
      for (int i = 0; i < nx; ++i) x(i) = uniform(rng), mu(i) = uniform(rng);
      for (int i = 0; i < nu; ++i) u(i) = 2.0 + uniform(rng);
      Eigen::MatrixXd jac, hess;
      plant->WeightedHessian(*ws, x, u, 0.0, mu, &f, &jac, &hess);
      seen_j += jac.cwiseAbs();
      seen_h += hess.cwiseAbs();
    }
    // Every entry that is ever nonzero is structural (a structural entry may
    // be zero for some parameter values: the pendulum's damping b = 0).
    Eigen::MatrixXd mask_j = Eigen::MatrixXd::Zero(nx, nv);
    for (int i = 0; i < nx; ++i)
      for (int j : structure[i]) mask_j(i, j) = 1.0;
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < nv; ++j)
        if (seen_j(i, j) != 0.0) CHECK(mask_j(i, j) != 0.0);
    if (type == "quadcopter") CHECK(mask_j.sum() == (seen_j.array() != 0.0).count());
    // The Hessian vanishes outside the nonlinear variables' rows and columns,
    // and every nonlinear variable has some nonzero second derivative.
    std::vector<bool> is_nonlinear(nv, false);
    for (int j : nonlinear) is_nonlinear[j] = true;
    for (int p = 0; p < nv; ++p) {
      if (!is_nonlinear[p]) CHECK(seen_h.row(p).isZero(0.0));
      else CHECK(!seen_h.row(p).isZero(0.0));
    }
  }
}

namespace {

// Test-only models for the lane kernel: one whose Rhs branches on its values
// (lanes can disagree) and one that reads t (no kTimeInvariant).
// What both share: two states, one control, no parameters.
struct TwoStateTestModel {
  static constexpr int kNumStates = 2;
  static constexpr int kNumControls = 1;
  struct Parameters {};
  static std::vector<std::string> StateNames() { return {"a", "b"}; }
  static std::vector<std::string> ControlNames() { return {"u"}; }
  static std::vector<std::string> StateUnits() { return {"1", "1"}; }
  static std::vector<std::string> ControlUnits() { return {"1"}; }
  static std::vector<nmpc::ParameterInfo> Describe(const Parameters&) { return {}; }
  static bool Assign(const std::string&, double, Parameters*) { return false; }
};

struct BranchingModel : TwoStateTestModel {
  static constexpr bool kTimeInvariant = true;
  static const char* TypeName() { return "branching"; }
  template <typename T>
  static void Rhs(const Parameters&, const Eigen::Matrix<T, 2, 1>& x,
                  const Eigen::Matrix<T, 1, 1>& u, double, Eigen::Matrix<T, 2, 1>* xdot) {
    using std::sin;
    if (x(0) > 0.0) (*xdot)(0) = x(0) * x(1) * u(0);
    else (*xdot)(0) = sin(x(1)) - x(0) * x(0);
    (*xdot)(1) = x(1) * u(0) * u(0);
  }
};

struct TimeVaryingModel : TwoStateTestModel {
  static const char* TypeName() { return "time_varying"; }
  template <typename T>
  static void Rhs(const Parameters&, const Eigen::Matrix<T, 2, 1>& x,
                  const Eigen::Matrix<T, 1, 1>& u, double t, Eigen::Matrix<T, 2, 1>* xdot) {
    using std::cos;
    (*xdot)(0) = x(0) * x(1) * (1.0 + t);
    (*xdot)(1) = cos(x(0) * t) * u(0);
  }
};

// NonlinearWeightedHessians at `count` points against WeightedHessianOnly
// point by point, restricted to the nonlinear variables; returns how many
// points were evaluated one at a time (AdKernels::LaneCounts).
// x0_sign > 0 / < 0 fixes the sign of x(0) for every point; 0 alternates it
// (+, -, +, ...) so that a branch on x(0) splits every block of lanes.
template <typename Model>
long CheckBatchedHessians(const nmpc::AutoDiffPlant<Model>& plant, nmpc::PlantWorkspace& ws,
                          int count, std::mt19937* rng, bool distinct_times, int x0_sign = 1) {
  const std::vector<int>& S = plant.nonlinear_variables();
  const int nx = plant.num_states(), nu = plant.num_controls(), m = static_cast<int>(S.size());
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd X(nx, count), Mu(nx, count), W;
  Eigen::VectorXd u(nu);
  std::vector<double> t(count);
  for (int i = 0; i < nu; ++i) u(i) = 2.0 + uniform(*rng);
  for (int l = 0; l < count; ++l) {
    for (int i = 0; i < nx; ++i) X(i, l) = uniform(*rng), Mu(i, l) = uniform(*rng);
    const double sign = x0_sign != 0 ? x0_sign : (l % 2 == 0 ? 1.0 : -1.0);
    X(0, l) = sign * (0.1 + std::abs(X(0, l)));
    t[l] = distinct_times ? 0.1 * l : 0.3;
  }
  const auto before = plant.lane_counts(ws);
  plant.NonlinearWeightedHessians(ws, X, u, t.data(), Mu, &W);
  const auto after = plant.lane_counts(ws);
  REQUIRE(W.rows() == m);
  REQUIRE(W.cols() == count * m);
  for (int l = 0; l < count; ++l) {
    Eigen::MatrixXd full;
    plant.WeightedHessianOnly(ws, X.col(l), u, t[l], Mu.col(l), &full);
    Eigen::MatrixXd expected(m, m);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) expected(a, b) = full(S[a], S[b]);
    INFO("point " << l << " of " << count);
    // Each lane does the scalar kernel's operations.
    CHECK(MaxAbs(W.middleCols(l * m, m) - expected) <= 1e-15 * std::max(1.0, MaxAbs(expected)));
  }
  return after.scalar_points - before.scalar_points;
}

// Blocks of 8 lanes while more than 4 points are left, then one block of 4
// lanes, and a single last point alone.
long ExpectedScalarPoints(int count) { return count % 8 == 1 ? 1 : 0; }

template <typename Model>
void CheckShippedModelLanes(std::mt19937* rng) {
  const nmpc::AutoDiffPlant<Model> plant;
  const auto ws = plant.MakeWorkspace();
  INFO(Model::TypeName());
  for (int count : {1, 2, 3, 4, 5, 8, 9, 12, 16, 17}) {
    INFO("count " << count);
    const long before = plant.lane_counts(*ws).lane_blocks;
    CHECK(CheckBatchedHessians(plant, *ws, count, rng, true) == ExpectedScalarPoints(count));
    if (count > 1) CHECK(plant.lane_counts(*ws).lane_blocks > before);
  }
}

// A Plant that forwards to an AutoDiffPlant but does not say its structure
// (so Rk4Step takes one full Hessian per stage). A wrapper, for its
// workspace (the inner plant's); NonlinearVariables asks the plant itself.
class OpaquePlant final : public nmpc::PlantWrapper {
 public:
  explicit OpaquePlant(const Plant& inner) : inner_(inner) {}
  const Plant& wrapped() const override { return inner_; }
  const std::string& type_name() const override { return inner_.type_name(); }
  int num_states() const override { return inner_.num_states(); }
  int num_controls() const override { return inner_.num_controls(); }
  const std::vector<std::string>& state_names() const override { return inner_.state_names(); }
  const std::vector<std::string>& control_names() const override { return inner_.control_names(); }
  const std::vector<std::string>& state_units() const override { return inner_.state_units(); }
  const std::vector<std::string>& control_units() const override { return inner_.control_units(); }
  std::vector<nmpc::ParameterInfo> parameters() const override { return inner_.parameters(); }

 protected:
  static nmpc::PlantWorkspace& Inner(nmpc::PlantWorkspace& ws) {
    return *static_cast<Workspace&>(ws).wrapped;
  }
  void DoDynamics(nmpc::PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                  double t, Eigen::VectorXd* xdot) const override {
    inner_.Dynamics(Inner(ws), x, u, t, xdot);
  }
  void DoLinearize(nmpc::PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                   double t, Eigen::VectorXd* f, Eigen::MatrixXd* fx,
                   Eigen::MatrixXd* fu) const override {
    inner_.Linearize(Inner(ws), x, u, t, f, fx, fu);
  }
  void DoWeightedHessian(nmpc::PlantWorkspace& ws, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                         Eigen::VectorXd* f, Eigen::MatrixXd* jacobian,
                         Eigen::MatrixXd* hessian) const override {
    inner_.WeightedHessian(Inner(ws), x, u, t, mu, f, jacobian, hessian);
  }

 private:
  const Plant& inner_;
};

}  // namespace

TEST_CASE("a reused tape slot reads zero outside its new node's support", "[models]") {
  // Slots keep their tangents between recordings and zero only the entries
  // their previous node wrote that the new one does not (tape_ad.h).
  nmpc::ad::HessianTape<4> tape;
  for (int width : {4, 2, 4}) {
    INFO("width " << width);
    tape.Clear();
    const int x0 = tape.Leaf(0), x1 = tape.Leaf(1), x2 = tape.Leaf(2);
    tape.LinearBinary(x0, x1, 2.0, 3.0);  // slot 3: support {0, 1}
    tape.Clear(width);
    const int y2 = tape.Leaf(2), y3 = tape.Leaf(3);  // slots 0, 1 now inputs 2, 3
    (void)x2;
    const int n = tape.LinearBinary(y2, y3, 5.0, 7.0);  // slot 2 reused: support {2, 3}
    const int m = tape.Product(y2, n, 1.5, 2.5);        // slot 3 reused: support {2, 3}
    for (int slot : {y2, y3, n, m}) {
      const auto& t = tape.tangent(slot);
      for (int i = 0; i < width; ++i)
        if (!(tape.node(slot).support >> i & 1)) CHECK(t[i] == 0.0);
    }
    if (width == 4) {
      CHECK(tape.tangent(n)[2] == 5.0);
      CHECK(tape.tangent(n)[3] == 7.0);
      CHECK(tape.tangent(y2)[2] == 1.0);
    }
  }
}

TEST_CASE("lane-batched stage Hessians equal the point-by-point kernel", "[models]") {
  std::mt19937 rng(11);
  // 1 (scalar), 2..4 (the few-lanes block), 8 and more (full blocks + rest).
  CheckShippedModelLanes<nmpc::QuadcopterModel>(&rng);
  CheckShippedModelLanes<nmpc::AcrobotModel>(&rng);
  CheckShippedModelLanes<nmpc::PendulumModel>(&rng);
  CheckShippedModelLanes<nmpc::PlanarQuadrotorModel>(&rng);
}

TEST_CASE("lane-batched Hessians fall back where lanes branch apart or t differs", "[models]") {
  std::mt19937 rng(5);
  const nmpc::AutoDiffPlant<BranchingModel> branching;
  const auto ws = branching.MakeWorkspace();
  for (int count : {2, 4, 8, 9}) {
    INFO("count " << count);
    // x(0) of alternating sign: every block's lanes disagree at the branch
    // and all its points are redone one at a time.
    CHECK(CheckBatchedHessians(branching, *ws, count, &rng, false, 0) == count);
    // One side of the branch for all: lanes.
    CHECK(CheckBatchedHessians(branching, *ws, count, &rng, false, -1) ==
          ExpectedScalarPoints(count));
    CHECK(CheckBatchedHessians(branching, *ws, count, &rng, false, 1) ==
          ExpectedScalarPoints(count));
  }
  {
    // The divergence flag is the recording's (the tape's), raised by a
    // comparison whose lanes disagree and cleared with the tape.
    using S = nmpc::ad::TapeScalar<1, nmpc::ad::Lanes<2>>;
    nmpc::ad::HessianTape<1, nmpc::ad::Lanes<2>> tape;
    tape.Clear();
    nmpc::ad::Lanes<2> v;
    v[0] = -1.0;
    v[1] = 1.0;
    const S a(v, tape.Leaf(0), &tape);
    CHECK(a < 2.0);
    CHECK_FALSE(tape.diverged());
    CHECK_FALSE(a > 0.0);  // lane 0's answer
    CHECK(tape.diverged());
    tape.Clear();
    CHECK_FALSE(tape.diverged());
    CHECK_FALSE(S(nmpc::ad::Lanes<2>(1.0)) > 2.0);  // constants: every lane alike
    bool flag = false;
    CHECK_FALSE(nmpc::ad::Compare(v, nmpc::ad::Lanes<2>(0.0), std::greater<>(), &flag));
    CHECK(flag);
  }
  const nmpc::AutoDiffPlant<TimeVaryingModel> time_varying;
  const auto tv_ws = time_varying.MakeWorkspace();
  for (int count : {2, 4, 8, 9}) {
    INFO("count " << count);
    CHECK(CheckBatchedHessians(time_varying, *tv_ws, count, &rng, true) == count);  // t differs
    CHECK(CheckBatchedHessians(time_varying, *tv_ws, count, &rng, false) ==
          ExpectedScalarPoints(count));
  }
}

TEST_CASE("RK4 step Hessian is the same from a plant that does not say its structure", "[models]") {
  auto plant = MakePlant("quadcopter");
  const OpaquePlant opaque(*plant);
  REQUIRE(nmpc::NonlinearVariables(opaque).size() == 16);  // every variable
  nmpc::Rk4Step direct(*plant, 0.1, 2), forwarded(opaque, 0.1, 2);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  Eigen::VectorXd x(12), u(4), lambda(12), x_next;
  for (int i = 0; i < 12; ++i) x(i) = uniform(rng), lambda(i) = uniform(rng);
  for (int i = 0; i < 4; ++i) u(i) = 5.0 + uniform(rng);
  Eigen::MatrixXd A, B, H_direct, H_forwarded;
  const auto ws = plant->MakeWorkspace(), opaque_ws = opaque.MakeWorkspace();
  direct.WeightedHessian(*ws, x, u, 0.0, lambda, &H_direct);
  forwarded.WeightedHessian(*opaque_ws, x, u, 0.0, lambda, &H_forwarded);
  REQUIRE(MaxAbs(H_direct) > 0.0);
  CHECK(MaxAbs(H_forwarded - H_direct) <= 1e-13 * MaxAbs(H_direct));
}

TEST_CASE("the plant registry refuses a taken, reserved or empty registration", "[models]") {
  // (A successful registration is process-wide, so it is tested in its own
  // program: examples/custom_plant, built and run by scripts/test_install.sh.)
  const std::vector<std::string> before = nmpc::PlantTypeNames();
  CHECK_THROWS_WITH(nmpc::RegisterPlant(nmpc::CompiledPlant<nmpc::PendulumModel>("again")),
                    Catch::Contains("registered already"));
  nmpc::PlantRegistration equations = nmpc::CompiledPlant<nmpc::PendulumModel>("x");
  equations.name = "equations";
  CHECK_THROWS_WITH(nmpc::RegisterPlant(equations), Catch::Contains("reserved"));
  nmpc::PlantRegistration empty = nmpc::CompiledPlant<nmpc::PendulumModel>("x");
  empty.name = "no_factory";
  empty.make = nullptr;
  CHECK_THROWS_WITH(nmpc::RegisterPlant(empty), Catch::Contains("no factory"));
  CHECK(nmpc::PlantTypeNames() == before);
  // Every registration builds its plant, names its type, and checks ranges.
  for (const nmpc::PlantRegistration& r : nmpc::RegisteredPlants()) {
    INFO(r.name);
    CHECK(!r.description.empty());
    auto plant = r.make({});
    CHECK(plant->type_name() == r.name);
    CHECK(plant->parameters().size() == r.default_parameters().size());
    CHECK_THROWS_WITH(r.make({{"no_such_parameter", 1.0}}), Catch::Contains("unknown parameter"));
  }
}
