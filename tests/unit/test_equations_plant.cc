// Equation plants (models/equations_plant.h): the shipped plants written as
// equations agree with their compiled C++ models (values, Jacobians,
// Hessians, structure); every function and operator's derivatives against
// central differences inside a model; time detection; the located errors.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "equation_models.h"
#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/hessian_structure.h"
#include "nmpc_sim/models/plant_factory.h"

using nmpc::EquationsError;
using nmpc::EquationsPlant;
using nmpc::EquationsSpec;
using nmpc::Plant;

namespace {

double MaxAbs(const Eigen::MatrixXd& m) { return m.size() ? m.cwiseAbs().maxCoeff() : 0.0; }

// The spec with the built-in plant's parameter values.
EquationsSpec WithParameters(EquationsSpec spec, const Plant& plant) {
  for (const nmpc::ParameterInfo& p : plant.parameters())
    for (auto& [name, value] : spec.params)
      if (name == p.name) value = p.value;
  return spec;
}

// Jacobian and Hessian of mu' f against central differences (t fixed).
void CheckAgainstDifferences(const Plant& plant, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                             double t, const Eigen::VectorXd& mu, double tolerance = 1e-6) {
  const int nx = plant.num_states(), nu = plant.num_controls(), nv = nx + nu;
  const auto ws = plant.MakeWorkspace();
  Eigen::VectorXd f;
  Eigen::MatrixXd jac, hess;
  plant.WeightedHessian(*ws, x, u, t, mu, &f, &jac, &hess);
  auto value = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out;
    plant.Dynamics(*ws, v.head(nx), v.tail(nu), t, &out);
    return out;
  };
  auto gradient = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd fv;
    Eigen::MatrixXd a, b;
    plant.Linearize(*ws, v.head(nx), v.tail(nu), t, &fv, &a, &b);
    Eigen::MatrixXd j(nx, nv);
    j << a, b;
    return Eigen::VectorXd(j.transpose() * mu);
  };
  Eigen::VectorXd v(nv);
  v << x, u;
  Eigen::MatrixXd jac_fd(nx, nv), hess_fd(nv, nv);
  for (int j = 0; j < nv; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(v(j)));
    Eigen::VectorXd vp = v, vm = v;
    vp(j) += h;
    vm(j) -= h;
    jac_fd.col(j) = (value(vp) - value(vm)) / (2 * h);
    hess_fd.col(j) = (gradient(vp) - gradient(vm)) / (2 * h);
  }
  CHECK(MaxAbs(jac - jac_fd) / std::max(1.0, MaxAbs(jac)) < tolerance);
  CHECK(MaxAbs(hess - hess_fd) / std::max(1.0, MaxAbs(hess)) < tolerance);
  CHECK(MaxAbs(hess - hess.transpose()) == 0.0);
}

// Every derivative entry that is nonzero somewhere is structural, and the
// Hessian vanishes outside the nonlinear variables.
void CheckStructureCovers(const Plant& plant, const Eigen::MatrixXd& jac,
                          const Eigen::MatrixXd& hess) {
  const auto structure = nmpc::JacobianStructure(plant);
  const auto nonlinear = nmpc::NonlinearVariables(plant);
  for (int i = 0; i < jac.rows(); ++i)
    for (int j = 0; j < jac.cols(); ++j)
      if (jac(i, j) != 0.0)
        CHECK(std::find(structure[i].begin(), structure[i].end(), j) != structure[i].end());
  for (int p = 0; p < hess.rows(); ++p)
    if (std::find(nonlinear.begin(), nonlinear.end(), p) == nonlinear.end())
      CHECK(hess.row(p).isZero(0.0));
}

struct Builtin {
  std::string type;
  EquationsSpec spec;
};

std::vector<Builtin> Builtins() {
  return {{"pendulum", equation_models::Pendulum()},
          {"acrobot", equation_models::Acrobot()},
          {"planar_quadrotor", equation_models::PlanarQuadrotor()},
          {"quadcopter", equation_models::Quadcopter()}};
}

// A model that uses every function, operator and the conditional, and t.
EquationsSpec KitchenSink() {
  EquationsSpec s;
  s.states = {"a", "b", "c"};
  s.controls = {"u", "w"};
  s.params = {{"k", 0.7}};
  s.defines = {{"r", "hypot(a, b)"}, {"ang", "atan2(b, a)"}};
  s.equations = {
      {"a",
       "sin(a) * cos(b) + tan(0.3 * c) - asin(0.2 * u) + acos(0.1 * w) + atan(a * b) + "
       "sinh(0.5 * c) * cosh(0.2 * a) + tanh(u * w)"},
      {"b",
       "exp(0.1 * a * c) + log(1 + a^2) + sqrt(2 + b) + abs(c - 0.1) + min(a, u) * "
       "max(b, w) + pow(1.5 + a^2, b) + r * ang - k * t * u"},
      {"c",
       "if(a > b && !(c >= 1) || u == 7, a * c / (2 + b^2), -c^3 + w^-2) + 2^u + "
       "(a - b) / (c + 5) + x2(c)"},
  };
  return s;
}

}  // namespace

TEST_CASE("the shipped plants written as equations agree with their compiled models", "[expr]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (const Builtin& b : Builtins()) {
    INFO(b.type);
    auto builtin = nmpc::MakePlant(b.type);
    const EquationsPlant eq(WithParameters(b.spec, *builtin));
    const int nx = eq.num_states(), nu = eq.num_controls(), nv = nx + nu;
    REQUIRE(nx == builtin->num_states());
    REQUIRE(nu == builtin->num_controls());
    CHECK(eq.state_names() == builtin->state_names());
    CHECK(eq.control_names() == builtin->control_names());
    CHECK(eq.time_invariant());
    // The structure read off the expressions is the AD model's.
    CHECK(nmpc::JacobianStructure(eq) == nmpc::JacobianStructure(*builtin));
    CHECK(nmpc::NonlinearVariables(eq) == nmpc::NonlinearVariables(*builtin));
    const auto builtin_ws = builtin->MakeWorkspace(), ws = eq.MakeWorkspace();
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd x(nx), u(nu), mu(nx);
      for (int i = 0; i < nx; ++i) x(i) = uniform(rng), mu(i) = uniform(rng);
      for (int i = 0; i < nu; ++i) u(i) = 2.0 + uniform(rng);
      Eigen::VectorXd f1, f2;
      Eigen::MatrixXd j1, j2, h1, h2, only;
      builtin->WeightedHessian(*builtin_ws, x, u, 0.4, mu, &f1, &j1, &h1);
      eq.WeightedHessian(*ws, x, u, 0.4, mu, &f2, &j2, &h2);
      const double fs = std::max(1.0, MaxAbs(f1)), js = std::max(1.0, MaxAbs(j1)),
                   hs = std::max(1.0, MaxAbs(h1));
      CHECK(MaxAbs(f1 - f2) <= 1e-14 * fs);
      CHECK(MaxAbs(j1 - j2) <= 1e-13 * js);
      CHECK(MaxAbs(h1 - h2) <= 1e-13 * hs);
      eq.WeightedHessianOnly(*ws, x, u, 0.4, mu, &only);
      CHECK(MaxAbs(only - h2) == 0.0);
      Eigen::VectorXd f3;
      Eigen::MatrixXd fx, fu;
      eq.Linearize(*ws, x, u, 0.4, &f3, &fx, &fu);
      CHECK(MaxAbs(f3 - f2) == 0.0);
      CHECK(MaxAbs(fx - j2.leftCols(nx)) == 0.0);
      CHECK(MaxAbs(fu - j2.rightCols(nu)) == 0.0);
      // The blocks over the nonlinear variables, at three points sharing u.
      const std::vector<int>& S = eq.nonlinear_variables();
      const int m = static_cast<int>(S.size());
      Eigen::MatrixXd X(nx, 3), Mu(nx, 3), blocks;
      const double times[3] = {0.0, 0.1, 0.2};
      for (int l = 0; l < 3; ++l) X.col(l) = x * (1.0 + 0.1 * l), Mu.col(l) = mu * (1.0 - 0.2 * l);
      eq.NonlinearWeightedHessians(*ws, X, u, times, Mu, &blocks);
      REQUIRE(blocks.rows() == m);
      REQUIRE(blocks.cols() == 3 * m);
      for (int l = 0; l < 3; ++l) {
        Eigen::MatrixXd full;
        eq.WeightedHessianOnly(*ws, X.col(l), u, times[l], Mu.col(l), &full);
        for (int p = 0; p < m; ++p)
          for (int q = 0; q < m; ++q) CHECK(blocks(p, l * m + q) == full(S[p], S[q]));
      }
      (void)nv;
    }
  }
}

TEST_CASE("every function and operator is differentiated exactly inside a model", "[expr]") {
  EquationsSpec spec = KitchenSink();
  // x2 is not a function: the error is located.
  try {
    EquationsPlant bad(spec);
    FAIL("x2(c) was accepted");
  } catch (const EquationsError& e) {
    CHECK(e.section() == "equations");
    CHECK(e.key() == "c");
    CHECK(e.column() > 0);
    CHECK(std::string(e.what()).find("x2") != std::string::npos);
  }
  spec.equations[2].second.replace(spec.equations[2].second.find("x2(c)"), 5, "c^2");
  const EquationsPlant plant(spec);
  CHECK_FALSE(plant.time_invariant());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uniform(-0.9, 0.9);
  Eigen::MatrixXd seen_j = Eigen::MatrixXd::Zero(3, 5), seen_h = Eigen::MatrixXd::Zero(5, 5);
  for (int trial = 0; trial < 12; ++trial) {
    Eigen::VectorXd x(3), u(2), mu(3);
    for (int i = 0; i < 3; ++i) x(i) = uniform(rng), mu(i) = uniform(rng);
    x(0) += 0.05;  // away from the origin of hypot / atan2
    u << uniform(rng), 1.5 + uniform(rng);
    const double t = 0.3 * trial;
    INFO("trial " << trial);
    CheckAgainstDifferences(plant, x, u, t, mu);
    Eigen::VectorXd f;
    Eigen::MatrixXd jac, hess;
    plant.WeightedHessian(*plant.MakeWorkspace(), x, u, t, mu, &f, &jac, &hess);
    CheckStructureCovers(plant, jac, hess);
    seen_j += jac.cwiseAbs();
    seen_h += hess.cwiseAbs();
  }
  // Everything enters every equation here, and nonlinearly.
  CHECK((seen_j.array() != 0.0).count() == 15);
  CHECK(plant.nonlinear_variables() == std::vector<int>{0, 1, 2, 3, 4});
}

TEST_CASE("equation plant structure comes from the expressions, both branches counted", "[expr]") {
  EquationsSpec s;
  s.states = {"p", "q"};
  s.controls = {"u"};
  // The condition only selects: p is not in the structure of p's equation.
  s.equations = {{"p", "if(p > 0, q, 2 * u)"}, {"q", "abs(q) + min(u, 3) + max(p, q)"}};
  const EquationsPlant plant(s);
  CHECK(plant.jacobian_structure() == std::vector<std::vector<int>>{{1, 2}, {0, 1, 2}});
  CHECK(plant.nonlinear_variables().empty());  // piecewise linear only
  Eigen::VectorXd f;
  Eigen::MatrixXd fx, fu, jac, hess;
  // At p = 0 the condition p > 0 is false: the else branch's derivative.
  const auto ws = plant.MakeWorkspace();
  plant.Linearize(*ws, Eigen::Vector2d(0.0, 1.0), Eigen::VectorXd::Constant(1, 5.0), 0.0, &f, &fx,
                  &fu);
  CHECK(f(0) == 10.0);
  CHECK(fx(0, 1) == 0.0);
  CHECK(fu(0, 0) == 2.0);
  CHECK(f(1) == 1.0 + 3.0 + 1.0);
  CHECK(fx(1, 1) == 2.0);  // abs at q = 1 and max(p, q) selecting q
  CHECK(fu(1, 0) == 0.0);  // min(5, 3) selects the constant
  plant.WeightedHessian(*ws, Eigen::Vector2d(0.3, -1.0), Eigen::VectorXd::Constant(1, 1.0), 0.0,
                        Eigen::Vector2d(1.0, 1.0), &f, &jac, &hess);
  CHECK(hess.isZero(0.0));
  CHECK(jac(0, 1) == 1.0);
  CHECK(jac(1, 1) == -1.0);  // abs below 0
  CHECK(jac(1, 2) == 1.0);   // min(1, 3) selects u
}

TEST_CASE("an equation plant reading t is detected as time-varying", "[expr]") {
  EquationsSpec s = equation_models::VanDerPol();
  CHECK(EquationsPlant(s).time_invariant());
  s.equations[1].second = "damp*v - p + u*cos(t)";
  const EquationsPlant varying(s);
  CHECK_FALSE(varying.time_invariant());
  Eigen::VectorXd f0, f1;
  const auto ws = varying.MakeWorkspace();
  varying.Dynamics(*ws, Eigen::Vector2d(1.0, 2.0), Eigen::VectorXd::Constant(1, 1.0), 0.0, &f0);
  varying.Dynamics(*ws, Eigen::Vector2d(1.0, 2.0), Eigen::VectorXd::Constant(1, 1.0), M_PI, &f1);
  CHECK(f0(1) - f1(1) == Approx(2.0));
  // No algebraic simplification: 0*t still reads t; a define nobody uses does not count.
  s.equations[1].second = "damp*v - p + u + 0*t";
  CHECK_FALSE(EquationsPlant(s).time_invariant());
  s.equations[1].second = "damp*v - p + u";
  s.defines.push_back({"unused", "sin(t)"});
  CHECK(EquationsPlant(s).time_invariant());
}

TEST_CASE("the Van der Pol example of the issue", "[expr]") {
  const EquationsPlant plant(equation_models::VanDerPol(1.5));
  Eigen::VectorXd f;
  plant.Dynamics(*plant.MakeWorkspace(), Eigen::Vector2d(2.0, 3.0),
                 Eigen::VectorXd::Constant(1, 0.5), 0.0, &f);
  CHECK(f(0) == 3.0);
  CHECK(f(1) == 1.5 * (1 - 4.0) * 3.0 - 2.0 + 0.5);
  CHECK(plant.state_units() == std::vector<std::string>{"1", "1"});
  REQUIRE(plant.parameters().size() == 1);
  CHECK(plant.parameters()[0].name == "mu");
  CHECK(plant.parameters()[0].value == 1.5);
  CHECK(plant.parameters()[0].Admits(-1e300));
  CHECK_FALSE(plant.parameters()[0].Admits(INFINITY));
  CheckAgainstDifferences(plant, Eigen::Vector2d(0.7, -0.4), Eigen::VectorXd::Constant(1, 0.2), 0.0,
                          Eigen::Vector2d(0.9, -1.3));
  // -x^2 is -(x^2), and ^ is right-associative.
  EquationsSpec s;
  s.states = {"x"};
  s.equations = {{"x", "-x^2 + 2^3^2"}};
  EquationsPlant power(s);
  power.Dynamics(*power.MakeWorkspace(), Eigen::VectorXd::Constant(1, 3.0), Eigen::VectorXd(0), 0.0,
                 &f);
  CHECK(f(0) == -9.0 + 512.0);
}

namespace {
// The error a spec gives (section, key, column, message), or fails.
EquationsError ErrorOf(const EquationsSpec& spec) {
  try {
    EquationsPlant plant(spec);
  } catch (const EquationsError& e) {
    return e;
  }
  FAIL("the spec was accepted");
  return EquationsError("", 0, "", 0, "");
}
bool Has(const EquationsError& e, const std::string& text) {
  INFO(e.what());
  return std::string(e.what()).find(text) != std::string::npos;
}
}  // namespace

TEST_CASE("equation plant errors are located with expected and found", "[expr]") {
  const EquationsSpec good = equation_models::VanDerPol();
  {
    EquationsSpec s = good;
    s.equations[1].second = "dmap*v - p + u";
    const EquationsError e = ErrorOf(s);
    CHECK(e.section() == "equations");
    CHECK(e.key() == "v");
    CHECK(e.column() == 1);
    CHECK(Has(e, "dmap"));
    CHECK(Has(e, "did you mean 'damp'"));
  }
  {
    EquationsSpec s = good;
    s.equations.pop_back();
    const EquationsError e = ErrorOf(s);
    CHECK(e.key() == "v");
    CHECK(Has(e, "has no equation"));
  }
  {
    EquationsSpec s = good;
    s.equations.push_back({"p", "2*v"});
    const EquationsError e = ErrorOf(s);
    CHECK(e.index() == 2);
    CHECK(Has(e, "second equation for state 'p'"));
  }
  {
    EquationsSpec s = good;
    s.equations.push_back({"damp", "1"});
    CHECK(Has(ErrorOf(s), "'damp' is not a state (it is a define)"));
  }
  {
    EquationsSpec s = good;
    s.defines = {{"a", "b + 1"}, {"b", "p"}};
    const EquationsError e = ErrorOf(s);
    CHECK(e.section() == "define");
    CHECK(e.key() == "a");
    CHECK(e.column() == 1);
    CHECK(Has(e, "defined later"));
  }
  {
    EquationsSpec s = good;
    s.defines = {{"a", "2 * a"}};
    CHECK(Has(ErrorOf(s), "uses itself"));
  }
  {
    EquationsSpec s = good;
    s.equations[0].second = "atan2(v)";
    const EquationsError e = ErrorOf(s);
    CHECK(e.key() == "p");
    CHECK(Has(e, "'atan2' takes 2 arguments"));
  }
  {
    EquationsSpec s = good;
    s.equations[0].second = "v * (p + 1";
    const EquationsError e = ErrorOf(s);
    CHECK(e.column() == 11);
    CHECK(Has(e, "expected ')'"));
  }
  {
    EquationsSpec s = good;
    s.equations[0].second = "if(p, v, 0)";
    CHECK(Has(ErrorOf(s), "expected a condition"));
  }
  {
    EquationsSpec s = good;
    s.equations[0].second = "v + (p > 0)";
    CHECK(ErrorOf(s).column() > 0);
  }
  {
    EquationsSpec s = good;
    s.params.push_back({"t", 1.0});
    CHECK(Has(ErrorOf(s), "shadows the time t"));
  }
  {
    EquationsSpec s = good;
    s.controls.push_back("p");
    CHECK(Has(ErrorOf(s), "shadows a state"));
  }
}

TEST_CASE("FindNonFinite names the first expression that is not finite at a point", "[expr]") {
  EquationsSpec s;
  s.states = {"p", "v"};
  s.controls = {"u"};
  s.defines = {{"root", "sqrt(p)"}};
  s.equations = {{"v", "u"}, {"p", "root + v"}};
  const EquationsPlant plant(s);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.0);
  CHECK_FALSE(plant.FindNonFinite(Eigen::Vector2d(4.0, 1.0), u, 0.0).has_value());
  const auto value = plant.FindNonFinite(Eigen::Vector2d(-1.0, 1.0), u, 0.0);
  REQUIRE(value.has_value());
  CHECK(value->section() == "define");
  CHECK(value->key() == "root");
  CHECK(Has(*value, "the value is NaN"));
  // At p = 0 the value is finite, the derivative of sqrt is not.
  const auto derivative = plant.FindNonFinite(Eigen::Vector2d(0.0, 1.0), u, 0.0);
  REQUIRE(derivative.has_value());
  CHECK(derivative->section() == "equations");
  CHECK(derivative->key() == "p");
  CHECK(derivative->index() == 1);
  CHECK(Has(*derivative, "derivative with respect to 'p' is +Inf"));
  Eigen::VectorXd f;
  Eigen::MatrixXd fx, fu;
  plant.Linearize(*plant.MakeWorkspace(), Eigen::Vector2d(0.0, 1.0), u, 0.0, &f, &fx, &fu);
  CHECK(fx(0, 0) == INFINITY);   // p's equation: reported, not replaced
  CHECK(fx(0, 1) == 1.0);        // the finite partial beside it stays exact
  CHECK(fx.row(1).isZero(0.0));  // v's equation is unaffected
}

TEST_CASE("equation plants' workspaces never mix programs", "[expr]") {
  // Twelve live plants of different sizes, each with its own workspace, used in turn.
  std::vector<std::unique_ptr<EquationsPlant>> plants;
  std::vector<std::unique_ptr<nmpc::PlantWorkspace>> workspaces;
  for (int k = 0; k < 12; ++k) {
    EquationsSpec s;
    s.states.resize(static_cast<std::size_t>(k + 1));
    for (int i = 0; i <= k; ++i) {
      s.states[static_cast<std::size_t>(i)] = "x" + std::to_string(i);
      s.equations.push_back(
          {"x" + std::to_string(i), std::to_string(k) + " * x" + std::to_string(i) + "^2"});
    }
    plants.push_back(std::make_unique<EquationsPlant>(s));
    workspaces.push_back(plants.back()->MakeWorkspace());
  }
  for (int round = 0; round < 2; ++round)
    for (int k = 0; k < 12; ++k) {
      const Eigen::VectorXd x = Eigen::VectorXd::Constant(k + 1, 2.0);
      Eigen::VectorXd f, mu = Eigen::VectorXd::Ones(k + 1);
      Eigen::MatrixXd jac, hess;
      const EquationsPlant& plant = *plants[static_cast<std::size_t>(k)];
      plant.WeightedHessian(*workspaces[static_cast<std::size_t>(k)], x, Eigen::VectorXd(0), 0.0,
                            mu, &f, &jac, &hess);
      CHECK(f == Eigen::VectorXd::Constant(k + 1, 4.0 * k));
      CHECK(hess == Eigen::MatrixXd(2.0 * k * Eigen::MatrixXd::Identity(k + 1, k + 1)));
      // Another plant's workspace (registers for another program) is refused.
      CHECK_THROWS_AS(plant.WeightedHessian(*workspaces[static_cast<std::size_t>((k + 1) % 12)], x,
                                            Eigen::VectorXd(0), 0.0, mu, &f, &jac, &hess),
                      std::logic_error);
    }
  // Destroyed and re-created with another size, possibly at the same
  // address: the old plant's workspace (kept) is still refused.
  std::unique_ptr<nmpc::PlantWorkspace> previous;
  for (int k = 0; k < 20; ++k) {
    EquationsSpec s;
    s.states = {"a"};
    if (k % 2) s.states.push_back("b");
    for (const std::string& name : s.states)
      s.equations.push_back({name, "a * " + std::to_string(k)});
    auto plant = std::make_unique<EquationsPlant>(s);
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(plant->num_states(), 1.0);
    Eigen::VectorXd f;
    Eigen::MatrixXd fx, fu;
    if (previous)
      CHECK_THROWS_AS(plant->Linearize(*previous, x, Eigen::VectorXd(0), 0.0, &f, &fx, &fu),
                      std::logic_error);
    previous = plant->MakeWorkspace();
    plant->Linearize(*previous, x, Eigen::VectorXd(0), 0.0, &f, &fx, &fu);
    CHECK(f == Eigen::VectorXd::Constant(plant->num_states(), k));
    CHECK(fx.col(0) == Eigen::VectorXd::Constant(plant->num_states(), k));
  }
}

TEST_CASE("random token strings either compile or fail with a located EquationsError", "[expr]") {
  // Tokens of the grammar and a few that are not; every outcome must be a
  // plant or an EquationsError whose column lies inside the expression.
  const std::vector<std::string> tokens = {"p",    "v",   "u",   "mu",    "t",   "pi",  "damp",
                                           "1",    "2.5", ".5",  "1e3",   "1e",  "+",   "-",
                                           "*",    "/",   "^",   "(",     ")",   ",",   "<",
                                           "<=",   ">",   ">=",  "==",    "!=",  "&&",  "||",
                                           "!",    "if",  "sin", "atan2", "pow", "min", "hypot",
                                           "sqrt", "q",   "=",   "&",     "$",   " "};
  std::mt19937 rng(123);
  int compiled = 0, rejected = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::string text;
    const int length = 1 + static_cast<int>(rng() % 12);
    for (int k = 0; k < length; ++k) text += tokens[rng() % tokens.size()] + (rng() % 2 ? " " : "");
    EquationsSpec s = equation_models::VanDerPol();
    s.equations[1].second = text;
    INFO("'" << text << "'");
    try {
      const EquationsPlant plant(s);
      Eigen::VectorXd f;
      Eigen::MatrixXd jac, hess;
      plant.WeightedHessian(*plant.MakeWorkspace(), Eigen::Vector2d(0.3, -0.2),
                            Eigen::VectorXd::Constant(1, 0.1), 0.5, Eigen::Vector2d(1.0, 1.0), &f,
                            &jac, &hess);
      CHECK(MaxAbs(hess - hess.transpose()) == 0.0);
      ++compiled;
    } catch (const EquationsError& e) {
      CHECK(e.key() == "v");
      CHECK(e.column() >= 1);
      CHECK(e.column() <= static_cast<int>(text.size()) + 1);
      ++rejected;
    }
  }
  CHECK(compiled > 50);  // the generator does reach valid expressions
  CHECK(rejected > 50);
}
