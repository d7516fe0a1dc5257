// End to end: measurement, EKF, delay and rate limits through the nmpc-sim
// binary (trajectory.csv's meas_/est_ columns, summary.json's sampled_loop),
// and the shipped studies quad_lemniscate_ekf and quad_lemniscate_delay.
#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include "test_support.h"

namespace fs = std::filesystem;

namespace {
using nmpc_test::Csv;
using nmpc_test::ReadCsv;
using nmpc_test::ReadText;
using nmpc_test::RunBinary;
const fs::path kSource = NMPC_SIM_SOURCE_DIR;

fs::path FreshDir(const std::string& name) {
  return nmpc_test::FreshDir("nmpc_sim_loop_e2e_", name);
}

fs::path WriteScenario(const std::string& name, const std::string& text) {
  const fs::path dir = FreshDir("scenario_" + name);
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

// A pendulum under a sampled (discrete) LQR about the bottom.
std::string PendulumLqr(const std::string& extra, double dt = 0.01, double t_end = 15.0,
                        const std::string& controller_extra = "") {
  std::ostringstream s;
  s << "name: loop_test\n"
       "plant: {type: pendulum, x0: [0.5, 0.0]}\n"
       "controller: {type: lqr, mode: discrete, dt: "
    << dt << ", Q: [10, 1], R: 1" << controller_extra << "}\n"
    << extra << "simulation: {t_end: " << t_end << ", seed: 3}\n";
  return s.str();
}

}  // namespace

TEST_CASE("e2e: trajectory.csv's measurements deviate from the truth by the declared noise",
          "[e2e][sampled_loop]") {
  const fs::path scenario = WriteScenario(
      "noise", PendulumLqr("measurement: {states: [omega, theta], noise_std: [0.1, 0.02]}\n"));
  const fs::path out = FreshDir("noise");
  REQUIRE(RunBinary("run " + scenario.string() + " -o " + out.string()) == 0);
  const Csv csv = ReadCsv(out / "trajectory.csv");
  REQUIRE(csv.rows.size() == 1501);  // every row a sample: >= 1000 measurements
  for (const auto& [state, declared] :
       {std::pair<std::string, double>{"theta", 0.02}, {"omega", 0.1}}) {
    const int truth = csv.column(state), meas = csv.column("meas_" + state);
    REQUIRE(truth >= 0);
    REQUIRE(meas >= 0);
    double sum = 0, sum2 = 0;
    const double n = static_cast<double>(csv.rows.size());
    for (const auto& row : csv.rows) {
      const double e = row[meas] - row[truth];
      sum += e;
      sum2 += e * e;
    }
    const double mean = sum / n, std = std::sqrt((sum2 - n * mean * mean) / (n - 1));
    INFO(state << ": sample std " << std << ", declared " << declared);
    CHECK(std::abs(std - declared) <= 0.05 * declared);
  }
  CHECK(csv.column("est_theta") == -1);  // every state measured: no filter (estimator auto)
  const auto summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  CHECK(summary["sampled_loop"]["estimator"] == "none");
  CHECK(summary["sampled_loop"]["measurements"] == 1501);
  CHECK(summary["sampled_loop"]["measured_states"] == nlohmann::json({"omega", "theta"}));
}

TEST_CASE("e2e: the same seed gives byte-identical results, another seed different ones",
          "[e2e][sampled_loop]") {
  const fs::path clean = WriteScenario(
      "seed", PendulumLqr("measurement: {states: [theta], noise_std: 0.05, rate: 20}\n"
                          "estimator: {process_std: [0.001, 0.01], P0_std: 0.1}\n",
                          0.01, 2.0));
  const fs::path a = FreshDir("seed_a"), b = FreshDir("seed_b"), c = FreshDir("seed_c");
  REQUIRE(RunBinary("run " + clean.string() + " -o " + a.string()) == 0);
  REQUIRE(RunBinary("run " + clean.string() + " -o " + b.string()) == 0);
  REQUIRE(RunBinary("run " + clean.string() + " -o " + c.string() + " --set simulation.seed=4") ==
          0);
  const std::string ta = ReadText(a / "trajectory.csv");
  CHECK(ta.find("meas_theta") != std::string::npos);
  CHECK(ta.find("est_omega") != std::string::npos);
  CHECK(ta == ReadText(b / "trajectory.csv"));
  CHECK(ta != ReadText(c / "trajectory.csv"));
  // Measurements every 5th sample (20 Hz at dt = 0.01): nan on the others.
  const Csv csv = ReadCsv(a / "trajectory.csv");
  const int meas = csv.column("meas_theta");
  for (size_t r = 0; r < csv.rows.size(); ++r) CHECK(std::isnan(csv.rows[r][meas]) == (r % 5 != 0));
}

TEST_CASE("e2e: the EKF with every state measured exactly reproduces the true state to 1e-9",
          "[e2e][sampled_loop][ekf]") {
  // Tested: H = I and R = 0 make the gain K = I, so every update returns
  // the measurement, which is the true state — even from a wrong initial
  // estimate (x0 here is not the plant's) and with the model's RK4
  // prediction in between. est_<state> must equal <state> at every sample.
  const fs::path scenario = WriteScenario(
      "exact",
      PendulumLqr("estimator: {type: ekf, process_std: 0.01, P0_std: 0.1, x0: [0.2, -1]}\n", 0.05,
                  5.0));
  const fs::path out = FreshDir("exact");
  REQUIRE(RunBinary("run " + scenario.string() + " -o " + out.string()) == 0);
  const Csv csv = ReadCsv(out / "trajectory.csv");
  REQUIRE(csv.rows.size() == 101);
  CHECK(csv.column("meas_theta") == -1);  // no measurement section: no meas_ columns
  for (const char* state : {"theta", "omega"}) {
    const int truth = csv.column(state), est = csv.column(std::string("est_") + state);
    REQUIRE(est >= 0);
    double worst = 0;
    for (const auto& row : csv.rows) worst = std::max(worst, std::abs(row[est] - row[truth]));
    INFO(state);
    CHECK(worst <= 1e-9);
  }
  const auto summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  CHECK(summary["sampled_loop"]["estimator"] == "ekf");
  CHECK(summary["sampled_loop"]["estimate_error_rms"]["theta"].get<double>() <= 1e-9);
}

TEST_CASE("e2e: an exact full measurement leaves the closed loop byte-identical",
          "[e2e][sampled_loop]") {
  // The loop wrapper with nothing to do (every state, no noise, no delay)
  // passes the state and the control through unchanged.
  const std::string scenario = (kSource / "scenarios/pendulum_nmpc_dt.yaml").string();
  const fs::path a = FreshDir("plain"), b = FreshDir("wrapped");
  REQUIRE(RunBinary("run " + scenario + " -o " + a.string()) == 0);
  REQUIRE(RunBinary("run " + scenario + " -o " + b.string() + " --set measurement.noise_std=0") ==
          0);
  const Csv plain = ReadCsv(a / "trajectory.csv"), wrapped = ReadCsv(b / "trajectory.csv");
  REQUIRE(plain.rows.size() == wrapped.rows.size());
  REQUIRE(wrapped.header.size() == plain.header.size() + 2);  // + meas_theta, meas_omega
  for (size_t r = 0; r < plain.rows.size(); ++r)
    for (size_t c = 0; c < plain.header.size(); ++c) CHECK(plain.rows[r][c] == wrapped.rows[r][c]);
  CHECK(ReadText(a / "trajectory.csv").find("meas_") == std::string::npos);
}

TEST_CASE("e2e: the rate limit is counted in summary.json", "[e2e][sampled_loop][rate]") {
  // The LQR's first control is applied at once; after it the law asks for
  // changes of up to about 6 N m/s, more than the 2 N m/s allowed.
  const fs::path scenario = WriteScenario("rate", PendulumLqr("", 0.01, 3.0, ", u_rate_max: 2"));
  const fs::path out = FreshDir("rate");
  REQUIRE(RunBinary("run " + scenario.string() + " -o " + out.string()) == 0);
  const auto summary = nlohmann::json::parse(ReadText(out / "summary.json"));
  const auto& limit = summary["sampled_loop"]["rate_limit"];
  CHECK(limit["samples"] == 301);
  CHECK(limit["u_rate_max"]["tau"] == 2.0);
  CHECK(limit["limited_samples"].get<int>() > 10);
  CHECK(limit["limited_per_control"]["tau"] == limit["limited_samples"]);
  const Csv csv = ReadCsv(out / "trajectory.csv");
  const int tau = csv.column("tau");
  int at_limit = 0;
  for (size_t r = 1; r < csv.rows.size(); ++r) {
    const double step = std::abs(csv.rows[r][tau] - csv.rows[r - 1][tau]);
    CHECK(step <= 2 * 0.01 * (1 + 1e-9));
    at_limit += step >= 2 * 0.01 * (1 - 1e-9);
  }
  CHECK(at_limit == limit["limited_samples"].get<int>());
}

TEST_CASE("e2e study: the quadcopter measuring only x, y, z, psi through noise tracks with the EKF",
          "[e2e][sampled_loop][ekf][nmpc]") {
  const fs::path ideal = FreshDir("ekf_ideal"), out = FreshDir("ekf_study");
  REQUIRE(RunBinary("run " + (kSource / "scenarios/quad_lemniscate_hs.yaml").string() + " -o " +
                    ideal.string()) == 0);
  REQUIRE(RunBinary("run " + (kSource / "scenarios/quad_lemniscate_ekf.yaml").string() + " -o " +
                    out.string()) == 0);
  const auto s = nlohmann::json::parse(ReadText(out / "summary.json"));
  const auto s_ideal = nlohmann::json::parse(ReadText(ideal / "summary.json"));
  CHECK(s["status"] == "ok");
  CHECK(s["solves"]["count"] == 26);
  CHECK(s["solves"]["failures"] == 0);
  CHECK(s["sampled_loop"]["estimator"] == "ekf");
  CHECK(s["sampled_loop"]["measured_states"] == nlohmann::json({"x", "y", "z", "psi"}));
  // The stated bound: position RMSE within 0.1 m (the ideal loop: about 0.03 m).
  const double rmse = s["tracking_rmse"]["position"].get<double>();
  const double ideal_rmse = s_ideal["tracking_rmse"]["position"].get<double>();
  INFO("position RMSE with the EKF " << rmse << " m, ideal " << ideal_rmse << " m");
  CHECK(rmse <= 0.1);
  CHECK(rmse > ideal_rmse);  // the noise costs something
  // The estimate of what is not measured: velocities within 0.1 m/s RMS.
  for (const char* v : {"dx", "dy", "dz"})
    CHECK(s["sampled_loop"]["estimate_error_rms"][v].get<double>() <= 0.1);
  const Csv csv = ReadCsv(out / "trajectory.csv");
  for (const char* c : {"meas_x", "meas_psi", "est_x", "est_dtheta"}) CHECK(csv.column(c) >= 0);
  CHECK(csv.column("meas_dx") == -1);
}

TEST_CASE("e2e study: one sample of delay costs tracking accuracy when the model is wrong",
          "[e2e][sampled_loop][delay][nmpc]") {
  // quad_lemniscate_delay: the controller's mass is 10 % high, so its
  // one-sample prediction (where the delayed control starts from) is off.
  const std::string scenario = (kSource / "scenarios/quad_lemniscate_delay.yaml").string();
  const fs::path d0 = FreshDir("delay0"), d1 = FreshDir("delay1");
  REQUIRE(RunBinary("run " + scenario + " -o " + d0.string() + " --set controller.delay=0") == 0);
  REQUIRE(RunBinary("run " + scenario + " -o " + d1.string()) == 0);
  const auto s0 = nlohmann::json::parse(ReadText(d0 / "summary.json"));
  const auto s1 = nlohmann::json::parse(ReadText(d1 / "summary.json"));
  CHECK(s1["sampled_loop"]["delay_samples"] == 1);
  CHECK(s0.count("sampled_loop") == 0);  // delay 0 and nothing else: the ideal loop's code path
  for (const auto* s : {&s0, &s1}) {
    CHECK((*s)["status"] == "ok");
    CHECK((*s)["solves"]["count"] == 26);
    CHECK((*s)["solves"]["failures"] == 0);
  }
  const double rmse0 = s0["tracking_rmse"]["position"].get<double>();
  const double rmse1 = s1["tracking_rmse"]["position"].get<double>();
  INFO("position RMSE: delay 0 " << rmse0 << " m, delay 1 " << rmse1 << " m");
  CHECK(rmse1 > 1.2 * rmse0);
  CHECK(rmse1 < 0.5);  // still tracking: the loop stays stable
}

TEST_CASE("e2e: with an exact model the delayed loop's prediction makes it the ideal loop",
          "[e2e][sampled_loop][delay][nmpc]") {
  // The model is the plant (m = 2): the control applied at t_k+1 was
  // computed from the predicted state, which is the true one to the RK4
  // and integrator errors, so the trajectories agree to 1e-6.
  const std::string scenario = (kSource / "scenarios/quad_lemniscate_delay.yaml").string();
  const fs::path d0 = FreshDir("exact_delay0"), d1 = FreshDir("exact_delay1");
  REQUIRE(RunBinary("run " + scenario + " -o " + d0.string() +
                    " --set controller.delay=0 --set controller.model.params.m=2") == 0);
  REQUIRE(RunBinary("run " + scenario + " -o " + d1.string() +
                    " --set controller.model.params.m=2") == 0);
  const Csv a = ReadCsv(d0 / "trajectory.csv"), b = ReadCsv(d1 / "trajectory.csv");
  REQUIRE(a.rows.size() == b.rows.size());
  double worst = 0;
  for (size_t r = 0; r < a.rows.size(); ++r)
    for (int c = 1; c <= 12; ++c) worst = std::max(worst, std::abs(a.rows[r][c] - b.rows[r][c]));
  CHECK(worst <= 1e-6);
  CHECK(worst > 0);  // the delayed loop did run differently
}

TEST_CASE("e2e: between samples meas_ is nan and est_ holds the latest sample's estimate",
          "[e2e][sampled_loop][ekf]") {
  const fs::path scenario =
      WriteScenario("grid", PendulumLqr("measurement: {states: [theta], noise_std: 0.01}\n"
                                        "estimator: {process_std: [0.001, 0.01], P0_std: 0.1}\n"
                                        "output: {dt: 0.025}\n",
                                        0.1, 1.0));
  const fs::path out = FreshDir("grid");
  REQUIRE(RunBinary("run " + scenario.string() + " -o " + out.string()) == 0);
  const Csv csv = ReadCsv(out / "trajectory.csv");
  REQUIRE(csv.rows.size() == 41);
  const int meas = csv.column("meas_theta"), est = csv.column("est_omega");
  REQUIRE(meas >= 0);
  REQUIRE(est >= 0);
  CHECK(csv.column("meas_omega") == -1);
  for (size_t r = 0; r < csv.rows.size(); ++r) {
    INFO("row " << r);
    const bool sample = r % 4 == 0;
    CHECK(std::isnan(csv.rows[r][meas]) == !sample);
    CHECK(csv.rows[r][est] == csv.rows[r - r % 4][est]);
  }
}
