// One set of defaults: every knob that exists both as a scenario key and as a
// library option starts from the same value, so that a library user and a
// scenario user who leave it out get the same behaviour.
#include <catch2/catch.hpp>

#include "nmpc_sim/controllers/finite_horizon_lqr_controller.h"
#include "nmpc_sim/controllers/lqr_controller.h"
#include "nmpc_sim/controllers/nmpc_controller.h"
#include "nmpc_sim/ocp/optimal_control_problem.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/runner/controllers/nmpc_entry.h"
#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/scenario.h"
#include "nmpc_sim/simulation/sampled_loop.h"
#include "nmpc_sim/simulation/simulator.h"
#include "nmpc_sim/solvers/ipopt_solver.h"
#include "nmpc_sim/solvers/sqp_solver.h"

TEST_CASE("scenario defaults equal the library's defaults for every shared knob", "[defaults]") {
  const nmpc::NmpcSpec spec;
  const nmpc::OptimalControlProblem problem;
  const nmpc::NmpcControllerOptions options;
  CHECK(spec.N == problem.N);
  CHECK(spec.dt == problem.dt);
  CHECK(spec.nh == problem.nh);
  CHECK(spec.terminal_state_constraint == problem.terminal_state_constraint);
  CHECK(spec.terminal_control_constraint == problem.terminal_control_constraint);
  CHECK(spec.dt_weighted == problem.dt_weighted);
  nmpc::OptimalControlProblem::ControlHold hold;
  REQUIRE(nmpc::ParseControlHold(spec.control_hold, &hold));
  CHECK(hold == problem.control_hold);
  nmpc::OptimalControlProblem::InitialState initial;
  REQUIRE(nmpc::ParseInitialState(spec.initial_state, &initial));
  CHECK(initial == problem.initial_state);
  nmpc::NmpcControllerOptions::WarmStart warm;
  REQUIRE(nmpc::ParseWarmStart(spec.warm_start, &warm));
  CHECK(warm == options.warm_start);
  nmpc::NmpcControllerOptions::OnFailure on_failure;
  REQUIRE(nmpc::ParseOnFailure(spec.on_failure, &on_failure));
  CHECK(on_failure == options.on_failure);
  CHECK(spec.iterate_tolerance == options.iterate_tolerance);
  CHECK(spec.threads == options.num_threads);
  CHECK(spec.max_solve_time == options.ipopt.max_wall_time);

  nmpc::NmpcControllerOptions::Solver solver;
  REQUIRE(nmpc::ParseSolver(spec.solver, &solver));
  CHECK(solver == options.solver);
  const nmpc::SqpSpec sqp_spec;
  const nmpc::SqpSolver::Options sqp;
  nmpc::SqpSolver::Hessian hessian;
  REQUIRE(nmpc::ParseHessian(sqp_spec.hessian, &hessian));
  CHECK(hessian == sqp.hessian);
  CHECK(sqp_spec.max_iter == sqp.max_iter);
  CHECK(sqp_spec.tol == sqp.tol);
  CHECK(sqp_spec.rti == sqp.rti);
  CHECK(sqp_spec.qp_tol == sqp.qp_tol);
  CHECK(sqp_spec.qp_max_iter == sqp.qp_max_iter);
  CHECK(spec.max_solve_time == sqp.max_wall_time);
  CHECK(spec.threads == sqp.num_threads);

  const nmpc::IpoptSpec ipopt_spec;
  const nmpc::IpoptSolver::Options ipopt;
  CHECK(ipopt_spec.tol == ipopt.tol);
  CHECK(ipopt_spec.mu_strategy == ipopt.mu_strategy);
  CHECK(ipopt_spec.print_level == ipopt.print_level);
  CHECK(ipopt_spec.max_iter == ipopt.max_iter);
  CHECK(ipopt_spec.max_cpu_time == ipopt.max_cpu_time);
  CHECK(ipopt_spec.linear_solver == ipopt.linear_solver);

  const nmpc::SimulationSpec sim_spec;
  const nmpc::SimulatorOptions sim;
  CHECK(sim_spec.t0 == sim.t0);
  CHECK(sim_spec.rtol == sim.rtol);
  CHECK(sim_spec.atol == sim.atol);
  CHECK(sim_spec.wall_time_budget == sim.wall_time_budget_s);

  const nmpc::EstimatorSpec estimator_spec;
  const nmpc::ControllerSpec controller_spec;
  const nmpc::SampledLoopOptions loop;
  CHECK(estimator_spec.rk4_steps == loop.rk4_steps);
  CHECK(controller_spec.delay == loop.delay);

  const nmpc::FiniteHorizonLqrSpec lqr_spec;
  const nmpc::FiniteHorizonLqrOptions lqr;
  CHECK(lqr_spec.rtol == lqr.relative_tolerance);
  CHECK(lqr_spec.atol == lqr.absolute_tolerance);

  const nmpc::TrajoptSpec trajopt;
  CHECK(trajopt.nh == problem.nh);
  CHECK(trajopt.dt_weighted == problem.dt_weighted);
  REQUIRE(nmpc::ParseControlHold(trajopt.control_hold, &hold));
  CHECK(hold == problem.control_hold);
}

TEST_CASE("a default lqr spec is the library's default LQR: continuous", "[defaults]") {
  const nmpc::ControllerRegistration* lqr = nmpc::FindController(nmpc::LqrController::kTypeName);
  REQUIRE(lqr);
  const nmpc::LqrControllerOptions options;
  // The registration's sample period of the default spec (none: continuous)
  // is the options' default sample period (0: continuous).
  CHECK(lqr->sample_period(lqr->make_spec()).value_or(0.0) == options.sample_period);
}
