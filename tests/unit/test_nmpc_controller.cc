// NmpcController::Compute on the pendulum with a constant (zero) reference:
// closed loop by a fine RK4 plant, warm starts, recorded failures.
#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "nmpc_sim/controllers/nmpc_controller.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/ocp/rk4_step.h"

using nmpc::MakePlant;
using nmpc::NmpcController;
using nmpc::NmpcControllerOptions;
using nmpc::OptimalControlProblem;

namespace {

class FixedReference final : public nmpc::Reference {
 public:
  FixedReference(Eigen::VectorXd x, Eigen::VectorXd u, bool has_state, bool has_control)
      : x_(std::move(x)), u_(std::move(u)), has_state_(has_state), has_control_(has_control) {}
  int num_states() const override { return static_cast<int>(x_.size()); }
  int num_controls() const override { return static_cast<int>(u_.size()); }
  bool has_state() const override { return has_state_; }
  bool has_control() const override { return has_control_; }
  void State(double, Eigen::VectorXd* x) const override { *x = x_; }
  void Control(double, Eigen::VectorXd* u) const override { *u = u_; }

 private:
  Eigen::VectorXd x_, u_;
  bool has_state_, has_control_;
};

OptimalControlProblem PendulumProblem(const nmpc::Plant& plant) {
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

// The same problem as `method` can state it: direct shooting has no state
// variables and so no state bounds (its constructor rejects finite ones).
OptimalControlProblem PendulumProblemFor(const nmpc::Plant& plant, const std::string& method) {
  OptimalControlProblem p = PendulumProblem(plant);
  if (method == "direct_shooting") {
    p.x_lower.setConstant(-std::numeric_limits<double>::infinity());
    p.x_upper.setConstant(std::numeric_limits<double>::infinity());
  }
  return p;
}

std::shared_ptr<const nmpc::Reference> ZeroReference() {
  return std::make_shared<FixedReference>(Eigen::Vector2d::Zero(), Eigen::VectorXd::Zero(1), true,
                                          true);
}

struct LoopResult {
  int total_iterations = 0;
  Eigen::VectorXd final_state;
};

// Closed loop over `samples` samples with an accurate ZOH plant.
LoopResult RunLoop(NmpcController* controller, const nmpc::Plant& plant, int samples) {
  nmpc::Rk4Step truth(plant, controller->sample_period(), 40);
  const auto ws = plant.MakeWorkspace();
  Eigen::VectorXd x = Eigen::Vector2d(1, 0), u, next;
  LoopResult r;
  for (int i = 0; i < samples; ++i) {
    const double t = i * controller->sample_period();
    controller->Compute(t, x, &u);
    truth.Evaluate(*ws, x, u, t, &next);
    x = next;
  }
  for (const nmpc::SolveRecord& s : *controller->solve_records()) {
    CHECK(s.success);
    CHECK_FALSE(s.fallback_used);
    r.total_iterations += s.iterations;
  }
  r.final_state = x;
  return r;
}

}  // namespace

TEST_CASE("NMPC stabilizes the pendulum with every transcription", "[nmpc]") {
  auto plant = MakePlant("pendulum");
  for (const std::string method : {"direct_transcription", "direct_shooting", "hermite_simpson"}) {
    INFO(method);
    NmpcControllerOptions options;
    options.method = method;
    options.record_plans = true;
    NmpcController controller(PendulumProblemFor(*plant, method), ZeroReference(), options);
    CHECK(controller.type_name() == "nmpc");
    CHECK(controller.sample_period() == 0.1);
    const LoopResult r = RunLoop(&controller, *plant, 80);
    // Hermite-Simpson with the reference's linear control hold mis-models the
    // zero-order-hold plant and converges more slowly (see the next test).
    CHECK(r.final_state.norm() < (method == "hermite_simpson" ? 0.1 : 1e-2));
    REQUIRE(controller.plan_records() != nullptr);
    REQUIRE(controller.plan_records()->size() == 80);
    const nmpc::PlanRecord& plan = controller.plan_records()->front();
    CHECK(plan.times.size() == 6);
    CHECK(plan.states.rows() == 6);
    CHECK(plan.states(0, 0) == Approx(1.0));
    CHECK(plan.controls.rows() == 6);
    CHECK(std::isnan(plan.controls(5, 0)) == (method != "hermite_simpson"));
    // Reset forgets everything: the same run again gives the same records.
    const std::vector<nmpc::SolveRecord> first = *controller.solve_records();
    controller.Reset();
    CHECK(controller.solve_records()->empty());
    RunLoop(&controller, *plant, 80);
    CHECK(controller.solve_records()->at(3).iterations == first.at(3).iterations);
  }
}

TEST_CASE("zero-order-hold Hermite-Simpson matches a ZOH plant better", "[nmpc]") {
  auto plant = MakePlant("pendulum");
  NmpcControllerOptions options;
  options.method = "hermite_simpson";
  OptimalControlProblem p = PendulumProblem(*plant);
  NmpcController linear(p, ZeroReference(), options);
  p.control_hold = OptimalControlProblem::ControlHold::kZeroOrder;
  NmpcController zoh(p, ZeroReference(), options);
  const LoopResult rl = RunLoop(&linear, *plant, 80);
  const LoopResult rz = RunLoop(&zoh, *plant, 80);
  INFO("final |x| after 8 s: linear hold " << rl.final_state.norm() << ", zero-order hold "
                                           << rz.final_state.norm());
  CHECK(rz.final_state.norm() < 1e-2);
  CHECK(rz.final_state.norm() < rl.final_state.norm());
}

TEST_CASE("NMPC warm start reduces Ipopt iterations", "[nmpc]") {
  auto plant = MakePlant("pendulum");
  for (const std::string method : {"direct_transcription", "direct_shooting", "hermite_simpson"}) {
    NmpcControllerOptions options;
    options.method = method;
    options.warm_start = NmpcControllerOptions::WarmStart::kNone;
    NmpcController cold(PendulumProblemFor(*plant, method), ZeroReference(), options);
    options.warm_start = NmpcControllerOptions::WarmStart::kShift;
    NmpcController warm(PendulumProblemFor(*plant, method), ZeroReference(), options);
    const LoopResult rc = RunLoop(&cold, *plant, 20);
    const LoopResult rw = RunLoop(&warm, *plant, 20);
    const auto& c = *cold.solve_records();
    const auto& w = *warm.solve_records();
    INFO(method << ": total iterations over 20 samples, zeros " << rc.total_iterations << ", shift "
                << rw.total_iterations << "; first solve zeros " << c[0].iterations
                << ", x0/u_ref guess " << w[0].iterations);
    CHECK(rw.total_iterations < rc.total_iterations);
    // Same closed loop (both converge to tol 1e-7).
    CHECK((rw.final_state - rc.final_state).norm() < 1e-5);
  }
}

TEST_CASE("NMPC records a failed solve and applies the fallback", "[nmpc]") {
  auto plant = MakePlant("pendulum");
  SECTION("no plan yet: u_ref(t) clamped into the bounds") {
    NmpcControllerOptions options;
    options.ipopt.max_iter = 1;
    auto ref = std::make_shared<FixedReference>(Eigen::Vector2d::Zero(),
                                                Eigen::VectorXd::Constant(1, 25.0), true, true);
    NmpcController controller(PendulumProblem(*plant), ref, options);
    Eigen::VectorXd u;
    REQUIRE_NOTHROW(controller.Compute(0.0, Eigen::Vector2d(1, 0), &u));
    REQUIRE(controller.solve_records()->size() == 1);
    const nmpc::SolveRecord& s = controller.solve_records()->back();
    CHECK(s.status == "Maximum_Iterations_Exceeded");
    CHECK_FALSE(s.success);
    CHECK(s.fallback_used);
    CHECK(s.iterations == 1);
    CHECK(u(0) == 10.0);  // u_ref = 25 clamped to u_upper
    REQUIRE_NOTHROW(controller.Compute(0.1, Eigen::Vector2d(0.9, 0), &u));
    CHECK(controller.solve_records()->size() == 2);
  }
  SECTION("with a plan: its next control") {
    NmpcControllerOptions options;
    options.record_plans = true;
    NmpcController controller(PendulumProblem(*plant), ZeroReference(), options);
    Eigen::VectorXd u;
    controller.Compute(0.0, Eigen::Vector2d(1, 0), &u);
    REQUIRE(controller.solve_records()->back().success);
    const Eigen::MatrixXd plan_controls = controller.plan_records()->front().controls;
    CHECK(u(0) == plan_controls(0, 0));
    // x_0 = 3 violates the state bound |theta| <= pi/2: the NLP is infeasible.
    REQUIRE_NOTHROW(controller.Compute(0.1, Eigen::Vector2d(3.0, 0), &u));
    const nmpc::SolveRecord& s = controller.solve_records()->back();
    INFO(s.status);
    CHECK_FALSE(s.success);
    CHECK(s.fallback_used);
    CHECK(u(0) == plan_controls(1, 0));
    REQUIRE_NOTHROW(controller.Compute(0.2, Eigen::Vector2d(3.0, 0), &u));
    CHECK(controller.solve_records()->back().fallback_used);
    CHECK(u(0) == plan_controls(2, 0));
  }
  SECTION("non-finite state throws") {
    NmpcController controller(PendulumProblem(*plant), ZeroReference());
    Eigen::VectorXd u;
    CHECK_THROWS_AS(controller.Compute(0.0, Eigen::Vector2d(NAN, 0), &u), std::runtime_error);
    CHECK_THROWS_AS(controller.Compute(0.0, Eigen::Vector3d(0, 0, 0), &u), std::runtime_error);
  }
}

TEST_CASE("NMPC works without reference parts", "[nmpc]") {
  auto plant = MakePlant("pendulum");
  NmpcControllerOptions options;
  options.method = "hermite_simpson";
  auto ref = std::make_shared<FixedReference>(Eigen::Vector2d(0.2, 0), Eigen::VectorXd::Zero(1),
                                              true, false);
  NmpcController controller(PendulumProblem(*plant), ref, options);
  Eigen::VectorXd u;
  controller.Compute(0.0, Eigen::Vector2d(0.2, 0), &u);
  CHECK(controller.solve_records()->back().success);
  NmpcController no_ref(PendulumProblem(*plant), nullptr, options);
  no_ref.Compute(0.0, Eigen::Vector2d(0.2, 0), &u);
  CHECK(no_ref.solve_records()->back().success);
  auto bad = std::make_shared<FixedReference>(Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(1),
                                              true, true);
  CHECK_THROWS_AS(NmpcController(PendulumProblem(*plant), bad, options), std::invalid_argument);
}

TEST_CASE("NMPC after a failed solve starts the next from the shifted plan, not cold",
          "[nmpc][on_failure]") {
  auto plant = MakePlant("pendulum");
  NmpcControllerOptions options;
  options.record_plans = true;
  NmpcController controller(PendulumProblem(*plant), ZeroReference(), options);
  // Extract is not const (direct shooting simulates into work buffers).
  auto& tr = const_cast<nmpc::Transcription&>(controller.transcription());
  Eigen::VectorXd u;
  controller.Compute(0.0, Eigen::Vector2d(1, 0), &u);
  REQUIRE(controller.solve_records()->back().success);
  const Eigen::MatrixXd plan_states = controller.plan_records()->front().states;
  // x_0 = 3 violates |theta| <= pi/2: infeasible, the fallback is applied.
  controller.Compute(0.1, Eigen::Vector2d(3.0, 0), &u);
  REQUIRE(controller.solve_records()->back().fallback_used);
  CHECK(controller.solve_records()->back().start == "plan");
  controller.Compute(0.2, Eigen::Vector2d(0.8, 0), &u);
  // An infeasible problem's iterate is not a start: the plan is.
  CHECK(controller.solve_records()->back().start == "plan");
  Eigen::MatrixXd X, U;
  tr.Extract(controller.last_initial_guess(), &X, &U);
  // The plan of t = 0 advanced two samples: its knots 3..N-1 are the guess's
  // knots 1..N-3 (knot 0 is the measured state, the last from the reference).
  const int N = tr.horizon();
  CHECK(X(0, 0) == 0.8);
  for (int k = 1; k + 2 < N; ++k) {
    INFO("knot " << k);
    CHECK((X.row(k) - plan_states.row(k + 2)).norm() == 0.0);
  }
  CHECK(X.block(1, 0, N - 2, 2).norm() > 0.1);  // not zeros
}

TEST_CASE("NMPC on_failure use_iterate applies a feasible iterate and warm-starts from it",
          "[nmpc][on_failure]") {
  auto plant = MakePlant("pendulum");
  // Direct shooting has no constraint rows; with max_iter 1 every solve
  // stops at Maximum_Iterations_Exceeded with an iterate inside the bounds.
  OptimalControlProblem p = PendulumProblem(*plant);
  p.x_lower.resize(0);
  p.x_upper.resize(0);
  for (const bool use_iterate : {false, true}) {
    INFO("use_iterate " << use_iterate);
    NmpcControllerOptions options;
    options.method = "direct_shooting";
    options.record_plans = true;
    options.ipopt.max_iter = 1;
    if (use_iterate) options.on_failure = NmpcControllerOptions::OnFailure::kUseIterate;
    NmpcController controller(p, ZeroReference(), options);
    // Extract is not const (direct shooting simulates into work buffers).
    auto& tr = const_cast<nmpc::Transcription&>(controller.transcription());
    Eigen::VectorXd u0, u1;
    controller.Compute(0.0, Eigen::Vector2d(1, 0), &u0);
    const nmpc::SolveRecord first = controller.solve_records()->back();
    CHECK(first.status == "Maximum_Iterations_Exceeded");
    CHECK_FALSE(first.success);
    CHECK(first.used_iterate == use_iterate);
    CHECK(first.fallback_used == !use_iterate);
    const Eigen::MatrixXd plan_controls = controller.plan_records()->back().controls;
    if (use_iterate) {
      CHECK(u0(0) == plan_controls(0, 0));  // the iterate's first control
      CHECK(u0(0) != 0.0);
    } else {
      CHECK(u0(0) == 0.0);  // no plan: u_ref
    }
    controller.Compute(0.1, Eigen::Vector2d(0.95, 0), &u1);
    if (use_iterate) {
      // Warm start from the iterate shifted one sample.
      Eigen::MatrixXd X, U;
      tr.Extract(controller.last_initial_guess(), &X, &U);
      for (int k = 0; k + 2 < U.rows(); ++k) CHECK(U(k, 0) == plan_controls(k + 1, 0));
    }
  }
}

TEST_CASE("NMPC on_failure use_iterate falls back when the iterate is infeasible",
          "[nmpc][on_failure]") {
  auto plant = MakePlant("pendulum");
  // max_iter 0: the iterate is the starting point (x repeated, defects of a
  // moving pendulum), not feasible to 1e-6; a tolerance of 1e9 accepts it.
  for (const double tolerance : {1e-6, 1e9}) {
    INFO("tolerance " << tolerance);
    NmpcControllerOptions options;
    options.ipopt.max_iter = 0;
    options.on_failure = NmpcControllerOptions::OnFailure::kUseIterate;
    options.iterate_tolerance = tolerance;
    NmpcController controller(PendulumProblem(*plant), ZeroReference(), options);
    Eigen::VectorXd u;
    controller.Compute(0.0, Eigen::Vector2d(1, 0), &u);
    const nmpc::SolveRecord s = controller.solve_records()->back();
    INFO(s.status << " violation " << s.constraint_violation);
    CHECK_FALSE(s.success);
    CHECK(s.constraint_violation > 1e-3);
    CHECK(s.used_iterate == (tolerance > 1));
    CHECK(s.fallback_used == (tolerance < 1));
  }
  NmpcControllerOptions bad;
  bad.iterate_tolerance = 0.0;
  std::string error;
  CHECK_FALSE(bad.IsValid(&error));
  CHECK_THAT(error, Catch::Contains("iterate_tolerance"));
}

TEST_CASE("NMPC after a solve stopped by a limit starts the next from its iterate",
          "[nmpc][on_failure]") {
  // max_iter 1, on_failure fallback: the first solve starts cold, stops at
  // the limit with an infeasible iterate (not applied); the second starts
  // from that iterate shifted one sample, with its multipliers.
  auto plant = MakePlant("pendulum");
  NmpcControllerOptions options;
  options.record_plans = true;
  options.ipopt.max_iter = 1;
  NmpcController controller(PendulumProblem(*plant), ZeroReference(), options);
  auto& tr = const_cast<nmpc::Transcription&>(controller.transcription());
  Eigen::VectorXd u;
  controller.Compute(0.0, Eigen::Vector2d(1, 0), &u);
  const nmpc::SolveRecord first = controller.solve_records()->back();
  REQUIRE(first.status == "Maximum_Iterations_Exceeded");
  CHECK(first.fallback_used);
  CHECK(first.start == "cold");
  Eigen::MatrixXd cold_X, cold_U;
  tr.Extract(controller.last_initial_guess(), &cold_X, &cold_U);
  // plans.csv records the iterate the solve ended with.
  const Eigen::MatrixXd iterate_states = controller.plan_records()->back().states;
  controller.Compute(0.1, Eigen::Vector2d(0.9, 0), &u);
  const nmpc::SolveRecord second = controller.solve_records()->back();
  CHECK(second.start == "iterate");
  CHECK(controller.last_summary().warm_started);
  Eigen::MatrixXd X, U;
  tr.Extract(controller.last_initial_guess(), &X, &U);
  const int N = tr.horizon();
  CHECK(X(0, 0) == 0.9);
  for (int k = 1; k + 1 < N; ++k) {
    INFO("knot " << k);
    CHECK((X.row(k) - iterate_states.row(k + 1)).norm() == 0.0);
  }
  // ... which is not the cold guess (x repeated).
  CHECK((X.block(1, 0, N - 2, 2) - cold_X.block(1, 0, N - 2, 2)).norm() > 1e-3);
  // warm_start: none starts every solve from zeros, and says so.
  options.warm_start = NmpcControllerOptions::WarmStart::kNone;
  NmpcController zeros(PendulumProblem(*plant), ZeroReference(), options);
  zeros.Compute(0.0, Eigen::Vector2d(1, 0), &u);
  zeros.Compute(0.1, Eigen::Vector2d(0.9, 0), &u);
  CHECK(zeros.solve_records()->back().start == "zeros");
}
