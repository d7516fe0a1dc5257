#include "nmpc_sim/runner/run_trajopt.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "nmpc_sim/common/time_grid.h"
#include "nmpc_sim/controllers/open_loop_controller.h"
#include "nmpc_sim/io/atomic_output.h"
#include "nmpc_sim/io/result_writers.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/references/nominal_trajectory.h"
#include "nmpc_sim/references/table_reference.h"
#include "nmpc_sim/runner/control_saturation.h"
#include "nmpc_sim/runner/run_summary.h"
#include "nmpc_sim/runner/scenario_objects.h"
#include "nmpc_sim/runner/solver_options.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/scenario/scenario_resolve.h"
#include "nmpc_sim/scenario/scenario_validate.h"
#include "nmpc_sim/simulation/simulator.h"
#include "nmpc_sim/solvers/ipopt_solver.h"
#include "nmpc_sim/solvers/sqp_solver.h"

namespace nmpc {
namespace {

using Json = nlohmann::ordered_json;

// Rows of a guess at the knot times (K x n).
Eigen::MatrixXd GuessRows(const Scenario& scenario, const GuessSpec& g,
                          const Eigen::VectorXd& times, int n, const Eigen::VectorXd& start,
                          const Eigen::VectorXd& goal, const std::vector<std::string>& names) {
  const Eigen::Index K = times.size();
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(K, n);
  const double t0 = times(0), t1 = times(K - 1);
  Eigen::VectorXd v;
  if (g.type == "line") {
    for (Eigen::Index k = 0; k < K; ++k)
      rows.row(k) = (start + (times(k) - t0) / (t1 - t0) * (goal - start)).transpose();
  } else if (g.type == "constant") {
    rows.rowwise() = g.value.Resolve(n, 0.0).transpose();
  } else if (g.type == "waypoints") {
    Eigen::VectorXd wt(g.times.size());
    Eigen::MatrixXd wv(g.values.size(), n);
    for (size_t i = 0; i < g.times.size(); ++i) {
      wt(i) = g.times[i];
      wv.row(i) = g.values[i].transpose();
    }
    for (Eigen::Index k = 0; k < K; ++k) {
      InterpolateRows(wt, wv, times(k), &v);
      rows.row(k) = v.transpose();
    }
  } else if (g.type == "table") {
    const CsvTable table = ReadCsvTable(ResolveScenarioPath(scenario, g.file));
    Eigen::MatrixXd values(table.rows.rows(), n);
    for (int j = 0; j < n; ++j) {
      int col = -1;
      for (size_t c = 0; c < table.header.size(); ++c)
        if (table.header[c] == names[j]) col = static_cast<int>(c);
      if (col < 0)
        throw std::invalid_argument("guess table " + g.file + " has no column " + names[j]);
      values.col(j) = table.rows.col(col);
    }
    for (Eigen::Index k = 0; k < K; ++k) {
      InterpolateRows(table.rows.col(0), values, times(k), &v);
      rows.row(k) = v.transpose();
    }
  }
  return rows;
}

std::string PlanCsv(const Plant& plant, const Eigen::VectorXd& times, const Eigen::MatrixXd& X,
                    const Eigen::MatrixXd& U) {
  std::string out = "t";
  for (const auto& n : plant.state_names()) out += "," + n;
  for (const auto& n : plant.control_names()) out += "," + n;
  out += "\n";
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    out += FormatNumber(times(k));
    for (Eigen::Index j = 0; j < X.cols(); ++j) out += "," + FormatNumber(X(k, j));
    for (Eigen::Index j = 0; j < U.cols(); ++j)
      out += "," + FormatNumber(k < U.rows() ? U(k, j) : U(U.rows() - 1, j));
    out += "\n";
  }
  return out;
}

// |x(tf) - x_goal| per state, and the distance of the position (x, y[, z])
// from the goal's in metres for plants that have positions.
void GoalError(const Plant& plant, const Eigen::VectorXd& x, const Eigen::VectorXd& goal, Json* j) {
  const auto& names = plant.state_names();
  const Eigen::VectorXd e = (x - goal).cwiseAbs();
  (*j)["goal_error"] = NamedVector(names, e);
  Json units = Json::object();
  for (size_t i = 0; i < names.size() && i < plant.state_units().size(); ++i)
    units[names[i]] = plant.state_units()[i];
  (*j)["goal_error_units"] = units;
  const auto index = [&](const char* n) {
    const auto it = std::find(names.begin(), names.end(), n);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  if (index("x") >= 0 && index("y") >= 0) {
    double sq = e(index("x")) * e(index("x")) + e(index("y")) * e(index("y"));
    if (index("z") >= 0) sq += e(index("z")) * e(index("z"));
    (*j)["goal_position_error_m"] = std::sqrt(sq);
  }
}

// "ends 0.0012 m from the goal position", or, without positions, the state
// farthest from its goal: "ends with q1 0.52 rad from its goal".
std::string GoalBrief(const Plant& plant, const Json& replay) {
  if (replay.contains("goal_position_error_m"))
    return fmt::format("ends {:.3g} m from the goal position",
                       replay["goal_position_error_m"].get<double>());
  if (!replay.contains("goal_error")) return "ends nowhere (no rows)";
  std::string worst, unit;
  double value = -1.0;
  for (size_t i = 0; i < plant.state_names().size(); ++i) {
    const std::string& name = plant.state_names()[i];
    const double v = replay["goal_error"][name].get<double>();
    if (v > value)
      value = v, worst = name, unit = i < plant.state_units().size() ? plant.state_units()[i] : "";
  }
  return fmt::format("ends with {} {:.3g}{}{} from its goal", worst, value, unit.empty() ? "" : " ",
                     unit);
}

// "dq2 0.505 rad/s": the state farthest from the plan, in its unit.
std::string DeviationBrief(const Plant& plant, const Json& replay) {
  std::string worst, unit;
  double value = -1.0;
  for (size_t i = 0; i < plant.state_names().size(); ++i) {
    const double v = replay["max_deviation_per_state"][plant.state_names()[i]].get<double>();
    if (v > value)
      value = v, worst = plant.state_names()[i],
      unit = i < plant.state_units().size() ? plant.state_units()[i] : "";
  }
  return fmt::format("{} {:.3g}{}{}", worst, value, unit.empty() ? "" : " ", unit);
}

Json ReplaySummary(const Plant& plant, const SimulationResult& r, const Reference& plan,
                   const Eigen::VectorXd& goal) {
  Json j;
  j["status"] = r.ok ? "ok" : "failed";
  if (!r.ok) j["message"] = r.message;
  j["t_end"] = r.times.empty() ? 0.0 : r.times.back();
  // The largest |x - x_plan| of any state (in that state's unit, named).
  double worst = 0.0, worst_t = 0.0;
  Eigen::Index worst_state = 0;
  Eigen::VectorXd xp, per_state = Eigen::VectorXd::Zero(plant.num_states());
  for (size_t i = 0; i < r.times.size(); ++i) {
    plan.State(r.times[i], &xp);
    per_state = per_state.cwiseMax((r.states[i] - xp).cwiseAbs());
    Eigen::Index which = 0;
    const double d = (r.states[i] - xp).cwiseAbs().maxCoeff(&which);
    if (d > worst) {
      worst = d;
      worst_t = r.times[i];
      worst_state = which;
    }
  }
  if (!r.states.empty()) {
    j["final_state"] = NamedVector(plant.state_names(), r.states.back());
    GoalError(plant, r.states.back(), goal, &j);
  }
  j["max_deviation_from_plan"] = worst;
  j["max_deviation_time"] = worst_t;
  j["max_deviation_state"] = plant.state_names()[worst_state];
  j["max_deviation_per_state"] = NamedVector(plant.state_names(), per_state);
  j["wall_s"] = r.wall_s;
  return j;
}

}  // namespace

RunReport RunTrajopt(const Scenario& scenario, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  AtomicOutputDirectory out(options.output_dir, options.force);
  const TrajoptSpec& spec = *scenario.trajopt;
  std::shared_ptr<const Plant> plant = BuildPlant(scenario);
  const int nx = plant->num_states(), nu = plant->num_controls();
  auto reference = BuildReference(scenario, *plant);
  const Eigen::VectorXd x0 = BuildInitialState(scenario, reference.get());
  const double t0 = scenario.simulation.t0, tf = t0 + spec.tf;

  const OptimalControlProblem problem = MakeOptimalControlProblem(spec, *plant, spec.tf / spec.N);
  std::string error;
  if (!problem.IsValid(&error)) throw std::invalid_argument("trajopt: " + error);
  auto transcription = MakeTranscription(spec.method, problem);

  // References: the scenario's reference if it has one, else zeros with the
  // goal at the last knot (the reference's trajopt convention, spec 3.5).
  const Eigen::VectorXd x_goal = spec.x_goal.Resolve(nx, 0.0);
  const Eigen::VectorXd u_goal = spec.u_goal.Resolve(nu, 0.0);
  const int control_rows = transcription->num_control_reference_rows();
  Eigen::MatrixXd X_ref = Eigen::MatrixXd::Zero(spec.N + 1, nx);
  Eigen::MatrixXd U_ref = Eigen::MatrixXd::Zero(control_rows, nu);
  if (reference && reference->has_state()) SampleStates(*reference, t0, problem.dt, spec.N, &X_ref);
  if (reference && reference->has_control()) {
    SampleControls(*reference, t0, problem.dt, control_rows - 1, &U_ref);
  }
  if (spec.x_goal.is_set || !(reference && reference->has_state()))
    X_ref.row(spec.N) = x_goal.transpose();
  if (spec.u_goal.is_set || !(reference && reference->has_control()))
    U_ref.row(control_rows - 1) = u_goal.transpose();
  transcription->SetProblemData(t0, x0, X_ref, U_ref);

  Eigen::VectorXd knot_times(spec.N + 1);
  const TimeGrid knot_at(t0, problem.dt);
  for (int k = 0; k <= spec.N; ++k) knot_times(k) = knot_at(k);
  const Eigen::MatrixXd X_guess =
      GuessRows(scenario, spec.state_guess, knot_times, nx, x0, x_goal, plant->state_names());
  Eigen::MatrixXd U_guess = GuessRows(scenario, spec.control_guess, knot_times, nu,
                                      Eigen::VectorXd::Zero(nu), u_goal, plant->control_names())
                                .topRows(control_rows);
  // trajopt.solver: Ipopt, or SQP (solvers/sqp_solver.h), whose summary is
  // reported in Ipopt's fields (status names as Ipopt's where they mean the same).
  const Eigen::VectorXd z_guess = transcription->MakeGuess(X_guess, U_guess);
  IpoptSolver::Summary solve;
  Eigen::VectorXd z_plan;
  int qp_iterations = -1;
  std::string sqp_message;  // SQP failures: what happened
  if (spec.solver == "sqp") {
    SqpSolver sqp(transcription.get(), MakeSqpOptions(spec.sqp));
    const SqpSolver::Summary s = sqp.Solve(z_guess);
    solve.status = ToString(s.status);
    solve.success = s.success;
    solve.iterations = s.iterations;
    solve.objective = s.objective;
    solve.constraint_violation = s.constraint_violation;
    solve.bound_violation = s.bound_violation;
    solve.has_iterate = s.has_iterate;
    solve.solve_wall_s = s.solve_wall_s;
    solve.eval_wall_s = s.eval_wall_s;
    qp_iterations = s.qp_iterations;
    sqp_message = s.message;
    z_plan = sqp.solution();
  } else {
    IpoptSolver solver(transcription.get(), MakeIpoptOptions(spec.ipopt));
    solve = solver.Solve(z_guess);
    z_plan = solver.solution();
  }
  Eigen::MatrixXd X, U;
  transcription->Extract(z_plan, &X, &U);
  const Eigen::Index plan_control_rows = U.rows();
  if (U.rows() == spec.N) {  // DT: hold the last control at the last knot
    U.conservativeResize(spec.N + 1, Eigen::NoChange);
    U.row(spec.N) = U.row(spec.N - 1);
  }

  Json summary;
  summary["nmpc_sim_version"] = NMPC_SIM_VERSION;
  summary["scenario"] = scenario.name;
  summary["scenario_file"] = scenario.source_file;
  summary["plant"] = plant->type_name();
  summary["plant_params"] = PlantParametersJson(*plant);
  summary["method"] = spec.method;
  summary["N"] = spec.N;
  summary["tf"] = spec.tf;
  summary["solve"] = {{"status", solve.status},
                      {"success", solve.success},
                      {"iterations", solve.iterations},
                      {"objective", solve.objective},
                      {"constraint_violation", solve.constraint_violation},
                      {"solve_wall_s", solve.solve_wall_s},
                      {"eval_wall_s", solve.eval_wall_s}};
  summary["solve"]["solver"] = spec.solver;
  if (qp_iterations >= 0) summary["solve"]["qp_iterations"] = qp_iterations;
  if (!sqp_message.empty()) summary["solve"]["message"] = sqp_message;
  if (spec.terminal_state_constraint)
    summary["solve"]["terminal_state_error"] =
        (X.row(spec.N).transpose() - x_goal).cwiseAbs().maxCoeff();
  if (spec.terminal_control_constraint)
    summary["solve"]["terminal_control_error"] =
        (U.row(spec.N).transpose() - u_goal).cwiseAbs().maxCoeff();
  out.WriteFile("plan.csv", PlanCsv(*plant, knot_times, X, U));

  // Replays.
  const double t_end = scenario.replay.t_end > 0
                           ? scenario.replay.t_end
                           : (scenario.simulation.t_end > t0 ? scenario.simulation.t_end : tf);
  SimulatorOptions sim;
  sim.t0 = t0;
  sim.t_end = t_end;
  sim.rtol = scenario.simulation.rtol;
  sim.atol = scenario.simulation.atol;
  sim.output_dt = scenario.output.dt > 0 ? scenario.output.dt : 0.01;
  if (scenario.simulation.max_step > 0) sim.max_step = scenario.simulation.max_step;
  // The plan's own control parameterisation: direct transcription and direct
  // shooting hold u_k over [t_k, t_k+1) (their RK4 intervals), and so does
  // Hermite-Simpson with control_hold: zero_order; Hermite-Simpson's default
  // interpolates linearly. The replays and the LQR's nominal use it.
  const NominalControl control = CapabilitiesOf(spec.method) &&
                                         CapabilitiesOf(spec.method)->linear_controls &&
                                         spec.control_hold != "zero_order"
                                     ? NominalControl::kLinear
                                     : NominalControl::kZeroOrder;
  summary["control_parameterisation"] = NominalControlName(control);
  const NominalInterpolation interpolation =
      ParseNominalInterpolation(scenario.replay.lqr.nominal_interpolation);
  std::shared_ptr<const NominalTrajectory> plan =
      interpolation == NominalInterpolation::kCubic
          ? std::make_shared<NominalTrajectory>(
                NominalTrajectory::FromCollocation(*plant, knot_times, X, U, control))
          : std::make_shared<NominalTrajectory>(knot_times, X, U, interpolation, Eigen::MatrixXd(),
                                                control);
  // The state bounds are the plan's safe region: the replay that executes the
  // plan (the stabilized one; the open loop when there is no stabilized
  // replay) degrades the run when it leaves them. The open loop of an
  // unstable plan drifts by design and is only reported.
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd x_lower =
      spec.x_lower.is_set ? spec.x_lower.Resolve(nx, -inf) : Eigen::VectorXd();
  const Eigen::VectorXd x_upper =
      spec.x_upper.is_set ? spec.x_upper.Resolve(nx, inf) : Eigen::VectorXd();
  Degradation degradation;
  degradation.solves = 1;
  // The path constraints: on the plan's knots, where they are imposed (a
  // hard one violated there degrades the run), and on each replay's rows
  // (every row carries its applied control): reported with their own count,
  // never a degradation (the continuous replay may cut a constraint between
  // knots, which the plan does not promise).
  std::unique_ptr<PathConstraints> path;
  if (!spec.constraints.empty()) {
    std::vector<PathConstraintSpec> specs;
    for (const ConstraintSpec& c : spec.constraints) specs.push_back(ToPathConstraintSpec(c));
    path = std::make_unique<PathConstraints>(specs, *plant);
    std::vector<double> times;
    std::vector<Eigen::VectorXd> xs, us;
    std::vector<bool> with_control;
    for (int k = 0; k <= spec.N; ++k) {
      times.push_back(knot_times(k));
      xs.push_back(X.row(k).transpose());
      us.push_back(U.row(k).transpose());
      with_control.push_back(k < plan_control_rows);
    }
    summary["path_constraints"] =
        CheckPathConstraintRows(*path, times, xs, us, with_control, &degradation);
  }
  auto replay_path = [&](const SimulationResult& r, Json* replay) {
    if (!path) return;
    Degradation own;
    (*replay)["path_constraints"] = CheckPathConstraintRows(
        *path, r.times, r.states, r.controls, std::vector<bool>(r.times.size(), true), &own);
    (*replay)["path_constraint_violation_rows"] = own.path_constraint_violation_rows;
  };
  Json replays = Json::object();
  bool replays_ok = true;
  std::string brief_replays;
  if (scenario.replay.open_loop) {
    OpenLoopController open_loop(plan);
    const SimulationResult r = Simulate(*plant, open_loop, x0, sim);
    out.WriteFile("open_loop.csv", TrajectoryCsv(*plant, plan.get(), r));
    replays["open_loop"] = ReplaySummary(*plant, r, *plan, x_goal);
    Degradation open_loop_bounds;
    CountBoundViolations(plant->state_names(), x_lower, x_upper, r, &open_loop_bounds);
    if (x_lower.size() || x_upper.size())
      replays["open_loop"]["state_bound_violation_rows"] = open_loop_bounds.bound_violation_rows;
    if (!scenario.replay.stabilized)
      CountBoundViolations(plant->state_names(), x_lower, x_upper, r, &degradation);
    replay_path(r, &replays["open_loop"]);
    brief_replays += ", open loop " + GoalBrief(*plant, replays["open_loop"]);
  }
  if (scenario.replay.stabilized) {
    auto lqr = MakeFiniteHorizonLqr(plant, plan, scenario.replay.lqr, t0, t_end,
                                    MakeControlBounds(spec.u_lower, spec.u_upper, nu));
    const SimulationResult r = Simulate(*plant, *lqr, x0, sim);
    replays_ok = replays_ok && r.ok;
    out.WriteFile("stabilized.csv", TrajectoryCsv(*plant, plan.get(), r));
    replays["stabilized"] = ReplaySummary(*plant, r, *plan, x_goal);
    Saturation saturation;
    const bool clipped = CountSaturation(*lqr, plant->control_names(), r, &saturation);
    if (clipped) replays["stabilized"]["saturation"] = saturation.ToJson();
    CountBoundViolations(plant->state_names(), x_lower, x_upper, r, &degradation);
    replay_path(r, &replays["stabilized"]);
    brief_replays += fmt::format(", stabilized {} (largest deviation from the plan: {}{})",
                                 GoalBrief(*plant, replays["stabilized"]),
                                 DeviationBrief(*plant, replays["stabilized"]),
                                 clipped ? "; " + saturation.Brief() : "");
  }
  summary["replays"] = replays;
  // failed: the plan failed or the stabilized replay did not reach its end;
  // degraded: the executing replay left the state bounds; else ok.
  // Saturation alone is recorded, not a degradation.
  const RunStatus status = ClassifyRun(solve.success && replays_ok, degradation);
  summary["status"] = RunStatusName(status);
  summary["degradation"] = degradation.ToJson();
  if (!solve.success) summary["message"] = "trajectory optimisation failed: " + solve.status;
  else if (!replays_ok)
    summary["message"] =
        "the stabilized replay failed: " + replays["stabilized"].value("message", "");
  summary["wall_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.WriteFile("summary.json", summary.dump(2) + "\n");
  out.WriteFile("scenario.resolved.yaml", WriteScenarioYaml(ResolvedForRerun(scenario)));
  out.Commit();

  RunReport report;
  report.ok = solve.success && replays_ok;
  report.status = status;
  report.output_dir = out.target();
  report.message = summary.value("message", "");
  report.brief =
      fmt::format("{}: {}{} ({} iterations, {:.1f} ms){}", scenario.name,
                  status == RunStatus::kOk         ? ""
                  : status == RunStatus::kDegraded ? "DEGRADED, "
                                                   : "FAILED, ",
                  solve.status, solve.iterations, 1e3 * solve.solve_wall_s, brief_replays);
  if (degradation.any()) report.brief += " — " + degradation.Brief();
  return report;
}

}  // namespace nmpc
