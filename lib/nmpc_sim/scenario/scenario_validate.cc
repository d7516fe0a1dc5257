#include "nmpc_sim/scenario/scenario_validate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/ocp/interval_workers.h"
#include "nmpc_sim/ocp/path_constraints.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/references/quadcopter_flatness.h"
#include "nmpc_sim/references/table_reference.h"
#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/loop_validate.h"
#include "nmpc_sim/scenario/scenario_plant.h"
#include "nmpc_sim/simulation/disturbance.h"
#include "nmpc_sim/solvers/ipopt_options.h"
#include "nmpc_sim/solvers/linear_solver_probe.h"

namespace nmpc {

std::string ResolveScenarioPath(const Scenario& scenario, const std::string& path) {
  namespace fs = std::filesystem;
  fs::path p(path);
  if (p.is_absolute() || scenario.source_file.empty()) return p.string();
  return (fs::path(scenario.source_file).parent_path() / p).lexically_normal().string();
}

namespace {

class Checker {
  friend class CheckerControllerChecks;

 public:
  Checker(const Scenario& s, const ScenarioMarks& marks, std::vector<ScenarioIssue>* issues)
      : s_(s), marks_(marks), issues_(issues), parse_issues_(issues->size()) {}

  void Error(const std::string& path, const std::string& message) {
    // A key that could not be read holds its default: checks of that value
    // would only repeat the reader's error in a misleading form.
    for (std::size_t i = 0; i < parse_issues_; ++i)
      if ((*issues_)[i].path == path) return;
    ScenarioIssue issue{s_.source_file, 0, 0, path, message};
    LocateIssue(marks_, path, &issue);
    issues_->push_back(issue);
  }

  void Positive(const std::string& path, double v) {
    if (!(v > 0)) Error(path, fmt::format("expected a number > 0, found {}", v));
  }
  void PositiveInt(const std::string& path, int v, int max) {
    if (v <= 0) Error(path, fmt::format("expected an integer > 0, found {}", v));
    else if (v > max) Error(path, fmt::format("expected at most {}, found {}", max, v));
  }

  void Vector(const std::string& path, const VectorSpec& v, int n, const char* what) {
    if (!v.is_set) return;
    if (v.values.size() != 1 && v.values.size() != n)
      Error(path, fmt::format("expected a scalar or {} numbers (one per {}), found {}", n, what,
                              v.values.size()));
  }
  void FiniteVector(const std::string& path, const VectorSpec& v, int n, const char* what) {
    Vector(path, v, n, what);
    if (v.is_set && !v.values.allFinite())
      Error(path, "expected finite numbers, found an infinite value");
  }
  void Bounds(const std::string& lower_path, const VectorSpec& lower, const std::string& upper_path,
              const VectorSpec& upper, int n, const char* what) {
    Vector(lower_path, lower, n, what);
    Vector(upper_path, upper, n, what);
    if ((lower.is_set && lower.values.size() != 1 && lower.values.size() != n) ||
        (upper.is_set && upper.values.size() != 1 && upper.values.size() != n))
      return;
    const Eigen::VectorXd lo = lower.Resolve(n, -INFINITY), hi = upper.Resolve(n, INFINITY);
    for (int i = 0; i < n; ++i) {
      if (lo(i) > hi(i))
        Error(lower_path, fmt::format("lower bound {} is above the upper bound {} (component {})",
                                      lo(i), hi(i), i));
      if (lo(i) == INFINITY) Error(lower_path, "a lower bound of +inf admits nothing");
      if (hi(i) == -INFINITY) Error(upper_path, "an upper bound of -inf admits nothing");
    }
  }

  // kind: 0 = positive semidefinite, 1 = positive definite
  void Weight(const std::string& path, const MatrixSpec& m, int n, bool definite, bool required) {
    if (!m.is_set) {
      if (required) Error(path, "required key is missing");
      return;
    }
    if (m.form == MatrixSpec::Form::kDiagonal && m.values.rows() != n) {
      Error(path, fmt::format("expected a diagonal of {} numbers, found {}", n, m.values.rows()));
      return;
    }
    if (m.form == MatrixSpec::Form::kFull && m.values.rows() != n) {
      Error(path, fmt::format("expected a {0}x{0} matrix, found {1}x{1}", n, m.values.rows()));
      return;
    }
    const Eigen::MatrixXd M = m.Resolve(n);
    const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
    if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
      Error(path, "expected a symmetric matrix, found an asymmetric one");
      return;
    }
    const double lambda_min =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff();
    if (definite && !(lambda_min > 1e-12 * scale))
      Error(path, fmt::format("expected a symmetric positive definite matrix, found smallest "
                              "eigenvalue {:.6g}",
                              lambda_min));
    else if (!definite && lambda_min < -1e-12 * scale)
      Error(path, fmt::format("expected a symmetric positive semidefinite matrix, found smallest "
                              "eigenvalue {:.6g}",
                              lambda_min));
  }

  // A tolerance below 1e-14 is under the rounding error of the numbers it
  // compares (the integrator or Ipopt would step forever or fail); one of 1
  // or more accepts anything.
  void Tolerance(const std::string& path, double v) {
    if (!(v > 0)) {
      Error(path, fmt::format("expected a number > 0, found {}", v));
      return;
    }
    if (!(v >= ScenarioLimits::kMinTolerance && v < ScenarioLimits::kMaxTolerance))
      Error(path, fmt::format("expected a tolerance in [{:g}, {:g}), found {}",
                              ScenarioLimits::kMinTolerance, ScenarioLimits::kMaxTolerance, v));
  }

  // An option's text that reads as a number ("nan", "inf", "1e999") must be
  // a finite one: Ipopt's range checks let NaN through to the solver.
  bool FiniteOptionValue(const std::string& path, const std::string& text) {
    const IpoptOptionValue value = IpoptOptionValueFromText(text);
    const double* d = std::get_if<double>(&value);
    if (!d || std::isfinite(*d)) return true;
    Error(path, fmt::format("expected a finite number, found '{}'", text));
    return false;
  }

  void Ipopt(const std::string& path, const IpoptSpec& o) {
    Tolerance(path + ".tol", o.tol);
    if (o.max_iter < 0)
      Error(path + ".max_iter", fmt::format("expected >= 0, found {}", o.max_iter));
    Positive(path + ".max_cpu_time", o.max_cpu_time);
    if (o.print_level < 0 || o.print_level > 12)
      Error(path + ".print_level", fmt::format("expected 0..12, found {}", o.print_level));
    if (o.mu_strategy != "adaptive" && o.mu_strategy != "monotone")
      Error(path + ".mu_strategy",
            fmt::format("expected adaptive | monotone, found '{}'{}", o.mu_strategy,
                        DidYouMean(o.mu_strategy, {"adaptive", "monotone"})));
    // Everything else Ipopt checks itself, through its option registry.
    std::string message;
    bool registry_ok = true;  // the linear solver's name passed the registry
    if (!CheckIpoptOption("linear_solver", o.linear_solver, &message)) {
      Error(path + ".linear_solver", message);
      registry_ok = false;
    }
    for (const auto& [name, text] : o.options) {
      if (!FiniteOptionValue(path + ".options." + name, text)) continue;
      if (CheckIpoptOption(name, IpoptOptionValueFromText(text), &message)) continue;
      if (name == "linear_solver") registry_ok = false;
      if (message.rfind("unknown Ipopt option", 0) == 0)
        message = fmt::format("unknown Ipopt option '{}'{}", ShownText(name),
                              DidYouMean(name, IpoptOptionNames()));
      Error(path + ".options." + name, message);
    }
    // The registry names every solver Ipopt knows; whether this build can
    // load the one the solves will use (options.linear_solver overrides the
    // key) only a probe tells.
    const auto named = o.options.find("linear_solver");
    const bool in_options = named != o.options.end();
    if (registry_ok && !LinearSolverLoads(in_options ? named->second : o.linear_solver, &message))
      Error(path + (in_options ? ".options.linear_solver" : ".linear_solver"), message);
  }

  void Run() {
    const auto& types = PlantTypeNames();
    const bool plant_known = std::find(types.begin(), types.end(), s_.plant.type) != types.end();
    if (plant_known) {
      const auto defaults = DefaultPlantParameters(s_.plant.type);
      std::vector<std::string> names;
      names.reserve(defaults.size());
      for (const auto& p : defaults) names.push_back(p.name);
      for (const auto& [name, value] : s_.plant.params) {
        if (std::find(names.begin(), names.end(), name) == names.end()) {
          std::string list;
          for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
          Error("plant.params." + name,
                fmt::format("unknown parameter '{}' for plant '{}'{}; expected one of {}",
                            ShownText(name), s_.plant.type, DidYouMean(name, names), list));
        }
      }
      for (const auto& info : DefaultPlantParameters(s_.plant.type)) {
        const auto it = s_.plant.params.find(info.name);
        if (it == s_.plant.params.end() || info.Admits(it->second)) continue;
        Error("plant.params." + info.name,
              fmt::format("expected {} ({}, {}) {}, found {}", info.name, info.description,
                          info.unit, info.RangeText(), it->second));
      }
      auto plant = MakePlantOrNull();
      if (plant) {
        nx_ = plant->num_states();
        nu_ = plant->num_controls();
        state_names_ = plant->state_names();
        control_names_ = plant->control_names();
      }
    } else if (IsEquationsPlantType(s_.plant.type)) {
      CheckEquations();
    }
    CheckSimulation();
    if (nx_ == 0) return;  // sizes cannot be checked without a plant
    if (!s_.plant.x0.from_reference && s_.plant.x0.values.size() != 0 &&
        s_.plant.x0.values.size() != nx_)
      Error("plant.x0", fmt::format("expected {} numbers (one per state of {}), found {}", nx_,
                                    s_.plant.type, s_.plant.x0.values.size()));
    CheckReference();
    if (s_.plant.x0.from_reference && !reference_has_state_)
      Error("plant.x0",
            "x0: reference needs a reference with a state part (reference.type "
            "flatness, table with state columns, or constant with state)");
    if (s_.controller) CheckController(*s_.controller);
    if (s_.controller && s_.controller->model) CheckControllerModel();
    CheckDisturbances();
    if (s_.trajopt) CheckTrajopt(*s_.trajopt);
    CheckSampledLoopKeys(
        s_, state_names_, nu_, ScenarioLimits::kMaxSubsteps,
        [&](const std::string& path, const std::string& message) { Error(path, message); });
    if (s_.controller && s_.trajopt)
      Error("trajopt", "a scenario has either a controller (run) or a trajopt section, not both");
    if (!s_.controller && !s_.trajopt)
      Error("controller", "required key is missing (or give a trajopt section)");
  }

 private:
  // controller.model: it must build, and have the plant's states and
  // controls (same names, same order): the controller measures the plant's
  // state and drives the plant's inputs.
  void CheckControllerModel() {
    const PlantSpec spec = ControllerModelSpec(s_);
    std::unique_ptr<Plant> model;
    try {
      model = MakeScenarioPlant(spec);
    } catch (const EquationsError& e) {
      std::string path = EquationsErrorPath(e);
      if (path.rfind("plant", 0) == 0) path = "controller.model" + path.substr(5);
      Error(path, EquationsErrorMessage(e));
      return;
    } catch (const std::exception& e) {
      std::string what = e.what();
      Error(s_.controller->model->params.empty() ? "controller.model" : "controller.model.params",
            what);
      return;
    }
    const auto list = [](const std::vector<std::string>& names) {
      std::string text;
      for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
      return "[" + text + "]";
    };
    if (!state_names_.empty() && model->state_names() != state_names_)
      Error("controller.model", fmt::format("expected a model with the plant's states {}, found {}",
                                            list(state_names_), list(model->state_names())));
    if (!control_names_.empty() && model->control_names() != control_names_)
      Error("controller.model",
            fmt::format("expected a model with the plant's controls {}, found {}",
                        list(control_names_), list(model->control_names())));
  }

  // disturbances: each acts on a state or control of the plant, with
  // parameters in range; a run's only (a trajopt plans without them).
  void CheckDisturbances() {
    if (s_.disturbances.empty()) return;
    if (s_.trajopt) {
      Error("disturbances",
            "disturbances act on a run's plant (nmpc-sim run); a trajopt "
            "scenario has none: remove them");
      return;
    }
    std::vector<std::string> targets = state_names_;
    targets.insert(targets.end(), control_names_.begin(), control_names_.end());
    std::string list;
    for (const auto& n : targets) list += (list.empty() ? "" : ", ") + n;
    for (size_t i = 0; i < s_.disturbances.size(); ++i) {
      const DisturbanceSpec& d = s_.disturbances[i];
      const std::string path = fmt::format("disturbances[{}]", i);
      Disturbance target;
      if (!d.on.empty() && !FindDisturbanceTarget(d.on, state_names_, control_names_, &target)) {
        const bool digits =
            std::all_of(d.on.begin(), d.on.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (digits)
          Error(path + ".on",
                fmt::format("expected a state index 0 to {}, found {}", nx_ - 1, ShownText(d.on)));
        else
          Error(path + ".on", fmt::format("unknown state or control '{}'{}; expected one of {} "
                                          "(or a state index)",
                                          ShownText(d.on), DidYouMean(d.on, targets), list));
      }
      if (d.kind == "sinusoid" && d.frequency < 0)
        Error(path + ".frequency", fmt::format("expected a frequency >= 0, found {}", d.frequency));
      if (d.kind == "random") {
        if (d.std < 0) Error(path + ".std", fmt::format("expected a std >= 0, found {}", d.std));
        if (!(d.bandwidth > 0))
          Error(path + ".bandwidth",
                fmt::format("expected a bandwidth > 0, found {}", d.bandwidth));
      }
    }
  }

  std::unique_ptr<Plant> MakePlantOrNull() {
    try {
      return MakePlant(s_.plant.type, s_.plant.params);
    } catch (const std::exception&) {
      return nullptr;
    }
  }

  // Type equations: compiling the expressions is the check (every error
  // located at its entry, with the column inside the expression).
  void CheckEquations() {
    // A plant key that could not be read leaves the spec incomplete: its
    // checks would only repeat the reader's error (e.g. every state
    // "without an equation" after a malformed equations map).
    for (std::size_t i = 0; i < parse_issues_; ++i)
      for (const char* key : {"states", "controls", "params", "define", "equations", "units"}) {
        const std::string path = std::string("plant.") + key;
        const std::string& at = (*issues_)[i].path;
        if (at == path || at.rfind(path + ".", 0) == 0 || at.rfind(path + "[", 0) == 0) return;
      }
    try {
      const EquationsPlant plant(ToEquationsSpec(s_.plant));
      nx_ = plant.num_states();
      nu_ = plant.num_controls();
      state_names_ = plant.state_names();
      control_names_ = plant.control_names();
    } catch (const EquationsError& e) {
      Error(EquationsErrorPath(e), EquationsErrorMessage(e));
    }
  }

  void CheckSimulation() {
    const SimulationSpec& sim = s_.simulation;
    if (!s_.trajopt && !(sim.t_end > sim.t0))
      Error("simulation.t_end",
            fmt::format("expected t_end > t0 = {}, found {}", sim.t0, sim.t_end));
    Tolerance("simulation.rtol", sim.rtol);
    Tolerance("simulation.atol", sim.atol);
    CheckTimeWindow();
    if (sim.max_step < 0)
      Error("simulation.max_step", fmt::format("expected >= 0, found {}", sim.max_step));
    if (sim.wall_time_budget < 0)
      Error("simulation.wall_time_budget",
            fmt::format("expected >= 0, found {}", sim.wall_time_budget));
    if (sim.seed < 0) Error("simulation.seed", fmt::format("expected >= 0, found {}", sim.seed));
    if (s_.output.dt < 0) Error("output.dt", fmt::format("expected >= 0, found {}", s_.output.dt));
    CheckRows();
  }

  // --- limits of time windows and of what a run will cost ----------------

  // The simulated window [t0, t_end]. A run needs t_end > t0 (checked
  // above); for a trajopt, t_end is optional (0: the plan's end) but, when
  // not 0, must lie after t0 (the resolved scenario writes the 0 back).
  void CheckTimeWindow() {
    const SimulationSpec& sim = s_.simulation;
    if (s_.trajopt && sim.t_end != 0 && !(sim.t_end > sim.t0))
      Error("simulation.t_end",
            fmt::format("expected t_end > t0 = {} (or 0: the plan's end), found {}", sim.t0,
                        sim.t_end));
  }

  // The span a run simulates: [t0, t_end], or for a trajopt its replays.
  double SimulatedSpan() const {
    const SimulationSpec& sim = s_.simulation;
    if (!s_.trajopt) return sim.t_end - sim.t0;
    const double t_end = s_.replay.t_end > 0  ? s_.replay.t_end
                         : sim.t_end > sim.t0 ? sim.t_end
                                              : sim.t0 + s_.trajopt->tf;
    return t_end - sim.t0;
  }

  // The key the user wrote that sets the end of SimulatedSpan(): a message
  // names it, never a key that was left out.
  std::string SpanKey() const {
    if (!s_.trajopt) return "simulation.t_end";
    if (s_.replay.t_end > 0) return "replay.t_end";
    if (s_.simulation.t_end > s_.simulation.t0) return "simulation.t_end";
    return "trajopt.tf";
  }

  // The trajectory's rows: one per controller sample and one per output.dt
  // (0.01 s for a continuous controller and for replays without output.dt).
  void CheckRows() {
    const double span = SimulatedSpan();
    if (!(span > 0) || !std::isfinite(span)) return;
    const bool sampled = s_.controller && IsSampled(*s_.controller);
    double output_dt = s_.output.dt;
    if (!(output_dt > 0) && !sampled) output_dt = 0.01;
    if (output_dt > 0 && span / output_dt > ScenarioLimits::kMaxRows)
      Error(s_.output.dt > 0 ? "output.dt" : SpanKey(),
            fmt::format("{:.3g} output rows exceed the limit of {:.0g} (t_end - t0 = {} s "
                        "every {} s)",
                        span / output_dt, ScenarioLimits::kMaxRows, span, output_dt));
    if (s_.simulation.max_step > 0 &&
        span / s_.simulation.max_step > ScenarioLimits::kMaxIntegratorSteps)
      Error("simulation.max_step",
            fmt::format("at least {:.3g} integrator steps (t_end - t0 = {} s, max_step {} s) "
                        "exceed the limit of {:.0g}",
                        span / s_.simulation.max_step, span, s_.simulation.max_step,
                        ScenarioLimits::kMaxIntegratorSteps));
  }

  // Samples of a sampled controller over the run: (t_end - t0) / dt.
  double CheckSamples(const std::string& path, double dt) {
    const double span = s_.simulation.t_end - s_.simulation.t0;
    if (!(span > 0) || !(dt > 0)) return 0.0;
    const double samples = span / dt;
    if (samples > ScenarioLimits::kMaxRows)
      Error(path, fmt::format("{:.3g} controller samples (t_end - t0 = {} s every {} s) exceed "
                              "the limit of {:.0g}",
                              samples, span, dt, ScenarioLimits::kMaxRows));
    return samples;
  }

  // Variables of one NLP, as the transcriptions lay them out
  // (TranscriptionCapabilities::NlpVariables); an unknown method (reported
  // elsewhere) counts as the largest layout.
  double NlpVariables(const std::string& method, int N) const {
    const TranscriptionCapabilities* c = CapabilitiesOf(method);
    return c ? c->NlpVariables(N, nx_, nu_) : (double(N) + 1) * (nx_ + nu_);
  }

  // One solve: RK4 steps per evaluation (N x nh) and the NLP's size.
  void CheckHorizonCost(const std::string& section, const std::string& method, int N, int nh) {
    if (N <= 0 || N > ScenarioLimits::kMaxHorizon) return;  // reported by PositiveInt
    const TranscriptionCapabilities* caps = CapabilitiesOf(method);
    if (caps && caps->rk4_substeps && nh > 0 && nh <= ScenarioLimits::kMaxSubsteps &&
        double(N) * nh > ScenarioLimits::kMaxHorizonSteps)
      Error(section + ".nh", fmt::format("N x nh = {} x {} = {:.3g} RK4 steps per evaluation "
                                         "exceed the limit of {:.0g}",
                                         N, nh, double(N) * nh, ScenarioLimits::kMaxHorizonSteps));
    const double variables = NlpVariables(method, N);
    if (variables > ScenarioLimits::kMaxNlpVariables)
      Error(section + ".N", fmt::format("the NLP would have {:.3g} variables, more than the limit "
                                        "of {:.0g}",
                                        variables, ScenarioLimits::kMaxNlpVariables));
  }

  void CheckTrajoptCost(const TrajoptSpec& t) { CheckHorizonCost("trajopt", t.method, t.N, t.nh); }

  // --- tables ---------------------------------------------------------------

  // A guess table: a first column t with strictly increasing times, at least
  // one row, a column for each of `names`, and no column that names nothing.
  void CheckGuessTable(const std::string& key, const std::string& file,
                       const std::vector<std::string>& names, const char* what) {
    const std::string path = ResolveScenarioPath(s_, file);
    CsvTable table;
    try {
      table = ReadCsvTable(path);
    } catch (const std::exception& e) {
      Error(key, e.what());
      return;
    }
    if (table.header.empty() || table.header[0] != "t") {
      Error(key, fmt::format("{}: expected the first column to be 't', found '{}'", path,
                             table.header.empty() ? "" : table.header[0]));
      return;
    }
    if (table.rows.rows() < 1) {
      Error(key, fmt::format("{}: no data rows (expected at least one)", path));
      return;
    }
    for (Eigen::Index i = 1; i < table.rows.rows(); ++i)
      if (!(table.rows(i, 0) > table.rows(i - 1, 0))) {
        Error(key, fmt::format("{}: times must increase strictly (data row {}: t = {} after {})",
                               path, i + 1, table.rows(i, 0), table.rows(i - 1, 0)));
        break;
      }
    std::vector<std::string> known = state_names_;
    known.insert(known.end(), control_names_.begin(), control_names_.end());
    for (size_t c = 1; c < table.header.size(); ++c)
      if (std::find(known.begin(), known.end(), table.header[c]) == known.end())
        Error(key, fmt::format("{}: unknown column '{}'{}", path, table.header[c],
                               DidYouMean(table.header[c], known)));
    for (const auto& name : names)
      if (std::find(table.header.begin(), table.header.end(), name) == table.header.end())
        Error(key, fmt::format("{}: no column '{}' (a {} guess needs one per {})", path, name, what,
                               what));
  }

  void CheckReference() {
    const ReferenceSpec& r = s_.reference;
    if (r.type == "flatness") {
      reference_has_state_ = reference_has_control_ = true;
      if (!FlatnessReferenceSupports(s_.plant.type))
        Error("reference.type",
              fmt::format("the flatness reference needs plant.type {}, found '{}'",
                          FlatnessPlantType(), s_.plant.type));
      const FlatTrajectorySpec& f = r.trajectory;
      if (f.type == "lemniscate") {
        if (f.tfac == 0) Error("reference.trajectory.tfac", "expected a non-zero number, found 0");
      } else if (f.type == "hover") {
        if (!f.point.is_set || f.point.values.size() != 4)
          Error("reference.trajectory.point", "expected 4 numbers [x, y, z, psi]");
        else if (!f.point.values.allFinite())
          Error("reference.trajectory.point", "expected finite numbers");
      }
    } else if (r.type == "constant") {
      FiniteVector("reference.state", r.state, nx_, "state");
      FiniteVector("reference.control", r.control, nu_, "control");
      reference_has_state_ = r.state.is_set;
      reference_has_control_ = r.control.is_set;
    } else if (r.type == "table") {
      const std::string path = ResolveScenarioPath(s_, r.file);
      try {
        CsvTable table = ReadCsvTable(path);
        if (table.header.empty() || table.header[0] != "t") {
          Error("reference.file", fmt::format("{}: expected the first column to be 't', found '{}'",
                                              path, table.header.empty() ? "" : table.header[0]));
          return;
        }
        if (table.rows.rows() < 1) Error("reference.file", fmt::format("{}: no data rows", path));
        for (Eigen::Index i = 1; i < table.rows.rows(); ++i)
          if (!(table.rows(i, 0) > table.rows(i - 1, 0))) {
            Error("reference.file",
                  fmt::format("{}: times must increase strictly (data row {})", path, i + 1));
            break;
          }
        int states = 0, controls = 0;
        for (size_t c = 1; c < table.header.size(); ++c) {
          const std::string& name = table.header[c];
          const bool is_state =
              std::find(state_names_.begin(), state_names_.end(), name) != state_names_.end();
          const bool is_control =
              std::find(control_names_.begin(), control_names_.end(), name) != control_names_.end();
          states += is_state;
          controls += is_control;
          if (!is_state && !is_control) {
            std::vector<std::string> all = state_names_;
            all.insert(all.end(), control_names_.begin(), control_names_.end());
            Error("reference.file",
                  fmt::format("{}: unknown column '{}'{}", path, name, DidYouMean(name, all)));
          }
        }
        if (states != 0 && states != nx_)
          Error("reference.file", fmt::format("{}: expected all {} state columns or none, found {}",
                                              path, nx_, states));
        if (controls != 0 && controls != nu_)
          Error("reference.file",
                fmt::format("{}: expected all {} control columns or none, found {}", path, nu_,
                            controls));
        reference_has_state_ = states == nx_;
        reference_has_control_ = controls == nu_;
        table_end_ = table.rows.rows() ? table.rows(table.rows.rows() - 1, 0) : 0.0;
        has_table_ = true;
      } catch (const std::exception& e) {
        Error("reference.file", e.what());
      }
    }
  }

  // The controller's own keys: its registration's checks, through the
  // ControllerChecks this validator implements.
  void CheckController(const ControllerSpec& c);

  // Path constraints: each compiled on its own against the model the
  // optimiser uses (the controller's model, or the plant for trajopt), so
  // that every entry's error is reported, located at its key (and the
  // column inside the expression).
  void CheckPathConstraints(const std::string& path, const std::string& method,
                            const std::vector<ConstraintSpec>& list,
                            const std::optional<SoftSpec>& x_soft, const VectorSpec& x_lower,
                            const VectorSpec& x_upper, bool controller) {
    if (x_soft) {
      if (!x_lower.is_set && !x_upper.is_set)
        Error(path + ".x_bounds_soft", "softens nothing: give x_lower and/or x_upper");
      if (!(x_soft->weight > 0))
        Error(path + ".x_bounds_soft.weight",
              fmt::format("expected a number > 0, found {}", x_soft->weight));
    }
    const TranscriptionCapabilities* caps = CapabilitiesOf(method);
    for (std::size_t i = 0; i < list.size(); ++i)
      if (caps && !caps->midpoint_constraints && list[i].at == "knots_and_midpoints")
        Error(fmt::format("{}.constraints[{}].at", path, i),
              method + " has no interval midpoints (at: knots_and_midpoints is " +
                  MethodsWith(&TranscriptionCapabilities::midpoint_constraints) + "'s)");
    if (list.empty()) return;
    std::unique_ptr<Plant> model;
    try {
      model = MakeScenarioPlant(controller ? ControllerModelSpec(s_) : s_.plant);
    } catch (const std::exception&) {
      return;  // the plant's own errors are reported
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const ConstraintSpec& c = list[i];
      const std::string item = fmt::format("{}.constraints[{}]", path, i);
      if (c.expr.empty()) continue;  // reported as missing
      PathConstraintSpec spec;
      spec.expr = c.expr;
      if (c.lower) spec.lower = *c.lower;
      if (c.upper) spec.upper = *c.upper;
      if (c.soft) {
        spec.soft = true;
        spec.weight = c.soft->weight;
        if (!ParsePenalty(c.soft->penalty, &spec.penalty)) continue;  // reported
      }
      try {
        const PathConstraints compiled({spec}, *model);
        // Before any solve: the value at the initial point (x0, t0), with
        // u = 0 for a constraint reading a control when the reference has
        // no control part (with one, the first control is the reference's,
        // not known here, and such a constraint is not checked).
        const Eigen::VectorXd& x0 = s_.plant.x0.values;
        const bool state_only = reference_has_control_;
        if (!s_.plant.x0.from_reference && x0.size() == model->num_states() && x0.allFinite() &&
            !(state_only && compiled.reads_control(0))) {
          const double g = compiled.Values(x0, Eigen::VectorXd(), s_.simulation.t0, state_only)(0);
          if (!std::isfinite(g))
            Error(item + ".expr",
                  fmt::format("'{}' is not finite at the initial point (x0, t0 = {}{}): {}", c.expr,
                              s_.simulation.t0, compiled.reads_control(0) ? ", u = 0" : "",
                              std::isnan(g) ? "nan"
                              : g > 0       ? "inf"
                                            : "-inf"));
        }
      } catch (const PathConstraintError& e) {
        std::string field = e.field();
        if (field == "lower" && !c.lower) field = "";
        Error(field.empty() ? item : item + "." + field,
              e.column() > 0
                  ? fmt::format("column {} of the expression: {}", e.column(), e.message())
                  : e.message());
      }
    }
  }

  void StateBoundsSupported(const std::string& path, const std::string& method,
                            const VectorSpec& lower, const VectorSpec& upper) {
    const TranscriptionCapabilities* c = CapabilitiesOf(method);
    if (c == nullptr || c->state_bounds) return;
    if (lower.is_set)
      Error(path + ".x_lower", method +
                                   " has no state variables, so no state bounds; x_bounds_soft "
                                   "imposes them as soft constraints on the rolled-out states");
    if (upper.is_set)
      Error(path + ".x_upper", method +
                                   " has no state variables, so no state bounds; x_bounds_soft "
                                   "imposes them as soft constraints on the rolled-out states");
  }

  void CheckFhLqr(const std::string& path, const FiniteHorizonLqrSpec& l) {
    Weight(path + ".Q", l.Q, nx_, false, false);
    Weight(path + ".R", l.R, nu_, true, false);
    Weight(path + ".Qf", l.Qf, nx_, false, false);
    Tolerance(path + ".rtol", l.rtol);
    Tolerance(path + ".atol", l.atol);
    CheckFhLqrExtensions(path, l);
  }

  // N (nx x nu, [Q N; N' R] positive semidefinite, R positive definite at
  // every row of the weights table), desired_file (xd, ud), weights_file.
  void CheckFhLqrExtensions(const std::string& path, const FiniteHorizonLqrSpec& l) {
    Eigen::MatrixXd N = Eigen::MatrixXd::Zero(nx_, nu_);
    bool sizes_ok = true;
    if (!l.N.empty()) {
      if (static_cast<int>(l.N.size()) != nx_) {
        Error(path + ".N",
              fmt::format("expected {} rows (one per state), found {}", nx_, l.N.size()));
        sizes_ok = false;
      } else {
        for (int i = 0; i < nx_; ++i) {
          if (l.N[i].size() != nu_) {
            Error(
                fmt::format("{}.N[{}]", path, i),
                fmt::format("expected {} numbers (one per control), found {}", nu_, l.N[i].size()));
            sizes_ok = false;
          } else {
            N.row(i) = l.N[i].transpose();
          }
        }
      }
    }
    const auto weight_ok = [&](const MatrixSpec& m, int n) {
      return m.is_set && (m.form == MatrixSpec::Form::kScalar || m.values.rows() == n);
    };
    if (!sizes_ok || !weight_ok(l.Q, nx_) || !weight_ok(l.R, nu_)) return;
    const Eigen::MatrixXd Q = l.Q.Resolve(nx_), R = l.R.Resolve(nu_);
    std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> weights{{Q, R}};
    if (!l.weights_file.empty())
      CheckWeightsTable(path + ".weights_file", l.weights_file, Q, R, &weights);
    if (!l.desired_file.empty()) CheckDesiredTable(path + ".desired_file", l.desired_file);
    if (l.N.empty()) return;
    for (const auto& [Qt, Rt] : weights) {
      Eigen::MatrixXd W(nx_ + nu_, nx_ + nu_);
      W << 0.5 * (Qt + Qt.transpose()), N, N.transpose(), 0.5 * (Rt + Rt.transpose());
      const double scale = std::max(1.0, W.cwiseAbs().maxCoeff());
      const double lambda_min =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(W).eigenvalues().minCoeff();
      if (lambda_min < -1e-12 * scale) {
        Error(path + ".N", fmt::format("expected [Q N; N' R] positive semidefinite (a convex "
                                       "cost), found smallest eigenvalue {:.6g}",
                                       lambda_min));
        return;
      }
    }
  }

  // A CSV table with a t column of strictly increasing times and one row at
  // least; null (with the error reported) otherwise.
  std::optional<CsvTable> ReadTimeTable(const std::string& key, const std::string& file) {
    const std::string path = ResolveScenarioPath(s_, file);
    CsvTable table;
    try {
      table = ReadCsvTable(path);
    } catch (const std::exception& e) {
      Error(key, e.what());
      return std::nullopt;
    }
    if (table.header.empty() || table.header[0] != "t") {
      Error(key, fmt::format("{}: expected the first column to be 't', found '{}'", path,
                             table.header.empty() ? "" : table.header[0]));
      return std::nullopt;
    }
    if (table.rows.rows() < 1) {
      Error(key, fmt::format("{}: no data rows (expected at least one)", path));
      return std::nullopt;
    }
    for (Eigen::Index i = 1; i < table.rows.rows(); ++i)
      if (!(table.rows(i, 0) > table.rows(i - 1, 0))) {
        Error(key, fmt::format("{}: times must increase strictly (data row {}: t = {} after {})",
                               path, i + 1, table.rows(i, 0), table.rows(i - 1, 0)));
        return std::nullopt;
      }
    return table;
  }

  // desired_file: every state or none, every control or none, not neither.
  void CheckDesiredTable(const std::string& key, const std::string& file) {
    const auto table = ReadTimeTable(key, file);
    if (!table) return;
    const std::string path = ResolveScenarioPath(s_, file);
    std::vector<std::string> known = state_names_;
    known.insert(known.end(), control_names_.begin(), control_names_.end());
    int states = 0, controls = 0;
    for (size_t c = 1; c < table->header.size(); ++c) {
      const std::string& name = table->header[c];
      if (std::find(state_names_.begin(), state_names_.end(), name) != state_names_.end()) ++states;
      else if (std::find(control_names_.begin(), control_names_.end(), name) !=
               control_names_.end())
        ++controls;
      else
        Error(key, fmt::format("{}: unknown column '{}'{}", path, name, DidYouMean(name, known)));
    }
    if ((states != 0 && states != nx_) || (controls != 0 && controls != nu_) ||
        states + controls == 0)
      Error(key, fmt::format("{}: expected every state column or none and every control column "
                             "or none (not neither), found {} of {} states and {} of {} controls",
                             path, states, nx_, controls, nu_));
  }

  // weights_file: Q_<state> >= 0 and R_<control> columns; at every row Q
  // positive semidefinite and R positive definite (then so are the linear
  // interpolants between rows); the rows' (Q, R) are appended to `weights`.
  void CheckWeightsTable(const std::string& key, const std::string& file, const Eigen::MatrixXd& Q,
                         const Eigen::MatrixXd& R,
                         std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>>* weights) {
    const auto table = ReadTimeTable(key, file);
    if (!table) return;
    const std::string path = ResolveScenarioPath(s_, file);
    std::vector<std::string> known;
    for (const auto& n : state_names_) known.push_back("Q_" + n);
    for (const auto& n : control_names_) known.push_back("R_" + n);
    std::vector<std::pair<int, size_t>> q, r;  // (index, column)
    for (size_t c = 1; c < table->header.size(); ++c) {
      const auto it = std::find(known.begin(), known.end(), table->header[c]);
      if (it == known.end()) {
        Error(key, fmt::format("{}: unknown column '{}'{}; expected Q_<state> or R_<control>", path,
                               table->header[c], DidYouMean(table->header[c], known)));
        return;
      }
      const int i = static_cast<int>(it - known.begin());
      if (i < nx_) q.push_back({i, c});
      else r.push_back({i - nx_, c});
    }
    for (Eigen::Index k = 0; k < table->rows.rows(); ++k) {
      Eigen::MatrixXd Qk = Q, Rk = R;
      for (const auto& [i, c] : q) Qk(i, i) = table->rows(k, c);
      for (const auto& [j, c] : r) Rk(j, j) = table->rows(k, c);
      const double lq = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (Qk + Qk.transpose()))
                            .eigenvalues()
                            .minCoeff();
      const double lr = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (Rk + Rk.transpose()))
                            .eigenvalues()
                            .minCoeff();
      if (lq < -1e-12 * std::max(1.0, Qk.cwiseAbs().maxCoeff()) ||
          !(lr > 1e-12 * std::max(1.0, Rk.cwiseAbs().maxCoeff()))) {
        Error(key, fmt::format("{}: data row {} (t = {}): expected Q positive semidefinite and R "
                               "positive definite, found smallest eigenvalues {:.6g} and {:.6g}",
                               path, k + 1, table->rows(k, 0), lq, lr));
        return;
      }
      weights->push_back({Qk, Rk});
    }
  }

  void CheckGuess(const std::string& path, const GuessSpec& g, int n, const char* what) {
    if (g.type == "waypoints") {
      if (g.times.size() != g.values.size())
        Error(path + ".values", fmt::format("expected one vector per time ({}), found {}",
                                            g.times.size(), g.values.size()));
      for (size_t i = 1; i < g.times.size(); ++i)
        if (!(g.times[i] > g.times[i - 1])) {
          Error(path + ".times", "expected strictly increasing times");
          break;
        }
      for (size_t i = 0; i < g.values.size(); ++i)
        if (g.values[i].size() != n)
          Error(fmt::format("{}.values[{}]", path, i),
                fmt::format("expected {} numbers (one per {}), found {}", n, what,
                            g.values[i].size()));
    } else if (g.type == "constant") {
      FiniteVector(path + ".value", g.value, n, what);
    } else if (g.type == "table") {
      CheckGuessTable(path + ".file", g.file,
                      std::string(what) == "state" ? state_names_ : control_names_, what);
    }
  }

  void CheckTrajopt(const TrajoptSpec& t) {
    PositiveInt("trajopt.N", t.N, ScenarioLimits::kMaxHorizon);
    Positive("trajopt.tf", t.tf);
    PositiveInt("trajopt.nh", t.nh, ScenarioLimits::kMaxSubsteps);
    Weight("trajopt.Q", t.Q, nx_, false, false);
    Weight("trajopt.QN", t.QN, nx_, false, false);
    Weight("trajopt.R", t.R, nu_, true, false);
    Bounds("trajopt.x_lower", t.x_lower, "trajopt.x_upper", t.x_upper, nx_, "state");
    Bounds("trajopt.u_lower", t.u_lower, "trajopt.u_upper", t.u_upper, nu_, "control");
    FiniteVector("trajopt.x_goal", t.x_goal, nx_, "state");
    FiniteVector("trajopt.u_goal", t.u_goal, nu_, "control");
    if (!t.x_bounds_soft) StateBoundsSupported("trajopt", t.method, t.x_lower, t.x_upper);
    Weight("trajopt.R_du", t.R_du, nu_, false, false);
    CheckPathConstraints("trajopt", t.method, t.constraints, t.x_bounds_soft, t.x_lower, t.x_upper,
                         false);
    CheckGuess("trajopt.state_guess", t.state_guess, nx_, "state");
    CheckGuess("trajopt.control_guess", t.control_guess, nu_, "control");
    if (t.state_guess.type == "line" && !t.x_goal.is_set)
      Error("trajopt.state_guess.type", "a line guess needs trajopt.x_goal");
    if (t.solver == "sqp") {
      const TranscriptionCapabilities* caps = CapabilitiesOf(t.method);
      if (caps && !caps->sqp)
        Error("trajopt.solver",
              fmt::format("solver sqp supports method {} only, found method {}; use solver: ipopt",
                          MethodsWith(&TranscriptionCapabilities::sqp), t.method));
      if (!t.constraints.empty())
        Error("trajopt.constraints",
              "path constraints are not supported by solver sqp; use solver: ipopt");
      if (t.x_bounds_soft)
        Error("trajopt.x_bounds_soft",
              "soft state bounds are not supported by solver sqp; use solver: ipopt");
      if (t.R_du.is_set)
        Error("trajopt.R_du",
              "the control-rate weight is not supported by solver sqp; use solver: ipopt");
      if (t.sqp.rti)
        Error("trajopt.sqp.rti",
              "real-time iterations are a controller's; a trajopt converges "
              "(set rti: false)");
      PositiveInt("trajopt.sqp.max_iter", t.sqp.max_iter, 100000);
      PositiveInt("trajopt.sqp.qp_max_iter", t.sqp.qp_max_iter, 100000);
      if (!(t.sqp.tol > 0) || !std::isfinite(t.sqp.tol))
        Error("trajopt.sqp.tol", fmt::format("expected a finite number > 0, found {}", t.sqp.tol));
      if (!(t.sqp.qp_tol > 0) || !std::isfinite(t.sqp.qp_tol))
        Error("trajopt.sqp.qp_tol",
              fmt::format("expected a finite number > 0, found {}", t.sqp.qp_tol));
    } else {
      Ipopt("trajopt.ipopt", t.ipopt);
    }
    CheckTrajoptCost(t);
    CheckFhLqr("replay.lqr", s_.replay.lqr);
    if (s_.replay.t_end < 0) Error("replay.t_end", "expected >= 0");
    // A replay window that ends before the plan does would replay part of
    // it and compare that with the goal: refuse it (0 = the plan's end).
    const double plan_end = s_.simulation.t0 + t.tf;
    if (t.tf > 0 && s_.replay.t_end > 0 && s_.replay.t_end < plan_end - 1e-12)
      Error("replay.t_end",
            fmt::format("expected at least the plan's end t0 + tf = {} (or 0: the plan's end), "
                        "found {}",
                        plan_end, s_.replay.t_end));
  }

  // The Riccati window [t0, tf] of a finite-horizon LQR controller: tf = 0
  // means the run's end; any other tf must lie after t0, and the window must
  // end after it starts.
  void CheckFhLqrWindow(const std::string& path, const FiniteHorizonLqrSpec& l) {
    if (l.tf < 0) {
      Error(path + ".tf", fmt::format("expected >= 0 (0: the run's end), found {}", l.tf));
      return;
    }
    if (l.tf != 0 && !(l.tf > l.t0)) {
      Error(path + ".tf",
            fmt::format("expected tf > t0 = {} (or 0: the run's end), found {}", l.t0, l.tf));
      return;
    }
    if (l.tf == 0 && !(s_.simulation.t_end > l.t0))
      Error(path + ".t0", fmt::format("expected t0 before the run's end t_end = {} (the window "
                                      "[t0, t_end] is empty), found {}",
                                      s_.simulation.t_end, l.t0));
  }

  const Scenario& s_;
  const ScenarioMarks& marks_;
  std::vector<ScenarioIssue>* issues_;
  std::size_t parse_issues_;  // issues_[0, parse_issues_) come from reading
  int nx_ = 0, nu_ = 0;
  std::vector<std::string> state_names_, control_names_;
  bool reference_has_state_ = false, reference_has_control_ = false;
  bool has_table_ = false;
  double table_end_ = 0.0;
};

// What a controller's registration may ask (scenario/controller_checks.h).
class CheckerControllerChecks final : public ControllerChecks {
 public:
  explicit CheckerControllerChecks(Checker* c) : c_(c) {}
  const Scenario& scenario() const override { return c_->s_; }
  int nx() const override { return c_->nx_; }
  int nu() const override { return c_->nu_; }
  bool reference_has_state() const override { return c_->reference_has_state_; }
  bool reference_has_control() const override { return c_->reference_has_control_; }
  std::optional<double> reference_table_end() const override {
    return c_->has_table_ ? std::optional<double>(c_->table_end_) : std::nullopt;
  }
  void Error(const std::string& path, const std::string& message) override {
    c_->Error(path, message);
  }
  void Positive(const std::string& path, double v) override { c_->Positive(path, v); }
  void PositiveInt(const std::string& path, int v, int max) override {
    c_->PositiveInt(path, v, max);
  }
  void FiniteVector(const std::string& path, const VectorSpec& v, int n,
                    const char* what) override {
    c_->FiniteVector(path, v, n, what);
  }
  void Bounds(const std::string& lower_path, const VectorSpec& lower, const std::string& upper_path,
              const VectorSpec& upper, int n, const char* what) override {
    c_->Bounds(lower_path, lower, upper_path, upper, n, what);
  }
  void Weight(const std::string& path, const MatrixSpec& m, int n, bool definite,
              bool required) override {
    c_->Weight(path, m, n, definite, required);
  }
  void Tolerance(const std::string& path, double v) override { c_->Tolerance(path, v); }
  void Ipopt(const std::string& path, const IpoptSpec& spec) override { c_->Ipopt(path, spec); }
  double CheckSamples(const std::string& path, double dt) override {
    return c_->CheckSamples(path, dt);
  }
  void StateBoundsSupported(const std::string& section, const std::string& method,
                            const VectorSpec& lower, const VectorSpec& upper) override {
    c_->StateBoundsSupported(section, method, lower, upper);
  }
  void PathConstraints(const std::string& section, const std::string& method,
                       const std::vector<ConstraintSpec>& list,
                       const std::optional<SoftSpec>& x_soft, const VectorSpec& x_lower,
                       const VectorSpec& x_upper) override {
    c_->CheckPathConstraints(section, method, list, x_soft, x_lower, x_upper, true);
  }
  void HorizonCost(const std::string& section, const std::string& method, int N, int nh) override {
    c_->CheckHorizonCost(section, method, N, nh);
  }
  double NlpVariables(const std::string& method, int N) const override {
    return c_->NlpVariables(method, N);
  }
  void FiniteHorizonLqr(const std::string& section, const FiniteHorizonLqrSpec& spec) override {
    c_->CheckFhLqr(section, spec);
    c_->CheckFhLqrWindow(section, spec);
  }

 private:
  Checker* c_;
};

void Checker::CheckController(const ControllerSpec& c) {
  const ControllerRegistration* r = FindController(c);
  if (r == nullptr || !r->validate) return;  // an unknown type is reported by the reader
  CheckerControllerChecks checks(this);
  r->validate(c.params, &checks);
}

}  // namespace

void ValidateScenario(const Scenario& scenario, const ScenarioMarks& marks,
                      std::vector<ScenarioIssue>* issues) {
  Checker(scenario, marks, issues).Run();
}

}  // namespace nmpc
