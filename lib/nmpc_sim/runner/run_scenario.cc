#include "nmpc_sim/runner/run_scenario.h"

#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "nmpc_sim/io/atomic_output.h"
#include "nmpc_sim/io/result_writers.h"
#include "nmpc_sim/runner/control_saturation.h"
#include "nmpc_sim/runner/run_summary.h"
#include "nmpc_sim/runner/run_timings.h"
#include "nmpc_sim/runner/sampled_loop_setup.h"
#include "nmpc_sim/runner/scenario_objects.h"
#include "nmpc_sim/runner/solver_options.h"
#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/scenario/scenario_resolve.h"
#include "nmpc_sim/simulation/disturbance.h"
#include "nmpc_sim/simulation/simulator.h"

namespace nmpc {
namespace {

using DisturbanceColumnList = std::vector<std::pair<std::string, std::vector<double>>>;

/// dist_<name>: the total disturbance on each disturbed state and control at
/// every row (states first, then controls, in the plant's order).
DisturbanceColumnList DisturbanceColumns(const DisturbedPlant& plant,
                                         const SimulationResult& result) {
  const int nx = plant.num_states(), nu = plant.num_controls();
  std::vector<bool> on(nx + nu, false);
  for (const Disturbance& d : plant.disturbances())
    on[d.target == Disturbance::Target::kState ? d.index : nx + d.index] = true;
  DisturbanceColumnList columns;
  std::vector<int> which;
  for (int i = 0; i < nx + nu; ++i) {
    if (!on[i]) continue;
    columns.push_back(
        {"dist_" + (i < nx ? plant.state_names()[i] : plant.control_names()[i - nx]), {}});
    which.push_back(i);
  }
  Eigen::VectorXd dx, du;
  for (const double t : result.times) {
    plant.Offsets(t, &dx, &du);
    for (size_t c = 0; c < which.size(); ++c)
      columns[c].second.push_back(which[c] < nx ? dx(which[c]) : du(which[c] - nx));
  }
  return columns;
}

nlohmann::ordered_json DisturbancesJson(const Scenario& scenario, const DisturbedPlant& plant) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (size_t i = 0; i < plant.disturbances().size(); ++i) {
    const Disturbance& d = plant.disturbances()[i];
    const bool state = d.target == Disturbance::Target::kState;
    list.push_back({{"on", state ? plant.state_names()[d.index] : plant.control_names()[d.index]},
                    {"target", state ? "state" : "control"},
                    {"kind", scenario.disturbances[i].kind}});
  }
  return list;
}

}  // namespace

SimulatorOptions MakeSimulatorOptions(const Scenario& s) {
  SimulatorOptions o;
  o.t0 = s.simulation.t0;
  o.t_end = s.simulation.t_end;
  o.rtol = s.simulation.rtol;
  o.atol = s.simulation.atol;
  o.output_dt = s.output.dt;
  if (s.simulation.max_step > 0) o.max_step = s.simulation.max_step;
  o.wall_time_budget_s = s.simulation.wall_time_budget;
  return o;
}

RunReport RunScenario(const Scenario& scenario, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  AtomicOutputDirectory out(options.output_dir, options.force);  // refuses before any work

  const std::shared_ptr<const Plant> plant = BuildPlant(scenario);
  // What the simulator integrates: the plant with the scenario's
  // disturbances, if any (the controller's model never sees them).
  const std::shared_ptr<const DisturbedPlant> disturbed = BuildDisturbedPlant(scenario, plant);
  const Plant& simulated = disturbed ? static_cast<const Plant&>(*disturbed) : *plant;
  // What the controller and the reference believe (controller.model; by
  // default the plant itself).
  const std::unique_ptr<Plant> model = BuildControllerModel(scenario);
  SimulatorOptions sim_options = MakeSimulatorOptions(scenario);
  if (disturbed) sim_options.plant_break_times = disturbed->BreakTimes();
  // A validated scenario whose objects cannot be set up (the reference is
  // singular at t0 for x0: reference, a Riccati equation without a
  // stabilising solution, ...) is a run that failed at t0, with its files.
  std::shared_ptr<const Reference> reference;
  std::unique_ptr<Controller> controller;
  SimulationResult result;
  Eigen::VectorXd x0;
  RunTimings timings;  // runner/run_timings.h
  timings.load_s = options.load_wall_s;
  try {
    reference = BuildReference(scenario, *model);
    x0 = BuildInitialState(scenario, reference.get());
    controller = BuildController(scenario, *model, reference);
    if (controller->sample_period() <= 0 && sim_options.output_dt <= 0)
      sim_options.output_dt = 0.01;  // a continuous controller has no samples to record at
    // Measurement, estimator, delay, rate limits (runner/sampled_loop_setup.h).
    controller = WrapInSampledLoop(scenario, *model, x0, sim_options, std::move(controller));
  } catch (const std::exception& e) {
    controller.reset();
    result.ok = false;
    result.failure_time = sim_options.t0;
    result.message = fmt::format("the run could not start at t = {}: {}", sim_options.t0, e.what());
  }

  if (controller) {
    ProgressCallback progress;
    if (options.progress) {
      const auto sim_start = std::chrono::steady_clock::now();
      progress = [&, sim_start, counted = std::size_t{0}, p = RunProgress{}](double t) mutable {
        p.t = t;
        p.t0 = sim_options.t0;
        p.t_end = sim_options.t_end;
        if (const std::vector<SolveRecord>* records = controller->solve_records()) {
          if (records->size() < counted) counted = 0, p.failures = 0;  // the controller was reset
          for (; counted < records->size(); ++counted)
            p.failures += (*records)[counted].success ? 0 : 1;
          p.solves = static_cast<int>(records->size());
        }
        p.wall_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_start).count();
        options.progress(p);
      };
    }
    timings.setup_s = SecondsSince(start);
    result = Simulate(simulated, *controller, x0, sim_options, progress);
    timings.simulate_s = result.wall_s;
  } else {
    timings.setup_s = SecondsSince(start);
  }
  const auto results_start = std::chrono::steady_clock::now();
  const double wall_s = std::chrono::duration<double>(results_start - start).count();

  DisturbanceColumnList extra_columns;
  const auto* loop = dynamic_cast<const SampledLoop*>(controller.get());
  if (loop) {
    const ExtraColumns loop_columns =
        SampledLoopColumns(*loop, *plant, result, scenario.measurement.has_value());
    for (std::size_t j = 0; j < loop_columns.names.size(); ++j) {
      std::vector<double> values(static_cast<std::size_t>(loop_columns.values.rows()));
      for (Eigen::Index i = 0; i < loop_columns.values.rows(); ++i)
        values[static_cast<std::size_t>(i)] = loop_columns.values(i, static_cast<Eigen::Index>(j));
      extra_columns.emplace_back(loop_columns.names[j], std::move(values));
    }
  }
  if (disturbed)
    for (auto& column : DisturbanceColumns(*disturbed, result))
      extra_columns.push_back(std::move(column));
  out.WriteFile("trajectory.csv", TrajectoryCsv(*plant, reference.get(), result, extra_columns));
  nlohmann::ordered_json summary;
  summary["nmpc_sim_version"] = NMPC_SIM_VERSION;
  summary["scenario"] = scenario.name;
  summary["scenario_file"] = scenario.source_file;
  summary["plant"] = plant->type_name();
  summary["plant_params"] = PlantParametersJson(*plant);
  if (scenario.controller && scenario.controller->model)
    summary["controller_model"] = {{"type", model->type_name()},
                                   {"params", PlantParametersJson(*model)}};
  if (disturbed) summary["disturbances"] = DisturbancesJson(scenario, *disturbed);
  summary["controller"] = {
      {"type", controller ? controller->type_name() : scenario.controller->type}};
  // What the controller's registration reports of it.
  const ControllerRegistration* registration =
      scenario.controller ? FindController(*scenario.controller) : nullptr;
  if (registration && registration->method)
    summary["controller"]["method"] = registration->method(scenario.controller->params);
  if (loop) summary["sampled_loop"] = SampledLoopSummary(*loop, *plant, result);
  // What degraded the run: failed solves, fallbacks, the plant outside the
  // NMPC's state bounds (its declared safe region).
  Degradation degradation;
  if (controller) CountSolveDegradation(controller->solve_records(), &degradation);
  if (registration && registration->state_bounds) {
    Eigen::VectorXd lower, upper;
    registration->state_bounds(scenario.controller->params, plant->num_states(), &lower, &upper);
    CountBoundViolations(plant->state_names(), lower, upper, result, &degradation);
  }
  // The path constraints along the closed loop: state-only ones on every
  // row, ones reading a control on the sample rows with the applied control.
  nlohmann::ordered_json path_constraints_json;
  const std::vector<ConstraintSpec> checked =
      registration && registration->path_constraints
          ? registration->path_constraints(scenario.controller->params)
          : std::vector<ConstraintSpec>();
  if (!checked.empty()) {
    std::vector<PathConstraintSpec> specs;
    specs.reserve(checked.size());
    for (const ConstraintSpec& c : checked) specs.push_back(ToPathConstraintSpec(c));
    const PathConstraints constraints(specs, *model);
    path_constraints_json = CheckPathConstraintRows(
        constraints, result.times, result.states, result.controls, result.is_sample, &degradation);
  }
  const RunStatus status = ClassifyRun(result.ok, degradation);
  summary["status"] = RunStatusName(status);
  summary["degradation"] = degradation.ToJson();
  if (!path_constraints_json.is_null()) summary["path_constraints"] = path_constraints_json;
  // A clipped law (the LQR controllers' u_lower / u_upper): how often the
  // clip was active (recorded; not itself a degradation).
  Saturation saturation;
  const bool has_saturation =
      controller && CountSaturation(*controller, plant->control_names(), result, &saturation);
  if (has_saturation) summary["saturation"] = saturation.ToJson();
  if (!result.ok) {
    summary["message"] = result.message;
    summary["failure_time"] = result.failure_time;
  }
  summary["t0"] = sim_options.t0;
  summary["t_end"] = sim_options.t_end;
  summary["t_reached"] = result.times.empty() ? sim_options.t0 : result.times.back();
  summary["samples"] = result.num_samples;
  summary["rows"] = result.times.size();
  summary["integrator"] = {{"steps", result.num_steps},
                           {"rejected_steps", result.num_rejected_steps}};
  summary["simulation_wall_s"] = result.wall_s;
  summary["wall_s"] = wall_s;
  summary["real_time_factor"] =
      result.wall_s > 0 ? (summary["t_reached"].get<double>() - sim_options.t0) / result.wall_s
                        : 0.0;
  if (!result.states.empty())
    summary["final_state"] = NamedVector(plant->state_names(), result.states.back());
  nlohmann::ordered_json solves_json;
  if (const auto* solves = controller ? controller->solve_records() : nullptr) {
    solves_json = SolveStatistics(*solves);
    summary["solves"] = solves_json;
    out.WriteFile("solves.csv", SolvesCsv(*solves));
  }
  if (const auto* plans = controller ? controller->plan_records() : nullptr)
    out.WriteFile("plans.csv", PlansCsv(*plant, *plans));
  std::map<std::string, double> rmse;
  if (reference) {
    rmse = TrackingRmse(*plant, *reference, result);
    if (!rmse.empty()) {
      summary["tracking_rmse"] = rmse;
      nlohmann::ordered_json units = nlohmann::ordered_json::object();
      for (size_t i = 0; i < plant->state_names().size(); ++i)
        units[plant->state_names()[i]] = plant->state_units()[i];
      if (rmse.count("position")) units["position"] = "m";
      summary["tracking_rmse_units"] = units;
    }
  }
  if (!solves_json.is_null()) timings.solves_s = solves_json["solve_wall_s"]["total"].get<double>();
  timings.results_s = SecondsSince(results_start);
  timings.process_cpu_s = ProcessCpuSeconds();
  summary["timings"] = timings.ToJson();
  out.WriteFile("summary.json", summary.dump(2) + "\n");
  out.WriteFile("scenario.resolved.yaml", WriteScenarioYaml(ResolvedForRerun(scenario)));
  out.Commit();

  RunReport report;
  report.ok = result.ok;
  report.status = status;
  report.message = result.message;
  report.output_dir = out.target();
  std::string brief = fmt::format("{}: {} in {:.3f} s wall, {} samples", scenario.name,
                                  status == RunStatus::kOk         ? "ok"
                                  : status == RunStatus::kDegraded ? "DEGRADED"
                                                                   : "FAILED",
                                  wall_s, result.num_samples);
  if (!solves_json.is_null())
    brief += fmt::format(", {} solves ({} failed, median {:.2f} ms, {:.1f} iterations mean)",
                         solves_json["count"].get<int>(), solves_json["failures"].get<int>(),
                         1e3 * solves_json["solve_wall_s"]["median"].get<double>(),
                         solves_json["iterations"]["mean"].get<double>());
  if (rmse.count("position")) {
    brief += fmt::format(", position RMSE {:.3g} m", rmse["position"]);
  } else if (!rmse.empty() && plant->num_states() <= 4) {
    // No positions: each state's RMSE in its own unit (small plants only).
    std::string parts;
    for (int i = 0; i < plant->num_states(); ++i)
      parts += fmt::format("{}{} {:.3g}{}", i ? ", " : "", plant->state_names()[i],
                           rmse[plant->state_names()[i]],
                           plant->state_units()[i] == "1" ? "" : " " + plant->state_units()[i]);
    brief += ", tracking RMSE " + parts;
  }
  if (has_saturation) brief += ", " + saturation.Brief();
  if (degradation.any()) brief += " — " + degradation.Brief();
  if (!result.ok) brief += fmt::format(" — {}", result.message);
  report.brief = brief;
  return report;
}

}  // namespace nmpc
