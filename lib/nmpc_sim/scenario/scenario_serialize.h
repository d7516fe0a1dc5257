#pragma once
// The one description of the scenario format. Each Serialize(archive, struct)
// names every key with its documentation; the reading, writing and
// documenting archives (scenario_io.cc) all walk these same functions.
//
// Archive interface:
//   a->Field(key, &value, doc, required = false)
//   a->Choice(key, &string_value, {choices}, doc, required = false)
//   a->Section(key, doc, [&] { ... nested fields ... })
//   a->OptionalSection(key, doc, &std::optional<T>, [&](T*) { ... })
//   a->List(key, doc, &std::vector<T>, [&](T*) { ... keys of one item ... })
//   a->Variants(type_value)  -> the type names whose fields to visit

#include <string>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/scenario.h"
#include "nmpc_sim/scenario/spec_archive.h"

namespace nmpc {

template <class A>
void SerializeIpopt(A* a, IpoptSpec* s) {
  a->Field("tol", &s->tol, "Ipopt convergence tolerance");
  a->Field("mu_strategy", &s->mu_strategy, "Ipopt barrier strategy (monotone | adaptive)");
  a->Field("print_level", &s->print_level, "Ipopt verbosity, 0-12");
  a->Field("max_iter", &s->max_iter, "iteration limit per solve");
  a->Field("max_cpu_time", &s->max_cpu_time,
           "limit on the process CPU time (user + system, summed over threads) of each "
           "solve, measured from the solve's start and checked once per Ipopt iteration "
           "(status Maximum_CpuTime_Exceeded); 1e6 or more = none [s]");
  a->Field("linear_solver", &s->linear_solver,
           "Ipopt linear solver; checked to load in this build (Debian's: mumps only)");
  a->Field("options", &s->options, "any other Ipopt option by name: {name: value}");
}

template <class A>
void SerializeSqp(A* a, SqpSpec* s) {
  a->Choice("hessian", &s->hessian, {"gauss_newton", "exact"},
            "gauss_newton: the cost Hessian only; exact: plus the multiplier-weighted defect "
            "Hessians (RK4 steps; Hermite-Simpson intervals), each stage (interval) block's "
            "eigenvalues floored to stay positive definite");
  a->Field("max_iter", &s->max_iter, "SQP iterations (QP solves) per solve");
  a->Field("tol", &s->tol,
           "converged when the NLP's KKT residual (absolute inf-norm: Lagrangian gradient, "
           "equalities, bounds, complementarity) is at or below this");
  a->Field("rti", &s->rti,
           "real-time iterations: one QP per sample, prepared at the shifted plan before the "
           "state is read, full step (status RTI_Step)");
  a->Field("qp_tol", &s->qp_tol, "tolerance of the stagewise interior-point QP solver");
  a->Field("qp_max_iter", &s->qp_max_iter, "interior-point iterations per QP");
}

/// Visits `key` through `field` when the method supports it (or while
/// documenting, or when the method is unknown: its error is reported
/// already and the keys are still read); otherwise the key must be absent.
template <class A, class F>
void IfSupported(A* a, const std::string& method, bool TranscriptionCapabilities::*capability,
                 const char* key, const char* why, F&& field) {
  const TranscriptionCapabilities* c = CapabilitiesOf(method);
  if (a->documenting() || c == nullptr || c->*capability) field();
  else a->NotApplicable(key, method + " " + why);
}

template <class A>
void SerializeBoundsAndWeights(A* a, MatrixSpec* Q, MatrixSpec* QN, MatrixSpec* R, VectorSpec* xl,
                               VectorSpec* xu, VectorSpec* ul, VectorSpec* uu) {
  a->Field("Q", Q,
           "stage state weight: scalar (times I), diagonal list, {state: weight} (diagonal, "
           "unnamed 0), or rows",
           true);
  a->Field("QN", QN, "terminal state weight (default: Q)");
  a->Field("R", R, "control weight: scalar, diagonal list, {control: weight}, or rows", true);
  a->Field(
      "x_lower", xl,
      "state lower bounds: scalar, per state, or {state: bound} (unnamed: none); -.inf = none");
  a->Field("x_upper", xu,
           "state upper bounds: scalar, per state, or {state: bound} (unnamed: none); .inf = none");
  a->Field("u_lower", ul,
           "control lower bounds: scalar, per control, or {control: bound} (unnamed: none)");
  a->Field("u_upper", uu,
           "control upper bounds: scalar, per control, or {control: bound} (unnamed: none)");
}

/// R_du, the path constraints and the soft state bounds (controller and
/// trajopt alike; ocp/path_constraints.h states where they are imposed).
template <class A>
void SerializeRateAndPathConstraints(A* a, MatrixSpec* R_du, std::vector<ConstraintSpec>* list,
                                     std::optional<SoftSpec>* x_bounds_soft, bool controller) {
  a->Field("R_du", R_du,
           controller ? "control-rate weight: sum_k (u_k - u_{k-1})' R_du (u_k - u_{k-1}), "
                        "u_{-1} the control applied last (none at the first sample); scalar, "
                        "diagonal list or rows"
                      : "control-rate weight: sum_{k>=1} (u_k - u_{k-1})' R_du (u_k - u_{k-1}); "
                        "scalar, diagonal list or rows");
  const auto soft = [&](SoftSpec* s) {
    a->Field("weight", &s->weight, "penalty weight (> 0) of each slack", true);
    a->Choice("penalty", &s->penalty, {"l1", "l2"},
              "l1: exact penalty weight*s, s >= 0 per bound; l2: weight*s^2, one free slack");
  };
  a->List("constraints",
          "path constraints lower <= expr <= upper at every knot: state-only ones at k = 1..N, "
          "ones reading a control at every control knot (k = 0..N-1; hermite_simpson 0..N)",
          list, [&](ConstraintSpec* c) {
            a->Field("expr", &c->expr,
                     "expression over the plant's state and control names, its params, t and pi "
                     "(the plant-equation grammar)",
                     true);
            a->Field("lower", &c->lower, "lower bound (at least one of lower, upper)");
            a->Field("upper", &c->upper, "upper bound");
            a->OptionalSection("soft", "a slack per knot instead of a hard constraint", &c->soft,
                               soft);
            a->Choice("at", &c->at, {"knots", "knots_and_midpoints"},
                      "knots_and_midpoints: also at every interval's midpoint (hermite_simpson)");
          });
  a->OptionalSection("x_bounds_soft",
                     "x_lower / x_upper as soft path constraints at k = 1..N (also with "
                     "direct_shooting, on the rolled-out states)",
                     x_bounds_soft, soft);
}

/// bounds: the u_lower / u_upper keys are read (the controller); a trajopt
/// replay takes trajopt's bounds instead.
template <class A>
void SerializeFhLqr(A* a, FiniteHorizonLqrSpec* s, bool bounds) {
  a->Field("Q", &s->Q, "state weight along the nominal", true);
  a->Field("R", &s->R, "control weight", true);
  a->Field("Qf", &s->Qf, "final state weight (default: Q)");
  a->Field("t0", &s->t0, "start of the Riccati horizon [s]");
  a->Field("tf", &s->tf, "end of the Riccati horizon [s]; 0 = the run's end");
  a->Choice("nominal_interpolation", &s->nominal_interpolation, {"cubic", "linear"},
            "state interpolation of the nominal between knots");
  a->Field("rtol", &s->rtol, "relative tolerance of the Riccati integration");
  a->Field("atol", &s->atol, "absolute tolerance of the Riccati integration");
  a->Field("N", &s->N,
           "cross weight of 2 (x - xd)' N (u - ud): one row per state, one number per "
           "control (default 0); [Q N; N' R] must be positive semidefinite");
  if (bounds) {
    a->Field("desired_file", &s->desired_file,
             "CSV: a t column, then every state and/or every control: the desired xd(t), "
             "ud(t), linear between rows (default: the nominal, i.e. the reference)");
    a->Field("weights_file", &s->weights_file,
             "CSV: a t column, then Q_<state> and/or R_<control> columns: time-varying "
             "diagonal entries of Q(t), R(t), linear between rows, held beyond them (the "
             "others keep Q's and R's)");
    a->Field(
        "u_lower", &s->u_lower,
        "the control is clipped to these: scalar, per control, or {control: bound} (default none)");
    a->Field(
        "u_upper", &s->u_upper,
        "the control is clipped to these: scalar, per control, or {control: bound} (default none)");
  } else {
    a->NotApplicable("desired_file", "the replay's LQR tracks the plan");
    a->NotApplicable("weights_file", "the replay's LQR has constant weights");
    a->NotApplicable("u_lower", "the replay's LQR is clipped to trajopt.u_lower");
    a->NotApplicable("u_upper", "the replay's LQR is clipped to trajopt.u_upper");
  }
}

template <class A>
void SerializeGuess(A* a, GuessSpec* s) {
  a->Choice("type", &s->type, {"none", "line", "waypoints", "constant", "table"},
            "initial guess: none (zeros), line (x0 to goal), waypoints, constant, table (CSV)");
  for (const std::string& v : a->Variants(s->type)) {
    if (v == "waypoints") {
      a->Field("times", &s->times, "waypoint times [s], increasing", true);
      a->Field("values", &s->values, "one vector per waypoint time", true);
    } else if (v == "constant") {
      a->Field("value", &s->value,
               "the constant guess: scalar, vector, or {name: value} naming every state (control)",
               true);
    } else if (v == "table") {
      a->Field("file", &s->file, "CSV with a t column and named columns", true);
    }
  }
}

/// A plant section's keys. The plant itself (`is_plant`) requires its type
/// and x0; a controller's model has no x0 and may leave the type out (the
/// plant's type, with `params` as overrides of the plant's).
template <class A>
void SerializePlantModel(A* a, PlantSpec* p, bool is_plant) {
  a->Choice("type", &p->type, ScenarioPlantTypes(),
            is_plant ? "plant model (equations: the right-hand side written in the scenario)"
                     : "model type (default: the plant's, with params as overrides)",
            is_plant);
  a->Field("params", &p->params,
           "parameter overrides {name: value}; see docs for names (equations: the constants "
           "the expressions use)");
  if (is_plant)
    a->Field(
        "x0", &p->x0,
        "initial state: a vector, {state: value} naming every state, or 'reference' for x_ref(t0)",
        true);
  for (const std::string& v : a->Variants(p->type)) {
    if (!IsEquationsPlantType(v)) continue;
    a->Field("states", &p->states, "state names, in order", true);
    a->Field("controls", &p->controls, "control names, in order");
    a->Field("define", &p->define,
             "intermediates {name: expression}, each may use the ones above it");
    a->Field("equations", &p->equations,
             "{state: expression} d/dt of every state, each exactly once; expressions use "
             "states, controls, params, defines, t, pi, + - * / ^, comparisons, if(c, a, b) "
             "and sin cos tan asin acos atan atan2 sinh cosh tanh exp log sqrt abs min max "
             "pow hypot",
             true);
    a->Field("units", &p->units, "{state or control: unit} (default \"1\")");
  }
}

/// A sampled controller's timing as on hardware (simulation/sampled_loop.h).
template <class A>
void SerializeLoopTiming(A* a, ControllerSpec* c) {
  a->Field("delay", &c->delay,
           "samples (0 | 1) between the measurement a control is computed from and its "
           "application: with 1, the control computed at t_k from the state predicted for "
           "t_k+1 (the model over one sample with the control applied meanwhile) is applied "
           "at t_k+1; the first control is applied at t0");
  a->Field("u_rate_max", &c->u_rate_max,
           "actuator rate limit: the applied control moves by at most u_rate_max x (t_k - "
           "t_k-1) from one sample to the next, the first sample unlimited (clipped; "
           "summary.json counts the samples); "
           "scalar or per control, .inf = none (default none) [control units/s]");
}

/// What a sampled controller sees, and the estimate it uses
/// (simulation/sampled_loop.h, estimation/ekf.h).
template <class A>
void SerializeMeasurement(A* a, Scenario* s) {
  a->OptionalSection(
      "measurement",
      "what a sampled controller measures (default: every state, exactly, at "
      "every sample)",
      &s->measurement, [&](MeasurementSpec* m) {
        a->Field("states", &m->states,
                 "the measured states by name, in order (default: every state)");
        a->Field(
            "noise_std", &m->noise_std,
            "standard deviation of the Gaussian noise added to each measured state (seeded by "
            "simulation.seed): scalar or one per measured state, >= 0 (default 0) [state units]");
        a->Field("rate", &m->rate,
                 "measurements per second; 1/rate must be an integer multiple of the controller's "
                 "sample period; 0 = every sample [Hz]");
      });
  a->OptionalSection(
      "estimator", "the state estimate the controller uses (default type auto)", &s->estimator,
      [&](EstimatorSpec* e) {
        a->Choice("type", &e->type, {"auto", "ekf", "none"},
                  "auto: the extended Kalman filter when measurement.states leaves out a state, "
                  "else none (the controller uses the measurement); ekf: always filter");
        a->Field("process_std", &e->process_std,
                 "EKF (required): standard deviation of the model's error per sample, Q = "
                 "diag(process_std^2): scalar or per state [state units]");
        a->Field("P0_std", &e->P0_std,
                 "EKF: standard deviation of the initial estimate's error, P0 = diag(P0_std^2): "
                 "scalar or per state (default 0) [state units]");
        a->Field("x0", &e->x0,
                 "EKF: the initial estimate: scalar or per state (default the plant's x0)");
        a->Field(
            "rk4_steps", &e->rk4_steps,
            "RK4 substeps of each one-sample model prediction (the EKF's and controller.delay's)");
      });
}

/// The keys of the controller's type (its registration,
/// scenario/controller_registry.h), then the shared ones it reads: the loop
/// timing of a type that can be sampled, the model of one with a model.
template <class A>
void SerializeControllerKeys(A* a, ControllerSpec* c) {
  for (const std::string& v : a->Variants(c->type)) {
    const ControllerRegistration* r = FindController(v);
    if (r == nullptr) continue;
    // A fresh spec of this type when the one held is another's (while
    // documenting, or visiting every variant's names after a wrong type).
    if (c->type != v || !c->params.has_value()) c->params = r->make_spec();
    SpecArchiveOf<A> erased(a);
    r->serialize(&erased, &c->params);
    if (r->sample_period) SerializeLoopTiming(a, c);
    if (r->has_model)
      a->OptionalSection("model",
                         "the controller's internal model when it differs from the plant "
                         "(default: the plant)",
                         &c->model, [&](PlantSpec* m) { SerializePlantModel(a, m, false); });
  }
}

template <class A>
void Serialize(A* a, Scenario* s) {
  a->Field("name", &s->name, "scenario name (used in reports)", true);
  a->Field("description", &s->description, "free text");
  a->Section("plant", "the simulated plant", [&] { SerializePlantModel(a, &s->plant, true); });
  a->Section("reference", "the reference trajectory (x_ref, u_ref)", [&] {
    ReferenceSpec& r = s->reference;
    a->Choice("type", &r.type, {"none", "flatness", "constant", "table"},
              "none | flatness (quadcopter) | constant | table (CSV)");
    for (const std::string& v : a->Variants(r.type)) {
      if (v == "flatness") {
        a->Section("trajectory", "flat outputs [x, y, z, psi]", [&] {
          FlatTrajectorySpec& f = r.trajectory;
          a->Choice("type", &f.type, {"lemniscate", "circle", "hover"}, "trajectory shape");
          for (const std::string& tv : a->Variants(f.type)) {
            if (tv == "lemniscate") {
              a->Field("tfac", &f.tfac, "time scale: w = sqrt(2)/tfac");
              a->Field("amplitude", &f.amplitude, "half-width along x [m]");
              a->Field("altitude", &f.altitude, "constant z [m]");
            } else if (tv == "circle") {
              a->Field("radius", &f.radius, "radius [m]");
              a->Field("omega", &f.omega, "angular rate [rad/s]");
              a->Field("altitude", &f.altitude, "constant z [m]");
            } else if (tv == "hover") {
              a->Field("point", &f.point, "[x, y, z, psi] [m, m, m, rad]", true);
            }
          }
        });
      } else if (v == "constant") {
        a->Field("state", &r.state,
                 "x_ref: scalar, vector, or {state: value} (unnamed 0); omit for none");
        a->Field("control", &r.control,
                 "u_ref: scalar, vector, or {control: value} (unnamed 0); omit for none");
      } else if (v == "table") {
        a->Field("file", &r.file, "CSV: a t column, then state and/or control names", true);
      }
    }
  });
  a->OptionalSection("controller", "the controller (nmpc-sim run)", &s->controller,
                     [&](ControllerSpec* c) {
                       a->Choice("type", &c->type, ControllerTypeNames(), "controller kind", true);
                       SerializeControllerKeys(a, c);
                     });
  SerializeMeasurement(a, s);
  a->OptionalSection(
      "trajopt", "a trajectory optimisation (nmpc-sim trajopt)", &s->trajopt, [&](TrajoptSpec* t) {
        a->Choice("method", &t->method, TranscriptionMethodNames(), "transcription");
        a->Field("N", &t->N, "intervals");
        a->Field("tf", &t->tf, "duration of the plan [s]", true);
        IfSupported(a, t->method, &TranscriptionCapabilities::rk4_substeps, "nh",
                    "has no RK4 substeps", [&] {
                      a->Field("nh", &t->nh,
                               "RK4 substeps per interval (direct_transcription, direct_shooting)");
                    });
        SerializeBoundsAndWeights(a, &t->Q, &t->QN, &t->R, &t->x_lower, &t->x_upper, &t->u_lower,
                                  &t->u_upper);
        SerializeRateAndPathConstraints(a, &t->R_du, &t->constraints, &t->x_bounds_soft, false);
        a->Field("x_goal", &t->x_goal,
                 "reference state at the last knot: vector or {state: value} (default 0)");
        a->Field("u_goal", &t->u_goal,
                 "reference control at the last knot: vector or {control: value} (default 0)");
        IfSupported(a, t->method, &TranscriptionCapabilities::terminal_state_constraint,
                    "terminal_state_constraint", "has no terminal state constraint (use QN)", [&] {
                      a->Field("terminal_state_constraint", &t->terminal_state_constraint,
                               "impose x_N = x_goal");
                    });
        IfSupported(a, t->method, &TranscriptionCapabilities::terminal_control_constraint,
                    "terminal_control_constraint", "has no control at the last knot", [&] {
                      a->Field("terminal_control_constraint", &t->terminal_control_constraint,
                               "impose u_N = u_goal (hermite_simpson)");
                    });
        a->Section("cost", "cost convention", [&] {
          a->Field("dt_weighted", &t->dt_weighted, "false: plain sum; true: weighted by dt");
        });
        IfSupported(a, t->method, &TranscriptionCapabilities::control_hold_option, "control_hold",
                    "holds each control over its interval (control_hold is hermite_simpson's)",
                    [&] {
                      a->Choice("control_hold", &t->control_hold, {"linear", "zero_order"},
                                "hermite_simpson control between knots");
                    });
        a->Section("state_guess", "initial guess of the states",
                   [&] { SerializeGuess(a, &t->state_guess); });
        a->Section("control_guess", "initial guess of the controls",
                   [&] { SerializeGuess(a, &t->control_guess); });
        a->Choice("solver", &t->solver, {"ipopt", "sqp"},
                  "NLP solver: ipopt (every method) or sqp (direct_transcription, hermite_simpson: "
                  "SQP on the stagewise interior-point QP; rti does not apply)");
        if (a->documenting() || t->solver != "ipopt")
          a->Section("sqp", "SQP options (solver: sqp)", [&] { SerializeSqp(a, &t->sqp); });
        else a->NotApplicable("sqp", "solver ipopt has no sqp options (set solver: sqp)");
        if (a->documenting() || t->solver != "sqp")
          a->Section("ipopt", "Ipopt options", [&] { SerializeIpopt(a, &t->ipopt); });
        else a->NotApplicable("ipopt", "solver sqp does not run Ipopt");
      });
  if (a->documenting() || s->trajopt)
    a->Section("replay", "replays of a trajopt plan", [&] {
      a->Field("open_loop", &s->replay.open_loop, "replay the planned controls open loop");
      a->Field("stabilized", &s->replay.stabilized,
               "replay under a finite-horizon LQR, clipped to trajopt.u_lower / u_upper");
      a->Field("t_end", &s->replay.t_end, "end of the replays [s]; 0 = the plan's end");
      a->Section("lqr", "the stabilizing finite-horizon LQR",
                 [&] { SerializeFhLqr(a, &s->replay.lqr, false); });
    });
  a->List("disturbances",
          "disturbances acting on the simulated plant, never on the controller's model "
          "(nmpc-sim run); each adds to d/dt of a state (in the state's units per second: "
          "on a velocity an acceleration, i.e. force / mass) or to a control the plant "
          "receives (in its units)",
          &s->disturbances, [&](DisturbanceSpec* d) {
            a->Field("on", &d->on, "the state or control it acts on: a name, or a state's index",
                     true);
            a->Choice("kind", &d->kind, {"constant", "step", "sinusoid", "random"},
                      "constant | step (value from `at` on) | sinusoid | random (band-limited, "
                      "seeded by simulation.seed)",
                      true);
            for (const std::string& v : a->Variants(d->kind)) {
              if (v == "constant") {
                a->Field("value", &d->value, "the constant value", true);
              } else if (v == "step") {
                a->Field("value", &d->value, "the value from `at` on (0 before)", true);
                a->Field("at", &d->at, "the time of the step [s]", true);
              } else if (v == "sinusoid") {
                a->Field("amplitude", &d->amplitude,
                         "amplitude: amplitude sin(2 pi frequency t + phase)", true);
                a->Field("frequency", &d->frequency, "frequency [Hz], >= 0", true);
                a->Field("phase", &d->phase, "phase at t = 0 [rad]");
              } else if (v == "random") {
                a->Field("std", &d->std, "standard deviation, >= 0", true);
                a->Field("bandwidth", &d->bandwidth,
                         "highest frequency [Hz], > 0: a sum of 64 seeded random-phase sinusoids, "
                         "one in each of 64 equal bands of (0, bandwidth]",
                         true);
              }
            }
          });
  a->Section("simulation", "closed-loop simulation", [&] {
    a->Field("t0", &s->simulation.t0, "start time [s]");
    a->Field("t_end", &s->simulation.t_end, "end time [s] (trajopt: default the plan's end)");
    a->Field("rtol", &s->simulation.rtol, "integrator relative tolerance");
    a->Field("atol", &s->simulation.atol, "integrator absolute tolerance");
    a->Field("max_step", &s->simulation.max_step, "integrator step cap [s]; 0 = none");
    a->Field("wall_time_budget", &s->simulation.wall_time_budget,
             "stop the run after this many wall seconds; 0 = none");
    a->Field("seed", &s->simulation.seed,
             "seed (>= 0) of every random source (noise, random disturbances); "
             "the same seed gives byte-identical results");
  });
  a->Section("output", "what a run writes", [&] {
    a->Field("dt", &s->output.dt, "extra uniform output grid [s]; 0 = controller samples only");
    a->Field("plans", &s->output.plans, "write every solve's predicted trajectory to plans.csv");
  });
}

}  // namespace nmpc
