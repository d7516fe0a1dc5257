// The sampled loop as on hardware (simulation/sampled_loop.h): measurement
// noise statistics, the EKF (estimation/ekf.h) against closed forms, the
// one-sample delay and the actuator rate limit.
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include <catch2/catch.hpp>

#include "equation_models.h"
#include "nmpc_sim/estimation/ekf.h"
#include "nmpc_sim/estimation/sample_predictor.h"
#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/simulation/sampled_loop.h"
#include "nmpc_sim/simulation/simulator.h"

using namespace nmpc;

namespace {

// A sampled controller u = law(t, x); it records every call.
class LawController final : public Controller {
 public:
  using Law = std::function<Eigen::VectorXd(double, const Eigen::VectorXd&)>;
  LawController(double dt, int nu, Law law) : dt_(dt), nu_(nu), law_(std::move(law)) {}
  const std::string& type_name() const override {
    static const std::string n = "law";
    return n;
  }
  int num_controls() const override { return nu_; }
  double sample_period() const override { return dt_; }
  void Reset() override { calls.clear(); }
  void Compute(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override {
    calls.push_back({t, x});
    *u = law_(t, x);
  }
  struct Call {
    double t;
    Eigen::VectorXd x;
  };
  std::vector<Call> calls;

 private:
  double dt_;
  int nu_;
  Law law_;
};

SimulatorOptions Options(double t_end) {
  SimulatorOptions o;
  o.t_end = t_end;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return o;
}

SampledLoopOptions LoopOptions(const SimulatorOptions& sim, int nx) {
  SampledLoopOptions o;
  o.t0 = sim.t0;
  o.t_end = sim.t_end;
  o.output_dt = sim.output_dt;
  for (int i = 0; i < nx; ++i) o.measured.push_back(i);
  o.noise_std = Eigen::VectorXd::Zero(nx);
  return o;
}

// Pendulum damped by a sampled PD law (stays near the bottom).
LawController::Law PendulumPd() {
  return [](double, const Eigen::VectorXd& x) {
    return Eigen::VectorXd::Constant(1, -2.0 * x(0) - 1.0 * x(1));
  };
}

}  // namespace

TEST_CASE("sampled loop: measurement noise has the declared standard deviation and no bias",
          "[sampled_loop]") {
  auto plant = MakePlant("pendulum");
  const SimulatorOptions sim = Options(20.0);  // 2001 samples at dt = 0.01
  SampledLoopOptions o = LoopOptions(sim, 2);
  o.noise_std = (Eigen::VectorXd(2) << 0.01, 0.2).finished();
  o.seed = 7;
  SampledLoop loop(std::make_unique<LawController>(0.01, 1, PendulumPd()), *plant, o);
  const SimulationResult r =
      Simulate(*plant, loop, (Eigen::VectorXd(2) << 0.5, 0.0).finished(), sim);
  REQUIRE(r.ok);
  REQUIRE(loop.samples().size() == r.times.size());
  REQUIRE(r.times.size() >= 2000);
  for (int j = 0; j < 2; ++j) {
    double sum = 0, sum2 = 0;
    const double n = static_cast<double>(r.times.size());
    for (size_t k = 0; k < r.times.size(); ++k) {
      REQUIRE(loop.samples()[k].measured);
      const double e = loop.samples()[k].y(j) - r.states[k](j);
      sum += e;
      sum2 += e * e;
    }
    const double mean = sum / n, std = std::sqrt((sum2 - n * mean * mean) / (n - 1));
    INFO("state " << j << ": sample std " << std << ", declared " << o.noise_std(j));
    CHECK(std::abs(std - o.noise_std(j)) <= 0.05 * o.noise_std(j));
    CHECK(std::abs(mean) <= 4.0 * o.noise_std(j) / std::sqrt(n));
  }
  // Without an estimator the controller is given the measurement itself.
  const auto& inner = dynamic_cast<const LawController&>(loop.inner());
  REQUIRE(inner.calls.size() == r.times.size());
  for (size_t k = 0; k < inner.calls.size(); ++k) CHECK(inner.calls[k].x == loop.samples()[k].y);
}

TEST_CASE("sampled loop: a slower measurement rate measures every n-th sample and holds it",
          "[sampled_loop]") {
  auto plant = MakePlant("pendulum");
  const SimulatorOptions sim = Options(1.0);
  SampledLoopOptions o = LoopOptions(sim, 2);
  o.measurement_every = 3;
  SampledLoop loop(std::make_unique<LawController>(0.1, 1, PendulumPd()), *plant, o);
  const SimulationResult r =
      Simulate(*plant, loop, (Eigen::VectorXd(2) << 0.5, 0.0).finished(), sim);
  REQUIRE(r.ok);
  REQUIRE(loop.samples().size() == 11);
  for (size_t k = 0; k < loop.samples().size(); ++k) {
    const LoopSample& s = loop.samples()[k];
    CHECK(s.measured == (k % 3 == 0));
    CHECK(s.estimate == r.states[k - k % 3]);  // exact measurement, held
  }
}

TEST_CASE("sampled loop: the same seed repeats the noise, another seed changes it",
          "[sampled_loop]") {
  auto plant = MakePlant("pendulum");
  const SimulatorOptions sim = Options(1.0);
  auto run = [&](std::uint64_t seed) {
    SampledLoopOptions o = LoopOptions(sim, 2);
    o.noise_std = Eigen::VectorXd::Constant(2, 0.05);
    o.seed = seed;
    SampledLoop loop(std::make_unique<LawController>(0.1, 1, PendulumPd()), *plant, o);
    const SimulationResult first = Simulate(*plant, loop, Eigen::VectorXd::Constant(2, 0.3), sim);
    std::vector<Eigen::VectorXd> y;
    for (const auto& s : loop.samples()) y.push_back(s.y);
    // Reset restarts the stream: a second run of the same object repeats it.
    const SimulationResult again = Simulate(*plant, loop, Eigen::VectorXd::Constant(2, 0.3), sim);
    for (size_t k = 0; k < y.size(); ++k) CHECK(loop.samples()[k].y == y[k]);
    CHECK(first.states.back() == again.states.back());
    return y;
  };
  const auto a = run(1), b = run(1), c = run(2);
  REQUIRE(a.size() == b.size());
  bool differs = false;
  for (size_t k = 0; k < a.size(); ++k) {
    CHECK(a[k] == b[k]);
    differs = differs || a[k] != c[k];
  }
  CHECK(differs);
}

TEST_CASE("EKF: with every state measured exactly, the update returns the measurement",
          "[sampled_loop][ekf]") {
  // H = I and R = 0: S = P-, K = P- S^-1 = I, so x = y whatever the prior.
  // The quadcopter model, a prior far from the truth, a full covariance.
  auto model = MakePlant("quadcopter");
  const int nx = model->num_states();
  SamplePredictor predictor(*model, 0.1, 4);
  EkfOptions o;
  for (int i = 0; i < nx; ++i) o.measured.push_back(i);
  o.process_std = Eigen::VectorXd::Constant(nx, 0.05);
  o.noise_std = Eigen::VectorXd::Zero(nx);
  ExtendedKalmanFilter ekf(&predictor, o);
  Eigen::MatrixXd L = Eigen::MatrixXd::Identity(nx, nx);
  for (int i = 1; i < nx; ++i) L(i, i - 1) = 0.3;
  ekf.Reset(Eigen::VectorXd::Constant(nx, 0.7), 0.2 * L * L.transpose());
  const Eigen::VectorXd hover = Eigen::VectorXd::Constant(4, 4.905);
  Eigen::VectorXd truth = Eigen::VectorXd::LinSpaced(nx, -0.5, 0.6);
  for (int k = 0; k < 20; ++k) {
    ekf.Update(truth);
    INFO("sample " << k);
    CHECK((ekf.state() - truth).cwiseAbs().maxCoeff() <= 1e-9);
    ekf.Predict(hover, 0.1 * k, 0.1);
    truth += Eigen::VectorXd::Constant(nx, 0.01 * (k % 3 - 1));  // any other truth
  }
}

TEST_CASE("EKF: a scalar linear system converges to the closed-form steady-state covariance",
          "[sampled_loop][ekf]") {
  // xdot = -x + u: Phi = a x + b u with a the RK4 amplification of one
  // substep, p(-h) = 1 - h + h^2/2 - h^3/6 + h^4/24, to the power nh. The
  // filter's prior variance M converges to the positive root of the scalar
  // Riccati equation  M = a^2 M r / (M + r) + q:
  //   M^2 + M (r (1 - a^2) - q) - q r = 0.
  EquationsSpec spec;
  spec.states = {"x"};
  spec.controls = {"u"};
  spec.equations = {{"x", "-x + u"}};
  EquationsPlant model(spec);
  const double dt = 0.2;
  const int nh = 3;
  SamplePredictor predictor(model, dt, nh);
  const double h = dt / nh;
  const double a = std::pow(1 - h + h * h / 2 - h * h * h / 6 + h * h * h * h / 24, nh);
  const double q = 0.3 * 0.3, r = 0.5 * 0.5;
  EkfOptions o;
  o.measured = {0};
  o.process_std = Eigen::VectorXd::Constant(1, 0.3);
  o.noise_std = Eigen::VectorXd::Constant(1, 0.5);
  ExtendedKalmanFilter ekf(&predictor, o);
  ekf.Reset(Eigen::VectorXd::Constant(1, 2.0), Eigen::MatrixXd::Constant(1, 1, 10.0));
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.4);
  // The prediction itself is the RK4 map: x- = a x + (1 - a) u for this system.
  const double x_before = ekf.state()(0);
  ekf.Predict(u, 0.0, dt);
  CHECK(ekf.state()(0) == Approx(a * x_before + (1 - a) * 0.4).epsilon(1e-13));
  double M = 0;
  for (int k = 0; k < 200; ++k) {
    M = ekf.covariance()(0, 0);
    ekf.Update(Eigen::VectorXd::Constant(1, 0.1 * std::sin(k)));
    ekf.Predict(u, dt * (k + 1), dt);
  }
  const double c = r * (1 - a * a) - q;
  const double M_star = 0.5 * (-c + std::sqrt(c * c + 4 * q * r));
  CHECK(M == Approx(M_star).epsilon(1e-12));
  CHECK(ekf.covariance()(0, 0) == Approx(M_star).epsilon(1e-12));
}

TEST_CASE("EKF: its Jacobian is the exact derivative of its prediction", "[sampled_loop][ekf]") {
  // P- = A P A' + Q with P = e_i e_i' and Q = 0 gives A(:, i) A(:, i)': compare
  // A(:, i) with central differences of the prediction.
  auto model = MakePlant("quadcopter");
  const int nx = model->num_states();
  SamplePredictor predictor(*model, 0.05, 5);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(nx, -0.2, 0.3);
  const Eigen::VectorXd u = (Eigen::VectorXd(4) << 5.0, 4.5, 5.2, 4.8).finished();
  Eigen::VectorXd x_next, xp, xm;
  Eigen::MatrixXd A;
  predictor.Linearize(x, u, 0.3, 0.05, &x_next, &A);
  Eigen::VectorXd direct;
  predictor.Predict(x, u, 0.3, 0.05, &direct);
  CHECK((direct - x_next).cwiseAbs().maxCoeff() <= 1e-14);
  for (int i = 0; i < nx; ++i) {
    const double eps = 1e-6;
    Eigen::VectorXd d = Eigen::VectorXd::Zero(nx);
    d(i) = eps;
    predictor.Predict(x + d, u, 0.3, 0.05, &xp);
    predictor.Predict(x - d, u, 0.3, 0.05, &xm);
    CHECK(((xp - xm) / (2 * eps) - A.col(i)).cwiseAbs().maxCoeff() <= 1e-7);
  }
  EkfOptions o;
  o.process_std = Eigen::VectorXd::Zero(nx);
  ExtendedKalmanFilter ekf(&predictor, o);
  Eigen::MatrixXd P0 = Eigen::MatrixXd::Zero(nx, nx);
  P0(3, 3) = 1.0;
  ekf.Reset(x, P0);
  ekf.Predict(u, 0.3, 0.05);
  CHECK((ekf.covariance() - A.col(3) * A.col(3).transpose()).cwiseAbs().maxCoeff() <= 1e-14);
}

TEST_CASE(
    "sampled loop: a one-sample delay applies at t_k+1 the command computed from the "
    "state predicted for t_k+1",
    "[sampled_loop][delay]") {
  auto plant = MakePlant("pendulum");
  const SimulatorOptions sim = Options(1.0);
  SampledLoopOptions o = LoopOptions(sim, 2);
  o.delay = 1;
  o.rk4_steps = 8;
  SampledLoop loop(std::make_unique<LawController>(0.1, 1, PendulumPd()), *plant, o);
  const Eigen::VectorXd x0 = (Eigen::VectorXd(2) << 0.5, 0.0).finished();
  const SimulationResult r = Simulate(*plant, loop, x0, sim);
  REQUIRE(r.ok);
  const auto& calls = dynamic_cast<const LawController&>(loop.inner()).calls;
  const auto& samples = loop.samples();
  REQUIRE(samples.size() == 11);
  // k = 0 computes its own command from x0 and the one for t1: then one per sample but the last.
  REQUIRE(calls.size() == samples.size());
  CHECK(calls[0].t == 0.0);
  CHECK(calls[0].x == x0);
  CHECK(r.controls[0] == PendulumPd()(0.0, x0));
  SamplePredictor predictor(*plant, 0.1, 8);
  for (size_t k = 1; k < samples.size(); ++k) {
    INFO("sample " << k);
    // The call made during sample k-1 is for t_k, from the model's prediction.
    CHECK(calls[k].t == r.times[k]);
    Eigen::VectorXd predicted;
    predictor.Predict(r.states[k - 1], r.controls[k - 1], r.times[k - 1],
                      r.times[k] - r.times[k - 1], &predicted);
    CHECK((calls[k].x - predicted).cwiseAbs().maxCoeff() <= 1e-15);
    CHECK(r.controls[k] == PendulumPd()(r.times[k], calls[k].x));
    // The model is the plant: the prediction is the true state to RK4 accuracy.
    CHECK((calls[k].x - r.states[k]).cwiseAbs().maxCoeff() <= 1e-7);
  }
}

TEST_CASE("sampled loop: the rate limit moves the applied control by at most rate x period",
          "[sampled_loop][rate]") {
  auto plant = MakePlant("pendulum");
  const SimulatorOptions sim = Options(2.0);
  SampledLoopOptions o = LoopOptions(sim, 2);
  o.u_rate_max = Eigen::VectorXd::Constant(1, 4.0);  // 0.4 per sample of 0.1 s
  auto step = [](double t, const Eigen::VectorXd&) {
    return Eigen::VectorXd::Constant(1, t < 0.45 ? 0.0 : (t < 1.45 ? 2.0 : -1.0));
  };
  SampledLoop loop(std::make_unique<LawController>(0.1, 1, step), *plant, o);
  const SimulationResult r = Simulate(*plant, loop, Eigen::VectorXd::Zero(2), sim);
  REQUIRE(r.ok);
  const std::vector<double> expected = {0,   0,   0,   0,   0,   0.4, 0.8, 1.2, 1.6, 2.0, 2.0,
                                        2.0, 2.0, 2.0, 2.0, 1.6, 1.2, 0.8, 0.4, 0.0, -0.4};
  REQUIRE(r.controls.size() == expected.size());
  int limited = 0;
  for (size_t k = 0; k < expected.size(); ++k) {
    INFO("sample " << k);
    CHECK(r.controls[k](0) == Approx(expected[k]).margin(1e-12));
    limited += loop.samples()[k].rate_limited;
  }
  CHECK(limited ==
        4 + 6);  // the ramp up (4 samples before 2.0) and the ramp down (6 of 7, -0.4 short of -1)
}
