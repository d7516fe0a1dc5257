// The table of elementary functions (expr/elementary.h): every function's
// first and second derivatives against central differences at interior
// points, and its documented behaviour at the edge points.
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "nmpc_sim/expr/elementary.h"

using nmpc::expr::Binary;
using nmpc::expr::Function;
using nmpc::expr::FunctionInfo;
using nmpc::expr::FunctionTable;
using nmpc::expr::kNumFunctions;
using nmpc::expr::Unary;

namespace {

double RelErr(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

// Interior points of each function's domain, away from switches.
std::vector<double> UnaryPoints(const std::string& name) {
  if (name == "asin" || name == "acos") return {-0.7, 0.1, 0.6};
  if (name == "log" || name == "sqrt") return {0.3, 1.7, 4.0};
  if (name == "tan") return {-1.1, 0.4, 1.2};
  return {-1.3, 0.4, 2.1};
}
std::vector<std::pair<double, double>> BinaryPoints(const std::string& name) {
  if (name == "pow") return {{0.7, 1.3}, {2.1, -0.4}, {1.5, 2.5}};
  if (name == "min" || name == "max") return {{0.7, 1.3}, {2.1, -0.4}, {-1.5, 2.5}};
  return {{0.3, -1.2}, {1.1, 0.4}, {-0.8, -0.5}};
}

void CheckUnary(const FunctionInfo& f, double x) {
  INFO(f.name << " at " << x);
  const Unary r = f.unary(x);
  CHECK(r.v == nmpc::expr::UnaryValue(f.function, x));  // bit for bit
  const double h = 1e-5 * std::max(1.0, std::abs(x));
  const double d_fd = (f.unary(x + h).v - f.unary(x - h).v) / (2 * h);
  const double dd_fd = (f.unary(x + h).d - f.unary(x - h).d) / (2 * h);
  const double h2 = 1e-4 * std::max(1.0, std::abs(x));
  const double dd_values =
      (f.unary(x + h2).v - 2 * r.v + f.unary(x - h2).v) / (h2 * h2);  // from values alone
  CHECK(RelErr(r.d, d_fd) < 1e-6);
  CHECK(RelErr(r.dd, dd_fd) < 1e-6);
  CHECK(RelErr(r.dd, dd_values) < 1e-4);
}

void CheckBinary(const FunctionInfo& f, double a, double b, bool in_table = true) {
  INFO(f.name << " at (" << a << ", " << b << ")");
  const Binary r = f.binary(a, b);
  if (in_table) CHECK(r.v == nmpc::expr::BinaryValue(f.function, a, b));
  const double h = 1e-5;
  auto at = [&](double da, double db) { return f.binary(a + da, b + db); };
  CHECK(RelErr(r.da, (at(h, 0).v - at(-h, 0).v) / (2 * h)) < 1e-6);
  CHECK(RelErr(r.db, (at(0, h).v - at(0, -h).v) / (2 * h)) < 1e-6);
  CHECK(RelErr(r.daa, (at(h, 0).da - at(-h, 0).da) / (2 * h)) < 1e-6);
  CHECK(RelErr(r.dab, (at(0, h).da - at(0, -h).da) / (2 * h)) < 1e-6);
  CHECK(RelErr(r.dab, (at(h, 0).db - at(-h, 0).db) / (2 * h)) < 1e-6);  // symmetric
  CHECK(RelErr(r.dbb, (at(0, h).db - at(0, -h).db) / (2 * h)) < 1e-6);
  const double k = 1e-4;
  const double daa_values = (at(k, 0).v - 2 * r.v + at(-k, 0).v) / (k * k);
  const double dbb_values = (at(0, k).v - 2 * r.v + at(0, -k).v) / (k * k);
  const double dab_values = (at(k, k).v - at(k, -k).v - at(-k, k).v + at(-k, -k).v) / (4 * k * k);
  CHECK(RelErr(r.daa, daa_values) < 1e-4);
  CHECK(RelErr(r.dbb, dbb_values) < 1e-4);
  CHECK(RelErr(r.dab, dab_values) < 1e-4);
}

}  // namespace

TEST_CASE("the elementary table lists every function of the grammar once", "[expr]") {
  const std::set<std::string> expected = {"sin",  "cos",   "tan",  "asin",  "acos", "atan",
                                          "sinh", "cosh",  "tanh", "exp",   "log",  "sqrt",
                                          "abs",  "atan2", "pow",  "hypot", "min",  "max"};
  std::set<std::string> names;
  for (int i = 0; i < kNumFunctions; ++i) {
    const FunctionInfo& f = FunctionTable()[i];
    CHECK(static_cast<int>(f.function) == i);
    CHECK(names.insert(f.name).second);
    CHECK((f.arity == 1 ? f.unary != nullptr : f.binary != nullptr));
    CHECK(nmpc::expr::FindFunction(f.name) == &f);
  }
  CHECK(names == expected);
  CHECK(nmpc::expr::FindFunction("sine") == nullptr);
}

TEST_CASE("every elementary function's derivatives match central differences", "[expr]") {
  for (int i = 0; i < kNumFunctions; ++i) {
    const FunctionInfo& f = FunctionTable()[i];
    if (f.arity == 1)
      for (double x : UnaryPoints(f.name)) CheckUnary(f, x);
    else
      for (const auto& [a, b] : BinaryPoints(f.name)) CheckBinary(f, a, b);
  }
  // The operators with their own entries: division and x^c (constant c).
  for (const auto& [a, b] : BinaryPoints("")) {
    INFO("divide at (" << a << ", " << b << ")");
    const FunctionInfo divide{Function::kPow, "divide", 2, nullptr, nmpc::expr::DivideD, false};
    CHECK(nmpc::expr::DivideD(a, b).v == a / b);
    CheckBinary(divide, a, b, false);
  }
  for (double c : {2.0, 3.0, -1.0, 0.5, 2.5, -1.7}) {
    for (double x : {0.3, 1.7, 4.0}) {
      INFO("x^" << c << " at " << x);
      const double h = 1e-5;
      const Unary r = nmpc::expr::PowConstD(x, c);
      CHECK(r.v == nmpc::expr::PowConstValue(x, c));
      CHECK(RelErr(r.v, std::pow(x, c)) < 1e-15);
      auto at = [&](double dx) { return nmpc::expr::PowConstD(x + dx, c); };
      CHECK(RelErr(r.d, (at(h).v - at(-h).v) / (2 * h)) < 1e-6);
      CHECK(RelErr(r.dd, (at(h).d - at(-h).d) / (2 * h)) < 1e-6);
    }
  }
}

TEST_CASE("atan2 is differentiated as the angle, on both axes", "[expr]") {
  using nmpc::expr::Atan2D;
  // Positive x axis, negative x axis (the branch cut: value pi), both y half-axes.
  struct Case {
    double y, x, dy, dx;
  };
  for (const Case& c : {Case{0.0, 2.0, 0.5, 0.0}, Case{0.0, -2.0, -0.5, 0.0},
                        Case{2.0, 0.0, 0.0, -0.5}, Case{-2.0, 0.0, 0.0, 0.5}}) {
    INFO("atan2 at y = " << c.y << ", x = " << c.x);
    const Binary r = Atan2D(c.y, c.x);
    CHECK(r.da == c.dy);
    CHECK(r.db == c.dx);
    CHECK(std::isfinite(r.daa));
    CHECK(std::isfinite(r.dab));
    CHECK(std::isfinite(r.dbb));
    // One-sided differences from the side of y >= 0 (atan2 jumps across the
    // negative x axis).
    const double h = 1e-7;
    CHECK(RelErr(r.da, (std::atan2(c.y + h, c.x) - std::atan2(c.y, c.x)) / h) < 1e-6);
    CHECK(RelErr(r.db, (std::atan2(c.y, c.x + h) - std::atan2(c.y, c.x - h)) / (2 * h)) < 1e-6);
  }
  // Not atan(y / x): at x = 0 that is NaN, the angle's derivative is not.
  const Binary on_axis = Atan2D(1.0, 0.0);
  CHECK(on_axis.da == 0.0);
  CHECK(on_axis.db == -1.0);
  // The origin: undefined, reported.
  const Binary origin = Atan2D(0.0, 0.0);
  CHECK(std::isnan(origin.da));
  CHECK(std::isnan(origin.db));
  CHECK(std::isnan(origin.dab));
}

TEST_CASE("sqrt, log, asin, acos at the edges of their domains are reported", "[expr]") {
  const Unary s = nmpc::expr::SqrtD(0.0);
  CHECK(s.v == 0.0);
  CHECK(s.d == INFINITY);
  CHECK(s.dd == -INFINITY);
  CHECK(std::isnan(nmpc::expr::SqrtD(-1.0).v));
  const Unary l = nmpc::expr::LogD(0.0);
  CHECK(l.v == -INFINITY);
  CHECK(l.d == INFINITY);
  CHECK(std::isnan(nmpc::expr::LogD(-1.0).v));
  CHECK(nmpc::expr::AsinD(1.0).d == INFINITY);
  CHECK(nmpc::expr::AsinD(-1.0).d == INFINITY);
  CHECK(nmpc::expr::AcosD(1.0).d == -INFINITY);
  CHECK(std::isnan(nmpc::expr::AsinD(2.0).v));
  CHECK(std::isnan(nmpc::expr::AsinD(2.0).d));
  const Unary h = nmpc::expr::AtanD(0.0);
  CHECK(h.d == 1.0);
  CHECK(h.dd == 0.0);
}

TEST_CASE("powers at 0 and at negative bases", "[expr]") {
  using nmpc::expr::PowConstD;
  const Unary sq = PowConstD(0.0, 2.0);  // x^2 at 0
  CHECK(sq.v == 0.0);
  CHECK(sq.d == 0.0);
  CHECK(sq.dd == 2.0);
  const Unary cube = PowConstD(0.0, 3.0);
  CHECK(cube.d == 0.0);
  CHECK(cube.dd == 0.0);
  const Unary one = PowConstD(0.0, 1.0);  // (not NaN from 0 * 0^-1)
  CHECK(one.d == 1.0);
  CHECK(one.dd == 0.0);
  const Unary zero = PowConstD(0.0, 0.0);
  CHECK(zero.v == 1.0);
  CHECK(zero.d == 0.0);
  CHECK(PowConstD(0.0, 0.5).d == INFINITY);  // like sqrt
  const Unary p15 = PowConstD(0.0, 1.5);
  CHECK(p15.d == 0.0);
  CHECK(p15.dd == INFINITY);
  CHECK(PowConstD(0.0, -1.0).v == INFINITY);
  // Integer exponents at a negative base are defined...
  const Unary neg = PowConstD(-2.0, 3.0);
  CHECK(neg.v == -8.0);
  CHECK(neg.d == 12.0);
  CHECK(neg.dd == -12.0);
  // ... non-integer ones are not.
  const Unary bad = PowConstD(-2.0, 2.5);
  CHECK(std::isnan(bad.v));
  CHECK(std::isnan(bad.d));
  // pow with a variable exponent: the b-partials need a > 0.
  const Binary p0 = nmpc::expr::PowD(0.0, 2.0);
  CHECK(p0.v == 0.0);
  CHECK(p0.da == 0.0);
  CHECK(std::isnan(p0.db));
  const Binary pn = nmpc::expr::PowD(-2.0, 2.0);
  CHECK(pn.v == 4.0);
  CHECK(pn.da == -4.0);
  CHECK(std::isnan(pn.db));
  CHECK(std::isnan(pn.dbb));
  CHECK(std::isnan(nmpc::expr::PowD(-2.0, 2.5).v));
}

TEST_CASE("abs, min, max at their switch take the documented one-sided derivative", "[expr]") {
  const Unary a0 = nmpc::expr::AbsD(0.0);
  CHECK(a0.v == 0.0);
  CHECK(a0.d == 1.0);  // the right derivative (x >= 0 selects x)
  CHECK(a0.dd == 0.0);
  CHECK(nmpc::expr::AbsD(-0.0).d == 1.0);
  CHECK(nmpc::expr::AbsD(-1e-300).d == -1.0);
  CHECK(nmpc::expr::AbsD(-3.0).dd == 0.0);
  // Ties: the first argument's derivative.
  const Binary mn = nmpc::expr::MinD(1.0, 1.0), mx = nmpc::expr::MaxD(1.0, 1.0);
  CHECK(mn.da == 1.0);
  CHECK(mn.db == 0.0);
  CHECK(mx.da == 1.0);
  CHECK(mx.db == 0.0);
  CHECK(nmpc::expr::MinD(2.0, 1.0).db == 1.0);
  CHECK(nmpc::expr::MaxD(1.0, 2.0).db == 1.0);
  for (const Binary& r : {mn, mx}) {
    CHECK(r.daa == 0.0);
    CHECK(r.dab == 0.0);
    CHECK(r.dbb == 0.0);
  }
  // hypot at the origin: undefined, reported.
  const Binary h = nmpc::expr::HypotD(0.0, 0.0);
  CHECK(h.v == 0.0);
  CHECK(std::isnan(h.da));
  CHECK(std::isnan(h.dab));
  // On an axis: finite, the direction's cosine.
  const Binary ha = nmpc::expr::HypotD(0.0, -3.0);
  CHECK(ha.da == 0.0);
  CHECK(ha.db == -1.0);
}
