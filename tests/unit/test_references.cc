// Flat-output trajectories, the quadcopter flatness map (spec section 10
// values), and tabulated references.
#include <cmath>

#include <catch2/catch.hpp>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/references/constant_reference.h"
#include "nmpc_sim/references/flatness_reference.h"
#include "nmpc_sim/references/quadcopter_flatness.h"
#include "nmpc_sim/references/table_reference.h"

using namespace nmpc;

namespace {
double MaxAbs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }
Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(v.size());
  int i = 0;
  for (double x : v) out(i++) = x;
  return out;
}
}  // namespace

TEST_CASE("flatness map reproduces the spec's lemniscate values", "[references]") {
  FlatnessReference ref(MakeLemniscate({}), QuadcopterParameters{});
  struct Expected {
    double t;
    Eigen::VectorXd x, u;
  };
  const std::vector<Expected> cases = {
      {0.0, Vec({2, 0, 0, 0, -0.2759345002, 0, 0, 2.357022604, 0, 1.284323726, 0, 0}),
       Vec({4.5517216733, 5.0978463439, 5.6439710144, 5.0978463439})},
      {0.1,
       Vec({1.9861271788, 0.23352588635, 0, 0.12663059783, -0.27411525593, 0, -0.27713522005,
            2.2918523081, 0, 1.2308065943, 0.036361404202, 0}),
       Vec({4.6869017977, 6.6123749307, 5.7662080297, 3.4799415833})},
      {0.5,
       Vec({1.6627091513, 0.92403790602, 0, 0.47111848065, -0.23119526808, 0, -1.3098973021,
            0.90109177064, 0, 0.41112386145, 0.17571642731, 0}),
       Vec({5.4332281964, 9.0143687916, 6.3001971444, 1.8727561752})},
  };
  for (const auto& c : cases) {
    Eigen::VectorXd x, u;
    ref.State(c.t, &x);
    ref.Control(c.t, &u);
    INFO("t = " << c.t);
    CHECK(MaxAbs(x - c.x) < 1e-9);
    CHECK(MaxAbs(u - c.u) < 1e-9);
  }
}

TEST_CASE("flatness map with the library's tfac = 1.0", "[references]") {
  LemniscateOptions o;
  o.tfac = 1.0;
  FlatnessReference ref(MakeLemniscate(o), QuadcopterParameters{});
  Eigen::VectorXd u;
  ref.Control(0.0, &u);
  CHECK(MaxAbs(u - Vec({4.2482166308, 5.2970770242, 6.3459374176, 5.2970770242})) < 1e-9);
  ref.Control(1.0, &u);
  CHECK(MaxAbs(u - Vec({3.7348630775, 12.6000164547, 4.2225254747, -0.2892704431})) < 1e-9);
}

TEST_CASE("the flat state satisfies the quadcopter equations", "[references]") {
  auto plant = MakePlant("quadcopter");
  std::vector<std::unique_ptr<FlatOutputTrajectory>> trajectories;
  trajectories.push_back(MakeLemniscate({}));
  trajectories.push_back(MakeCircle({1.5, 0.8, 1.0}));
  trajectories.push_back(MakeHover({Eigen::Vector4d(1, 2, 3, 0.4)}));
  for (auto& trajectory : trajectories) {
    FlatnessReference ref(std::move(trajectory), QuadcopterParameters{});
    for (double t : {0.0, 0.37, 1.3, 2.9, 4.4}) {
      Eigen::VectorXd x, u, xp, xm, f;
      ref.State(t, &x);
      ref.Control(t, &u);
      const double h = 1e-5;
      ref.State(t + h, &xp);
      ref.State(t - h, &xm);
      plant->Dynamics(*plant->MakeWorkspace(), x, u, t, &f);
      INFO("t = " << t);
      CHECK(MaxAbs((xp - xm) / (2 * h) - f) <= 1e-6);
    }
  }
}

TEST_CASE("flat-output derivatives are exact", "[references]") {
  auto lemniscate = MakeLemniscate({});
  const double t = 0.83, h = 1e-4;
  const FlatOutputs a = lemniscate->Evaluate(t);
  const FlatOutputs p = lemniscate->Evaluate(t + h), m = lemniscate->Evaluate(t - h);
  for (int n = 0; n < 4; ++n)
    CHECK((((p.derivatives[n] - m.derivatives[n]) / (2 * h)) - a.derivatives[n + 1])
              .cwiseAbs()
              .maxCoeff() < 1e-6);
  const double w = std::sqrt(2.0) / 1.2;
  CHECK(a.derivatives[4](0) == Approx(2 * std::pow(w, 4) * std::cos(w * t)));
  CHECK(a.derivatives[4](1) == Approx(16 * std::pow(w, 4) * std::sin(2 * w * t)));
}

TEST_CASE("table reference interpolates linearly and clamps", "[references]") {
  Eigen::VectorXd times = Vec({0.0, 1.0, 3.0});
  Eigen::MatrixXd states(3, 2);
  states << 0, 10, 1, 20, 5, 0;
  TableReference ref(2, 1, times, states, Eigen::MatrixXd());
  Eigen::VectorXd x;
  ref.State(0.5, &x);
  CHECK(x(0) == Approx(0.5));
  CHECK(x(1) == Approx(15));
  ref.State(2.0, &x);
  CHECK(x(0) == Approx(3));
  CHECK(x(1) == Approx(10));
  ref.State(-1.0, &x);
  CHECK(x(0) == 0.0);
  ref.State(9.0, &x);
  CHECK(x(0) == 5.0);
  CHECK_FALSE(ref.has_control());
  Eigen::MatrixXd rows;
  SampleStates(ref, 0.0, 0.5, 3, &rows);
  REQUIRE(rows.rows() == 4);
  CHECK(rows(3, 0) == Approx(2.0));
}
