// Compiled plants' derivatives cannot be silently wrong:
//  * a model whose right-hand side branches on its inputs gets a structure
//    that covers every branch (the probe detects the comparison), so the
//    curvature of a branch the probe points never take is still computed;
//  * a model declaring kTimeInvariant whose Rhs reads t is refused;
//  * every elementary function, on every AD scalar type (forward
//    GradientScalar, the taped Hessian on double and on lanes), returns
//    exactly the value and derivatives of the one table (expr/elementary.h,
//    itself checked against finite differences in test_expr_elementary.cc),
//    at interior points and at the edges (atan2 on both axes, sqrt and pow
//    at 0, abs/min/max at their switch).
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "nmpc_sim/expr/elementary.h"
#include "nmpc_sim/models/autodiff_plant.h"
#include "nmpc_sim/models/hessian_structure.h"
#include "nmpc_sim/models/pendulum.h"
#include "nmpc_sim/models/planar_quadrotor.h"
#include "nmpc_sim/models/quadcopter.h"

namespace {

struct TestModelBase {
  static constexpr int kNumStates = 2;
  static constexpr int kNumControls = 1;
  static std::vector<std::string> StateNames() { return {"a", "b"}; }
  static std::vector<std::string> ControlNames() { return {"u"}; }
  static std::vector<std::string> StateUnits() { return {"1", "1"}; }
  static std::vector<std::string> ControlUnits() { return {"1"}; }
};

// Curvature only where a > 1: the probe points lie in [-0.9, 0.9].
struct HiddenBranchModel : TestModelBase {
  struct Parameters {};
  static constexpr bool kTimeInvariant = true;
  static const char* TypeName() { return "hidden_branch"; }
  static std::vector<nmpc::ParameterInfo> Describe(const Parameters&) { return {}; }
  static bool Assign(const std::string&, double, Parameters*) { return false; }
  template <typename T>
  static void Rhs(const Parameters&, const Eigen::Matrix<T, 2, 1>& x,
                  const Eigen::Matrix<T, 1, 1>& u, double, Eigen::Matrix<T, 2, 1>* xdot) {
    if (x(0) > 1.0) (*xdot)(0) = x(0) * x(0) * x(0) + x(1) * u(0);
    else (*xdot)(0) = x(0);
    (*xdot)(1) = u(0);
  }
};

struct LyingTimeInvariantModel : TestModelBase {
  struct Parameters {};
  static constexpr bool kTimeInvariant = true;  // but Rhs reads t
  static const char* TypeName() { return "lying"; }
  static std::vector<nmpc::ParameterInfo> Describe(const Parameters&) { return {}; }
  static bool Assign(const std::string&, double, Parameters*) { return false; }
  template <typename T>
  static void Rhs(const Parameters&, const Eigen::Matrix<T, 2, 1>& x,
                  const Eigen::Matrix<T, 1, 1>& u, double t, Eigen::Matrix<T, 2, 1>* xdot) {
    (*xdot)(0) = x(1);
    (*xdot)(1) = u(0) + (t > 5.0 ? 1.0 : 0.0) * x(0);
  }
};

// a' = F(a, b) for the function the parameters name; b' = u.
struct OneFunctionModel : TestModelBase {
  struct Parameters {
    int function = 0;  ///< index into the kFunctions list below
    double exponent = 2.0;
  };
  static const char* TypeName() { return "one_function"; }
  static std::vector<nmpc::ParameterInfo> Describe(const Parameters&) { return {}; }
  static bool Assign(const std::string&, double, Parameters*) { return false; }
  template <typename T>
  static void Rhs(const Parameters& p, const Eigen::Matrix<T, 2, 1>& x,
                  const Eigen::Matrix<T, 1, 1>& u, double, Eigen::Matrix<T, 2, 1>* xdot) {
    using std::abs, std::acos, std::asin, std::atan, std::atan2, std::cos, std::cosh, std::exp,
        std::hypot, std::log, std::max, std::min, std::pow, std::sin, std::sinh, std::sqrt,
        std::tan, std::tanh;
    const T& a = x(0);
    const T& b = x(1);
    T r;
    switch (p.function) {
      case 0:
        r = sin(a);
        break;
      case 1:
        r = cos(a);
        break;
      case 2:
        r = tan(a);
        break;
      case 3:
        r = asin(a);
        break;
      case 4:
        r = acos(a);
        break;
      case 5:
        r = atan(a);
        break;
      case 6:
        r = sinh(a);
        break;
      case 7:
        r = cosh(a);
        break;
      case 8:
        r = tanh(a);
        break;
      case 9:
        r = exp(a);
        break;
      case 10:
        r = log(a);
        break;
      case 11:
        r = sqrt(a);
        break;
      case 12:
        r = abs(a);
        break;
      case 13:
        r = atan2(a, b);
        break;
      case 14:
        r = pow(a, b);
        break;
      case 15:
        r = hypot(a, b);
        break;
      case 16:
        r = min(a, b);
        break;
      case 17:
        r = max(a, b);
        break;
      default:
        r = pow(a, p.exponent);
        break;  // 18: x^c
    }
    (*xdot)(0) = r;
    (*xdot)(1) = u(0);
  }
};

// The table's answer for function `f` at (a, b) (b unused by the unary ones).
nmpc::expr::Binary Table(int f, double a, double b, double exponent) {
  using namespace nmpc::expr;
  Unary (*const unary[])(double) = {SinD,  CosD,  TanD, AsinD, AcosD, AtanD, SinhD,
                                    CoshD, TanhD, ExpD, LogD,  SqrtD, AbsD};
  if (f <= 12) {
    const Unary r = unary[f](a);
    return {r.v, r.d, 0.0, r.dd, 0.0, 0.0};
  }
  if (f == 13) return Atan2D(a, b);
  if (f == 14) return PowD(a, b);
  if (f == 15) return HypotD(a, b);
  if (f == 16) return MinD(a, b);
  if (f == 17) return MaxD(a, b);
  const Unary r = PowConstD(a, exponent);
  return {r.v, r.d, 0.0, r.dd, 0.0, 0.0};
}

bool Same(double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); }

double CentralHessianEntry(const nmpc::Plant& plant, Eigen::VectorXd x, const Eigen::VectorXd& u,
                           int i, int j) {
  // d/dx_j of (df_0/dx_i), by central differences of the exact Jacobian.
  const double h = 1e-6;
  const auto ws = plant.MakeWorkspace();
  Eigen::VectorXd f;
  Eigen::MatrixXd fx, fu;
  Eigen::VectorXd xp = x, xm = x;
  xp(j) += h;
  xm(j) -= h;
  plant.Linearize(*ws, xp, u, 0.0, &f, &fx, &fu);
  const double up = fx(0, i);
  plant.Linearize(*ws, xm, u, 0.0, &f, &fx, &fu);
  return (up - fx(0, i)) / (2 * h);
}

}  // namespace

TEST_CASE("a branch the structure probe never takes still has its derivatives", "[models][ad]") {
  const nmpc::AutoDiffPlant<HiddenBranchModel> plant;
  const auto ws = plant.MakeWorkspace();
  // The dense structure: every output may depend on every variable.
  const std::vector<std::vector<int>> structure = nmpc::JacobianStructure(plant);
  CHECK(structure[0] == std::vector<int>{0, 1, 2});
  CHECK(nmpc::NonlinearVariables(plant).size() == 3);
  const Eigen::Vector2d x(2.0, 0.5);
  const Eigen::Matrix<double, 1, 1> u(0.25);
  Eigen::VectorXd f, mu = Eigen::Vector2d(1.0, 0.0);
  Eigen::MatrixXd jac, hess;
  plant.WeightedHessian(*ws, x, u, 0.0, mu, &f, &jac, &hess);
  CHECK(f(0) == 8.0 + 0.125);
  CHECK(jac(0, 0) == 12.0);  // 3 a^2
  CHECK(jac(0, 1) == 0.25);
  CHECK(jac(0, 2) == 0.5);
  CHECK(hess(0, 0) == 12.0);  // 6 a
  CHECK(hess(1, 2) == 1.0);
  CHECK(hess(0, 0) == Approx(CentralHessianEntry(plant, x, u, 0, 0)).epsilon(1e-7));
  // Lanes over points on both sides of the branch agree with the scalar kernel.
  const std::vector<int>& S = nmpc::NonlinearVariables(plant);
  Eigen::MatrixXd X(2, 8), Mu = Eigen::MatrixXd::Ones(2, 8), W;
  for (int l = 0; l < 8; ++l) X.col(l) = Eigen::Vector2d(l % 2 ? 2.0 + l : 0.5, 0.1 * l);
  std::vector<double> t(8, 0.0);
  plant.NonlinearWeightedHessians(*ws, X, u, t.data(), Mu, &W);
  const int m = static_cast<int>(S.size());
  for (int l = 0; l < 8; ++l) {
    Eigen::MatrixXd H;
    plant.WeightedHessianOnly(*ws, X.col(l), u, 0.0, Mu.col(l), &H);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) CHECK(W(a, l * m + b) == H(S[a], S[b]));
  }
}

TEST_CASE("built-in plants keep their sparse structure (they do not branch)", "[models][ad]") {
  // A false branch detection would make every structure dense.
  const nmpc::AutoDiffPlant<nmpc::QuadcopterModel> quadcopter;
  CHECK(nmpc::NonlinearVariables(quadcopter).size() ==
        10);  // of 16: phi theta psi, p q r, 4 rotors
  const nmpc::AutoDiffPlant<nmpc::PendulumModel> pendulum;
  CHECK(nmpc::NonlinearVariables(pendulum) == std::vector<int>{0});  // sin(theta) only
  const nmpc::AutoDiffPlant<nmpc::PlanarQuadrotorModel> planar;
  CHECK(nmpc::NonlinearVariables(planar).size() < 6u);
}

TEST_CASE("a model that declares kTimeInvariant but reads t is refused", "[models][ad]") {
  CHECK_THROWS_WITH(
      nmpc::AutoDiffPlant<LyingTimeInvariantModel>(),
      Catch::Contains("declares kTimeInvariant but its right-hand side changes with t"));
}

TEST_CASE("every elementary function on every AD type is the table's, edges included",
          "[models][ad]") {
  struct Case {
    int function;
    double a, b;
    double exponent = 2.0;
  };
  const std::vector<Case> cases = {
      {0, 0.0, 0},
      {0, 0.7, 0},
      {0, -2.0, 0},
      {1, 0.0, 0},
      {1, 2.5, 0},
      {2, 0.0, 0},
      {2, 1.2, 0},
      {3, 0.0, 0},
      {3, 0.5, 0},
      {3, 1.0, 0},
      {3, -1.0, 0},
      {4, 0.3, 0},
      {4, 1.0, 0},
      {4, -1.0, 0},
      {5, 0.0, 0},
      {5, 3.0, 0},
      {6, 0.0, 0},
      {6, 1.5, 0},
      {7, 0.0, 0},
      {7, -1.5, 0},
      {8, 0.0, 0},
      {8, 2.0, 0},
      {9, 0.0, 0},
      {9, -3.0, 0},
      {10, 1.0, 0},
      {10, 0.3, 0},
      {10, 0.0, 0},
      {11, 4.0, 0},
      {11, 0.0, 0},
      {12, 0.0, 0},
      {12, -2.0, 0},
      {12, 3.0, 0},
      // atan2(y, x) on both axes (never atan(y / x)), in every quadrant, at 0.
      {13, 0.0, 1.0},
      {13, 1.0, 0.0},
      {13, 0.0, -1.0},
      {13, -1.0, 0.0},
      {13, 0.3, -0.8},
      {13, 0.0, 0.0},
      {14, 2.0, 1.5},
      {14, 0.5, -2.0},
      {14, -1.0, 2.0},
      {14, 0.0, 3.0},
      {15, 3.0, 4.0},
      {15, 0.0, 2.0},
      {15, 0.0, 0.0},
      {16, 1.0, 2.0},
      {16, 2.0, 1.0},
      {16, 1.0, 1.0},
      {17, 1.0, 2.0},
      {17, 2.0, 1.0},
      {17, 1.0, 1.0},
      {18, 0.0, 0, 0.5},
      {18, 0.0, 0, 3.0},
      {18, 2.0, 0, -1.0},
      {18, -1.0, 0, 2.5},
      {18, 0.0, 0, 2.0},
      {18, -3.0, 0, 2.0}};
  for (const Case& c : cases) {
    INFO("function " << c.function << " at (" << c.a << ", " << c.b << "), exponent "
                     << c.exponent);
    OneFunctionModel::Parameters p;
    p.function = c.function;
    p.exponent = c.exponent;
    const nmpc::AutoDiffPlant<OneFunctionModel> plant(p);
    const auto ws = plant.MakeWorkspace();
    const nmpc::expr::Binary want = Table(c.function, c.a, c.b, c.exponent);
    const Eigen::Vector2d x(c.a, c.b);
    const Eigen::Matrix<double, 1, 1> u(0.0);
    Eigen::VectorXd f, mu = Eigen::Vector2d(1.0, 0.0);
    Eigen::MatrixXd fx, fu, jac, hess;
    plant.Linearize(*ws, x, u, 0.0, &f, &fx, &fu);  // GradientScalar
    CHECK(Same(f(0), want.v));
    CHECK(Same(fx(0, 0), want.da));
    CHECK(Same(fx(0, 1), want.db));
    plant.WeightedHessian(*ws, x, u, 0.0, mu, &f, &jac, &hess);  // tape on double
    CHECK(Same(f(0), want.v));
    CHECK(Same(jac(0, 0), want.da));
    CHECK(Same(jac(0, 1), want.db));
    // pow(a, b) with a <= 0: the table's b-partials are NaN; in the
    // Hessian they meet a's tangent (dab ta tb), so every entry is NaN:
    // reported, never a finite wrong number.
    const bool nan_hessian = c.function == 14 && c.a <= 0.0;
    if (nan_hessian) {
      CHECK(std::isnan(hess(0, 0)));
      continue;
    }
    CHECK(Same(hess(0, 0), want.daa));
    CHECK(Same(hess(0, 1), want.dab));
    CHECK(Same(hess(1, 1), want.dbb));
    // Tape on lanes: 8 copies of the point (lanes agree: no fallback).
    const std::vector<int>& S = nmpc::NonlinearVariables(plant);
    const int m = static_cast<int>(S.size());
    Eigen::MatrixXd X = x.replicate(1, 8), Mu = mu.replicate(1, 8), W;
    std::vector<double> t(8, 0.0);
    plant.NonlinearWeightedHessians(*ws, X, u, t.data(), Mu, &W);
    for (int l = 0; l < 8; ++l)
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
          const int vi = S[i], vj = S[j];
          const double expected = vi == 0 && vj == 0   ? want.daa
                                  : vi == 1 && vj == 1 ? want.dbb
                                  : vi + vj == 1       ? want.dab
                                                       : 0.0;
          CHECK(Same(W(i, l * m + j), expected));
        }
  }
}

TEST_CASE("plants check argument sizes and the workspace in every build (internal invariants)",
          "[models][ad]") {
  const nmpc::AutoDiffPlant<nmpc::PendulumModel> plant;
  const auto ws = plant.MakeWorkspace();
  Eigen::VectorXd f, mu = Eigen::VectorXd::Ones(2);
  Eigen::MatrixXd fx, fu, jac, hess;
  const Eigen::VectorXd x3 = Eigen::VectorXd::Zero(3), x2 = Eigen::VectorXd::Zero(2),
                        u1 = Eigen::VectorXd::Zero(1);
  CHECK_THROWS_AS(plant.Dynamics(*ws, x3, u1, 0.0, &f), std::logic_error);
  CHECK_THROWS_AS(plant.Linearize(*ws, x2, x2, 0.0, &f, &fx, &fu), std::logic_error);
  CHECK_THROWS_WITH(plant.WeightedHessian(*ws, x3, u1, 0.0, mu, &f, &jac, &hess),
                    Catch::Contains("internal invariant failed"));
  CHECK_THROWS_AS(plant.WeightedHessianOnly(*ws, x2, u1, 0.0, x3, &hess), std::logic_error);
  CHECK_NOTHROW(plant.Dynamics(*ws, x2, u1, 0.0, &f));
  // A workspace belongs to the plant that made it (and to that plant's
  // copies): another plant's, even of the same type, is refused.
  const nmpc::AutoDiffPlant<nmpc::PendulumModel> other;
  const auto other_ws = other.MakeWorkspace();
  CHECK_THROWS_WITH(plant.Dynamics(*other_ws, x2, u1, 0.0, &f),
                    Catch::Contains("internal invariant failed"));
  CHECK_THROWS_AS(plant.WeightedHessian(*other_ws, x2, u1, 0.0, mu, &f, &jac, &hess),
                  std::logic_error);
  const Eigen::MatrixXd X = Eigen::MatrixXd::Zero(2, 3), Mu = Eigen::MatrixXd::Ones(2, 3);
  const double t[3] = {0.0, 0.0, 0.0};
  CHECK_THROWS_AS(plant.NonlinearWeightedHessians(*other_ws, X, u1, t, Mu, &hess),
                  std::logic_error);
  CHECK_THROWS_AS(plant.lane_counts(*other_ws), std::logic_error);
  const nmpc::AutoDiffPlant<nmpc::PendulumModel> copy = plant;
  CHECK_NOTHROW(copy.WeightedHessian(*ws, x2, u1, 0.0, mu, &f, &jac, &hess));
  CHECK_NOTHROW(copy.NonlinearWeightedHessians(*ws, X, u1, t, Mu, &hess));
}
