// The closed-loop simulator: row times, accuracy against an independent
// tight integration, the zero-order hold, and fault reporting.
#include <cmath>
#include <limits>
#include <string>

#include <boost/numeric/odeint.hpp>
#include <catch2/catch.hpp>

#include "nmpc_sim/common/time_grid.h"
#include "nmpc_sim/controllers/constant_controller.h"
#include "nmpc_sim/controllers/open_loop_controller.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/references/flatness_reference.h"
#include "nmpc_sim/simulation/simulator.h"

using namespace nmpc;

namespace {

// An independent integration: Odeint's Cash-Karp 5(4) at 1e-12, constant u.
Eigen::VectorXd TightIntegration(const Plant& plant, Eigen::VectorXd x0, const Eigen::VectorXd& u,
                                 double t0, double t1) {
  namespace odeint = boost::numeric::odeint;
  std::vector<double> s(x0.data(), x0.data() + x0.size());
  const auto ws = plant.MakeWorkspace();
  auto rhs = [&](const std::vector<double>& y, std::vector<double>& dy, double t) {
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(y.data(), y.size()), f;
    plant.Dynamics(*ws, x, u, t, &f);
    for (int i = 0; i < f.size(); ++i) dy[i] = f(i);
  };
  odeint::integrate_adaptive(
      odeint::make_controlled(1e-12, 1e-12, odeint::runge_kutta_cash_karp54<std::vector<double>>()),
      rhs, s, t0, t1, 1e-4);
  return Eigen::Map<Eigen::VectorXd>(s.data(), s.size());
}

class CountingSampled final : public Controller {
 public:
  explicit CountingSampled(double dt) : dt_(dt) {}
  const std::string& type_name() const override {
    static const std::string n = "counting";
    return n;
  }
  int num_controls() const override { return 1; }
  double sample_period() const override { return dt_; }
  void Reset() override { times.clear(); }
  void Compute(double t, const Eigen::VectorXd&, Eigen::VectorXd* u) override {
    times.push_back(t);
    *u = Eigen::VectorXd::Constant(1, std::floor(t / dt_ + 0.5));  // changes every sample
  }
  std::vector<double> times;

 private:
  double dt_;
};

}  // namespace

TEST_CASE("row times: samples, grid, first and last", "[simulator]") {
  std::vector<bool> is_sample;
  auto times = RowTimes(0.0, 2.5, 0.1, 0.0, &is_sample);
  REQUIRE(times.size() == 26);
  CHECK(times.front() == 0.0);
  CHECK(times.back() == 2.5);
  for (bool s : is_sample) CHECK(s);
  times = RowTimes(0.0, 1.0, 0.3, 0.25, &is_sample);
  // samples 0, .3, .6, .9, 1.0 and grid 0, .25, .5, .75, 1.0
  REQUIRE(times.size() == 8);
  CHECK(times.back() == 1.0);
  CHECK(is_sample[1] == false);  // 0.25
  CHECK(is_sample[2] == true);   // 0.3
  times = RowTimes(0.0, 4.0, 0.0, 0.01, &is_sample);
  CHECK(times.size() == 401);
  CHECK(times.back() == 4.0);
}

TEST_CASE("acrobot free swing agrees with a tight independent integration", "[simulator]") {
  auto plant = MakePlant("acrobot");
  ConstantController zero(Eigen::VectorXd::Zero(1));
  Eigen::VectorXd x0(4);
  x0 << M_PI / 16, M_PI / 16, 0, 0;
  SimulatorOptions options;
  options.t_end = 4.0;
  options.output_dt = 0.01;
  SimulationResult r = Simulate(*plant, zero, x0, options);
  REQUIRE(r.ok);
  REQUIRE(r.times.back() == 4.0);
  const Eigen::VectorXd exact = TightIntegration(*plant, x0, Eigen::VectorXd::Zero(1), 0.0, 4.0);
  CHECK((r.states.back() - exact).cwiseAbs().maxCoeff() < 1e-5);
}

TEST_CASE("sampled controllers are held between samples", "[simulator]") {
  auto plant = MakePlant("pendulum");
  CountingSampled controller(0.1);
  SimulatorOptions options;
  options.t_end = 0.25;
  options.output_dt = 0.05;
  Eigen::VectorXd x0(2);
  x0 << 0.3, 0.0;
  SimulationResult r = Simulate(*plant, controller, x0, options);
  REQUIRE(r.ok);
  // samples at 0, 0.1, 0.2 and the final one at t_end
  REQUIRE(controller.times.size() == 4);
  CHECK(controller.times.back() == 0.25);
  CHECK(r.num_samples == 4);
  // The state at 0.2 equals piecewise integration with u = 0 then u = 1.
  Eigen::VectorXd x = TightIntegration(*plant, x0, Eigen::VectorXd::Constant(1, 0.0), 0.0, 0.1);
  x = TightIntegration(*plant, x, Eigen::VectorXd::Constant(1, 1.0), 0.1, 0.2);
  int row = -1;
  for (size_t i = 0; i < r.times.size(); ++i)
    if (std::abs(r.times[i] - 0.2) < 1e-12) row = static_cast<int>(i);
  REQUIRE(row >= 0);
  CHECK((r.states[row] - x).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(r.controls[row](0) == 2.0);  // the new sample's value is recorded at 0.2
}

TEST_CASE("flatness feed-forward tracks the lemniscate", "[simulator]") {
  auto plant = MakePlant("quadcopter");
  auto ref = std::make_shared<FlatnessReference>(MakeLemniscate({}), QuadcopterParameters{});
  OpenLoopController controller(ref);
  Eigen::VectorXd x0;
  ref->State(0.0, &x0);
  SimulatorOptions options;
  options.t_end = 2.5;
  options.output_dt = 0.01;
  SimulationResult r = Simulate(*plant, controller, x0, options);
  REQUIRE(r.ok);
  double worst = 0.0;
  for (size_t i = 0; i < r.times.size(); ++i) {
    Eigen::VectorXd xr;
    ref->State(r.times[i], &xr);
    worst = std::max(worst, (r.states[i].head<3>() - xr.head<3>()).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-3);
  CHECK(worst > 0.0);
}

TEST_CASE("faults end the run with a message and keep the rows", "[simulator]") {
  auto plant = MakePlant("quadcopter");
  // Enormous thrust pitches the quadcopter through theta = pi/2 where W^-1 is singular.
  Eigen::VectorXd u(4);
  u << 0.0, 0.0, 1e6, 0.0;
  ConstantController controller(u);
  SimulatorOptions options;
  options.t_end = 10.0;
  options.output_dt = 0.01;
  SimulationResult r = Simulate(*plant, controller, Eigen::VectorXd::Zero(12), options);
  CHECK_FALSE(r.ok);
  CHECK_FALSE(r.message.empty());
  CHECK(r.failure_time < 10.0);
  CHECK(!r.times.empty());
  for (const auto& x : r.states) CHECK(x.allFinite());
}

namespace {

// Equal thrusts on the level planar quadrotor: y'' = 2 c / m - g, exactly,
// with c jumping from c1 to c2 at t_jump (a break of the law).
class StepThrust final : public Controller {
 public:
  StepThrust(double t_jump, double c1, double c2) : t_jump_(t_jump), c1_(c1), c2_(c2) {}
  const std::string& type_name() const override {
    static const std::string n = "step_thrust";
    return n;
  }
  int num_controls() const override { return 2; }
  double sample_period() const override { return 0.0; }
  void Compute(double t, const Eigen::VectorXd&, Eigen::VectorXd* u) override {
    *u = Eigen::VectorXd::Constant(2, t < t_jump_ ? c1_ : c2_);
  }
  std::vector<double> break_times() const override { return {t_jump_}; }

 private:
  double t_jump_, c1_, c2_;
};

}  // namespace

TEST_CASE("a continuous law's break times end the steps: a jump is integrated exactly",
          "[simulator]") {
  auto plant = MakePlant("planar_quadrotor");  // m = 1, g = 9.81
  const double t_jump = 0.137, a1 = 2 * 6.0 - 9.81, a2 = 2 * 3.0 - 9.81;
  StepThrust controller(t_jump, 6.0, 3.0);
  SimulatorOptions options;
  options.t_end = 0.5;
  options.output_dt = 0.1;  // no row at the jump
  const SimulationResult r = Simulate(*plant, controller, Eigen::VectorXd::Zero(6), options);
  REQUIRE(r.ok);
  const double yb = 0.5 * a1 * t_jump * t_jump, vb = a1 * t_jump, s = 0.5 - t_jump;
  // The pieces are quadratics, which the Runge-Kutta steps integrate exactly
  // unless a step straddles the jump.
  CHECK(std::abs(r.states.back()(1) - (yb + vb * s + 0.5 * a2 * s * s)) < 1e-12);
  CHECK(std::abs(r.states.back()(4) - (vb + a2 * s)) < 1e-12);
  CHECK(r.controls.back()(0) == 3.0);
}

TEST_CASE("open loop on a zero-order-hold nominal holds each knot's control", "[simulator]") {
  auto plant = MakePlant("planar_quadrotor");
  const Eigen::VectorXd times = (Eigen::VectorXd(4) << 0.0, 0.1, 0.2, 0.3).finished();
  Eigen::MatrixXd states = Eigen::MatrixXd::Zero(4, 6), controls(4, 2);
  controls << 6, 6, 3, 3, 5, 5, 5, 5;
  auto nominal =
      std::make_shared<NominalTrajectory>(times, states, controls, NominalInterpolation::kLinear,
                                          Eigen::MatrixXd(), NominalControl::kZeroOrder);
  OpenLoopController open_loop(nominal);
  CHECK(open_loop.break_times().size() == 4);
  SimulatorOptions options;
  options.t_end = 0.3;
  options.output_dt = 0.07;
  const SimulationResult r = Simulate(*plant, open_loop, Eigen::VectorXd::Zero(6), options);
  REQUIRE(r.ok);
  // y'' = 2 u - g on each interval, u held.
  double y = 0, v = 0;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * controls(k, 0) - 9.81;
    y += v * 0.1 + 0.5 * a * 0.01;
    v += a * 0.1;
  }
  CHECK(std::abs(r.states.back()(1) - y) < 1e-12);
  CHECK(std::abs(r.states.back()(4) - v) < 1e-12);
  // A linear-control nominal has no breaks.
  OpenLoopController linear(std::make_shared<NominalTrajectory>(times, states, controls));
  CHECK(linear.break_times().empty());
}

TEST_CASE("time grids are exact decimals where t0 and dt are", "[simulator]") {
  using nmpc::TimeGrid;
  CHECK(nmpc::DecimalPlaces(0.1) == 1);
  CHECK(nmpc::DecimalPlaces(0.05) == 2);
  CHECK(nmpc::DecimalPlaces(3.0) == 0);
  CHECK(nmpc::DecimalPlaces(-2.5) == 1);
  CHECK(nmpc::DecimalPlaces(1.0 / 3.0) == -1);
  CHECK(nmpc::DecimalPlaces(std::numeric_limits<double>::infinity()) == -1);
  CHECK(nmpc::DecimalPlaces(1e300) == -1);
  const TimeGrid g(0.0, 0.1);
  REQUIRE(g.decimal());
  CHECK(3 * 0.1 != 0.3);  // what the naive grid gets wrong
  CHECK(g(3) == 0.3);
  CHECK(g(7) == 0.7);
  for (long k = 0; k <= 1000; ++k)
    CHECK(g(k) == std::stod(std::to_string(k / 10) + "." + std::to_string(k % 10)));
  const TimeGrid shifted(0.3, 0.05);
  CHECK(shifted(1) == 0.35);
  CHECK(shifted(4) == 0.5);
  const TimeGrid odd(0.0, 4.0 / 41.0);  // not a short decimal: the floating-point grid
  CHECK_FALSE(odd.decimal());
  CHECK(odd(5) == 5 * (4.0 / 41.0));
  const TimeGrid huge(0.0, 0.1);
  CHECK(huge(1L << 60) == static_cast<double>(1L << 60) * 0.1);  // past 2^53: the fallback
}
