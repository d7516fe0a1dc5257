#include "nmpc_sim/runner/controllers/nmpc_entry.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "nmpc_sim/controllers/nmpc_controller.h"
#include "nmpc_sim/ocp/interval_workers.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/runner/solver_options.h"
#include "nmpc_sim/scenario/scenario_serialize.h"
#include "nmpc_sim/scenario/scenario_validate.h"

namespace nmpc {
namespace {

void SerializeNmpc(SpecArchive* a, NmpcSpec* s) {
  NmpcSpec& n = *s;
  a->Choice("method", &n.method, TranscriptionMethodNames(), "transcription", true);
  a->Field("N", &n.N, "horizon intervals");
  a->Field("dt", &n.dt, "horizon step and sample period [s]");
  IfSupported(
      a, n.method, &TranscriptionCapabilities::rk4_substeps, "nh", "has no RK4 substeps", [&] {
        a->Field("nh", &n.nh, "RK4 substeps per interval (direct_transcription, direct_shooting)");
      });
  SerializeBoundsAndWeights(a, &n.Q, &n.QN, &n.R, &n.x_lower, &n.x_upper, &n.u_lower, &n.u_upper);
  SerializeRateAndPathConstraints(a, &n.R_du, &n.constraints, &n.x_bounds_soft, true);
  IfSupported(a, n.method, &TranscriptionCapabilities::terminal_state_constraint,
              "terminal_state_constraint", "has no terminal state constraint", [&] {
                a->Field("terminal_state_constraint", &n.terminal_state_constraint,
                         "impose x_N = x_ref,N (hermite_simpson, direct_transcription)");
              });
  IfSupported(a, n.method, &TranscriptionCapabilities::terminal_control_constraint,
              "terminal_control_constraint", "has no control at the last knot", [&] {
                a->Field("terminal_control_constraint", &n.terminal_control_constraint,
                         "impose u_N = u_ref,N (hermite_simpson)");
              });
  a->Section("cost", "cost convention", [&] {
    a->Field("dt_weighted", &n.dt_weighted,
             "false: the reference's plain sum; true: quadrature weighted by dt");
  });
  IfSupported(a, n.method, &TranscriptionCapabilities::control_hold_option, "control_hold",
              "holds each control over its interval (control_hold is hermite_simpson's)", [&] {
                a->Choice("control_hold", &n.control_hold, {"linear", "zero_order"},
                          "hermite_simpson control between knots");
              });
  IfSupported(a, n.method, &TranscriptionCapabilities::initial_state_option, "initial_state",
              "has no initial_state option (direct_transcription's)", [&] {
                a->Choice("initial_state", &n.initial_state, {"constraint", "bounds"},
                          "direct_transcription: x_0 = measured state by equality rows or by "
                          "bounds");
              });
  a->Choice("warm_start", &n.warm_start, {"shift", "none"},
            "shift: previous solution shifted one sample; none: cold start from zeros");
  IfSupported(a, n.method, &TranscriptionCapabilities::threads, "threads",
              "evaluates on one thread (threads is direct_transcription's and "
              "direct_shooting's)",
              [&] {
                a->Field("threads", &n.threads,
                         "threads sharing the intervals' derivative work (direct_transcription, "
                         "direct_shooting); results are identical for any count");
              });
  a->Field("max_solve_time", &n.max_solve_time,
           "wall-clock limit of each solve, checked once per Ipopt (or SQP) iteration "
           "(status Maximum_WallTime_Exceeded); 0 = none [s]");
  a->Choice("on_failure", &n.on_failure, {"fallback", "use_iterate"},
            "after a failed solve: fallback applies the previous plan's next control; "
            "use_iterate applies the solver's last iterate if it is primal feasible to "
            "iterate_tolerance, else falls back (either way the solve counts as "
            "failed)");
  a->Field("iterate_tolerance", &n.iterate_tolerance,
           "use_iterate: largest violation of a constraint row or variable bound "
           "(absolute, unscaled) of an applied iterate");
  a->Choice("solver", &n.solver, {"ipopt", "sqp"},
            "NLP solver: ipopt (every method) or sqp (direct_transcription, "
            "hermite_simpson: SQP on the stagewise interior-point QP with a Riccati "
            "recursion)");
  // An unreadable solver (empty) reads both sections.
  if (a->documenting() || n.solver != "ipopt")
    a->Section("sqp", "SQP options (solver: sqp)", [&] { SerializeSqp(a, &n.sqp); });
  else a->NotApplicable("sqp", "solver ipopt has no sqp options (set solver: sqp)");
  if (a->documenting() || n.solver != "sqp")
    a->Section("ipopt", "Ipopt options", [&] { SerializeIpopt(a, &n.ipopt); });
  else a->NotApplicable("ipopt", "solver sqp does not run Ipopt");
}

// Samples, plans.csv rows and the closed loop's NLP variables within the
// limits (ScenarioLimits); a table reference reaching the last horizon.
void CheckNmpcCost(const NmpcSpec& n, ControllerChecks* c) {
  const Scenario& s = c->scenario();
  c->HorizonCost("controller", n.method, n.N, n.nh);
  if (!(n.dt > 0)) return;
  const double samples = c->CheckSamples("controller.dt", n.dt);
  if (samples > ScenarioLimits::kMaxRows || n.N <= 0 || n.N > ScenarioLimits::kMaxHorizon) return;
  if (s.output.plans && samples * (n.N + 1) > ScenarioLimits::kMaxPlanRows)
    c->Error("output.plans",
             fmt::format("plans.csv would have {:.3g} rows (samples x (N + 1) = {:.3g} x {}), "
                         "more than the limit of {:.0g}",
                         samples * (n.N + 1), samples, n.N + 1, ScenarioLimits::kMaxPlanRows));
  const double work = samples * c->NlpVariables(n.method, n.N);
  if (work > ScenarioLimits::kMaxClosedLoopVariables)
    c->Error("controller.dt",
             fmt::format("{:.3g} solves of {:.3g} variables each ({:.3g} in all) exceed the "
                         "closed-loop limit of {:.0g} (shorten t_end, lengthen dt or N)",
                         samples, c->NlpVariables(n.method, n.N), work,
                         ScenarioLimits::kMaxClosedLoopVariables));
}

void CheckNmpc(const NmpcSpec& n, ControllerChecks* c) {
  const int nx = c->nx(), nu = c->nu();
  c->PositiveInt("controller.N", n.N, ScenarioLimits::kMaxHorizon);
  c->Positive("controller.dt", n.dt);
  c->PositiveInt("controller.nh", n.nh, ScenarioLimits::kMaxSubsteps);
  c->Weight("controller.Q", n.Q, nx, false, false);
  c->Weight("controller.QN", n.QN, nx, false, false);
  c->Weight("controller.R", n.R, nu, true, false);
  c->Bounds("controller.x_lower", n.x_lower, "controller.x_upper", n.x_upper, nx, "state");
  c->Bounds("controller.u_lower", n.u_lower, "controller.u_upper", n.u_upper, nu, "control");
  if (!n.x_bounds_soft) c->StateBoundsSupported("controller", n.method, n.x_lower, n.x_upper);
  c->Weight("controller.R_du", n.R_du, nu, false, false);
  c->PathConstraints("controller", n.method, n.constraints, n.x_bounds_soft, n.x_lower, n.x_upper);
  c->PositiveInt("controller.threads", n.threads, IntervalWorkers::kMaxThreads);
  if (!(n.max_solve_time >= 0) || !std::isfinite(n.max_solve_time))
    c->Error("controller.max_solve_time",
             fmt::format("expected a finite number >= 0 (0 = none), found {}", n.max_solve_time));
  if (!(n.iterate_tolerance > 0) || !std::isfinite(n.iterate_tolerance))
    c->Error("controller.iterate_tolerance",
             fmt::format("expected a finite number > 0, found {}", n.iterate_tolerance));
  if (n.solver == "sqp") {
    const TranscriptionCapabilities* caps = CapabilitiesOf(n.method);
    if (caps && !caps->sqp)
      c->Error("controller.solver",
               fmt::format("solver sqp supports method {} only, found method {}; use solver: ipopt",
                           MethodsWith(&TranscriptionCapabilities::sqp), n.method));
    if (!n.constraints.empty())
      c->Error("controller.constraints",
               "path constraints are not supported by solver sqp; use solver: ipopt");
    if (n.x_bounds_soft)
      c->Error("controller.x_bounds_soft",
               "soft state bounds are not supported by solver sqp; use solver: ipopt");
    if (n.R_du.is_set)
      c->Error("controller.R_du",
               "the control-rate weight is not supported by solver sqp; "
               "use solver: ipopt");
    c->PositiveInt("controller.sqp.max_iter", n.sqp.max_iter, 100000);
    c->PositiveInt("controller.sqp.qp_max_iter", n.sqp.qp_max_iter, 100000);
    if (!(n.sqp.tol > 0) || !std::isfinite(n.sqp.tol))
      c->Error("controller.sqp.tol",
               fmt::format("expected a finite number > 0, found {}", n.sqp.tol));
    if (!(n.sqp.qp_tol > 0) || !std::isfinite(n.sqp.qp_tol))
      c->Error("controller.sqp.qp_tol",
               fmt::format("expected a finite number > 0, found {}", n.sqp.qp_tol));
  } else {
    c->Ipopt("controller.ipopt", n.ipopt);
  }
  CheckNmpcCost(n, c);
  const double t_end = c->scenario().simulation.t_end;
  const std::optional<double> table_end = c->reference_table_end();
  if (table_end && n.dt > 0 && n.N > 0 && *table_end < t_end + n.N * n.dt - 1e-9)
    c->Error("reference.file",
             fmt::format("the table ends at t = {} but the horizon reaches t = {} "
                         "(t_end + N dt)",
                         *table_end, t_end + n.N * n.dt));
}

std::unique_ptr<Controller> MakeNmpc(const NmpcSpec& n, const ControllerBuildContext& ctx) {
  OptimalControlProblem problem = MakeOptimalControlProblem(n, ctx.model, n.dt);
  RequireParsed(ParseInitialState(n.initial_state, &problem.initial_state), "initial_state",
                n.initial_state);
  NmpcControllerOptions options;
  RequireParsed(FindTranscription(n.method) != nullptr, "method", n.method);
  options.method = n.method;
  RequireParsed(ParseWarmStart(n.warm_start, &options.warm_start), "warm_start", n.warm_start);
  options.record_plans = ctx.scenario.output.plans;
  options.sample_period = n.dt;
  options.ipopt = MakeIpoptOptions(n.ipopt);
  RequireParsed(ParseSolver(n.solver, &options.solver), "solver", n.solver);
  if (options.solver == NmpcControllerOptions::Solver::kSqp) options.sqp = MakeSqpOptions(n.sqp);
  options.ipopt.max_wall_time = n.max_solve_time;
  RequireParsed(ParseOnFailure(n.on_failure, &options.on_failure), "on_failure", n.on_failure);
  options.iterate_tolerance = n.iterate_tolerance;
  options.num_threads = n.threads;
  return std::make_unique<NmpcController>(problem, ctx.reference, options);
}

}  // namespace

ControllerRegistration NmpcControllerEntry() {
  ControllerType<NmpcSpec> t;
  t.name = NmpcController::kTypeName;
  t.description = "nonlinear MPC: a transcribed optimal control problem solved every sample";
  t.has_model = true;
  t.sample_period = [](const NmpcSpec& n) { return std::optional<double>(n.dt); };
  t.method = [](const NmpcSpec& n) { return n.method; };
  t.state_bounds = [](const NmpcSpec& n, int nx, Eigen::VectorXd* lower, Eigen::VectorXd* upper) {
    const double inf = std::numeric_limits<double>::infinity();
    *lower = n.x_lower.is_set ? n.x_lower.Resolve(nx, -inf) : Eigen::VectorXd();
    *upper = n.x_upper.is_set ? n.x_upper.Resolve(nx, inf) : Eigen::VectorXd();
  };
  t.path_constraints = [](const NmpcSpec& n) { return n.constraints; };
  t.serialize = SerializeNmpc;
  t.resolve_names = [](NmpcSpec* n, NamedVectors* v) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    v->StateWeight("controller.Q", &n->Q);
    v->StateWeight("controller.QN", &n->QN);
    v->ControlWeight("controller.R", &n->R);
    v->States("controller.x_lower", &n->x_lower, -kInf);
    v->States("controller.x_upper", &n->x_upper, kInf);
    v->Controls("controller.u_lower", &n->u_lower, -kInf);
    v->Controls("controller.u_upper", &n->u_upper, kInf);
  };
  t.validate = CheckNmpc;
  t.make = MakeNmpc;
  return t.Erase();
}

}  // namespace nmpc
