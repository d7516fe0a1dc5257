#include "nmpc_sim/runner/scenario_objects.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "nmpc_sim/controllers/finite_horizon_lqr_controller.h"
#include "nmpc_sim/models/autodiff_plant.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/models/quadcopter.h"
#include "nmpc_sim/references/constant_reference.h"
#include "nmpc_sim/references/flatness_reference.h"
#include "nmpc_sim/references/table_reference.h"
#include "nmpc_sim/runner/solver_options.h"
#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/scenario_plant.h"
#include "nmpc_sim/scenario/scenario_validate.h"
#include "nmpc_sim/simulation/random_stream.h"

namespace nmpc {

std::unique_ptr<Plant> BuildPlant(const Scenario& scenario) {
  return MakeScenarioPlant(scenario.plant);
}

std::shared_ptr<const DisturbedPlant> BuildDisturbedPlant(const Scenario& scenario,
                                                          std::shared_ptr<const Plant> plant) {
  if (scenario.disturbances.empty()) return nullptr;
  std::vector<Disturbance> disturbances;
  for (size_t i = 0; i < scenario.disturbances.size(); ++i) {
    const DisturbanceSpec& spec = scenario.disturbances[i];
    Disturbance d;
    if (!FindDisturbanceTarget(spec.on, plant->state_names(), plant->control_names(), &d))
      throw std::invalid_argument("disturbances[" + std::to_string(i) +
                                  "].on: no state or control '" + spec.on + "'");
    d.value = spec.value;
    d.at = spec.at;
    d.amplitude = spec.amplitude;
    d.frequency = spec.frequency;
    d.phase = spec.phase;
    d.std = spec.std;
    d.bandwidth = spec.bandwidth;
    if (spec.kind == "constant") {
      d.kind = Disturbance::Kind::kConstant;
    } else if (spec.kind == "step") {
      d.kind = Disturbance::Kind::kStep;
    } else if (spec.kind == "sinusoid") {
      d.kind = Disturbance::Kind::kSinusoid;
    } else if (spec.kind == "random") {
      d.kind = Disturbance::Kind::kRandom;
      RandomStream stream(static_cast<std::uint64_t>(scenario.simulation.seed),
                          "disturbances[" + std::to_string(i) + "]");
      d.MakeRandomComponents(&stream);
    } else {
      throw std::invalid_argument("unknown disturbance kind '" + spec.kind + "'");
    }
    disturbances.push_back(std::move(d));
  }
  return std::make_shared<DisturbedPlant>(std::move(plant), std::move(disturbances));
}

std::unique_ptr<Plant> BuildControllerModel(const Scenario& scenario) {
  return MakeScenarioPlant(ControllerModelSpec(scenario));
}

std::shared_ptr<const Reference> BuildReference(const Scenario& scenario, const Plant& plant) {
  const ReferenceSpec& r = scenario.reference;
  const int nx = plant.num_states(), nu = plant.num_controls();
  if (r.type == "none" || r.type.empty()) return nullptr;
  if (r.type == "flatness") {
    const auto* quad = dynamic_cast<const AutoDiffPlant<QuadcopterModel>*>(&plant);
    if (!quad) throw std::invalid_argument("the flatness reference needs the quadcopter plant");
    const FlatTrajectorySpec& f = r.trajectory;
    std::unique_ptr<FlatOutputTrajectory> trajectory;
    if (f.type == "lemniscate") {
      trajectory = MakeLemniscate({f.tfac, f.amplitude, f.altitude});
    } else if (f.type == "circle") {
      trajectory = MakeCircle({f.radius, f.omega, f.altitude});
    } else {
      HoverOptions h;
      h.point = f.point.values;
      trajectory = MakeHover(h);
    }
    return std::make_shared<FlatnessReference>(std::move(trajectory), quad->model_parameters());
  }
  if (r.type == "constant") {
    std::optional<Eigen::VectorXd> x, u;
    if (r.state.is_set) x = r.state.Resolve(nx, 0.0);
    if (r.control.is_set) u = r.control.Resolve(nu, 0.0);
    return std::make_shared<ConstantReference>(nx, nu, x, u);
  }
  if (r.type == "table") return MakeTableReference(ResolveScenarioPath(scenario, r.file), plant);
  throw std::invalid_argument("unknown reference type '" + r.type + "'");
}

std::shared_ptr<const Reference> MakeTableReference(const std::string& file, const Plant& plant) {
  const int nx = plant.num_states(), nu = plant.num_controls();
  const CsvTable table = ReadCsvTable(file);
  const Eigen::Index K = table.rows.rows();
  // Zero-filled, and every column counted: a column the table lacks must
  // never leave an uninitialised value in the reference (the validator
  // refuses such a table; this keeps the library safe without it).
  Eigen::MatrixXd states = Eigen::MatrixXd::Zero(K, nx), controls = Eigen::MatrixXd::Zero(K, nu);
  int found_states = 0, found_controls = 0;
  for (size_t c = 1; c < table.header.size(); ++c) {
    for (int i = 0; i < nx; ++i)
      if (plant.state_names()[i] == table.header[c]) {
        states.col(i) = table.rows.col(c);
        ++found_states;
      }
    for (int j = 0; j < nu; ++j)
      if (plant.control_names()[j] == table.header[c]) {
        controls.col(j) = table.rows.col(c);
        ++found_controls;
      }
  }
  if ((found_states != 0 && found_states != nx) || (found_controls != 0 && found_controls != nu))
    throw std::invalid_argument(file +
                                ": expected all state columns or none and all control "
                                "columns or none");
  return std::make_shared<TableReference>(nx, nu, table.rows.col(0),
                                          found_states ? states : Eigen::MatrixXd(),
                                          found_controls ? controls : Eigen::MatrixXd());
}

namespace {

// Linear in t between the rows, held beyond the first and last.
double Interpolate(const Eigen::VectorXd& times, const Eigen::VectorXd& values, double t) {
  const Eigen::Index K = times.size();
  if (K == 1 || !(t > times(0))) return values(0);
  if (t >= times(K - 1)) return values(K - 1);
  const Eigen::Index k = std::upper_bound(times.data(), times.data() + K, t) - times.data() - 1;
  const double r = (t - times(k)) / (times(k + 1) - times(k));
  return (1 - r) * values(k) + r * values(k + 1);
}

// `base` with the diagonal entries of `entries` (index, values over `times`) scheduled.
TimeVaryingMatrix DiagonalSchedule(Eigen::MatrixXd base, Eigen::VectorXd times,
                                   std::vector<std::pair<int, Eigen::VectorXd>> entries) {
  if (entries.empty()) return FiniteHorizonLqrProblem::Constant(base);
  return
      [base = std::move(base), times = std::move(times), entries = std::move(entries)](double t) {
        Eigen::MatrixXd M = base;
        for (const auto& [i, values] : entries) M(i, i) = Interpolate(times, values, t);
        return M;
      };
}

}  // namespace

void ScheduleWeights(const std::string& file, const Plant& plant, FiniteHorizonLqrProblem* problem,
                     const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const CsvTable table = ReadCsvTable(file);
  if (table.header.empty() || table.header[0] != "t" || table.rows.rows() < 1)
    throw std::invalid_argument(file + ": expected a t column and at least one row");
  const Eigen::VectorXd times = table.rows.col(0);
  std::vector<std::pair<int, Eigen::VectorXd>> q, r;
  for (size_t c = 1; c < table.header.size(); ++c) {
    bool known = false;
    for (int i = 0; i < plant.num_states(); ++i)
      if (table.header[c] == "Q_" + plant.state_names()[i]) {
        q.push_back({i, table.rows.col(c)});
        known = true;
      }
    for (int j = 0; j < plant.num_controls(); ++j)
      if (table.header[c] == "R_" + plant.control_names()[j]) {
        r.push_back({j, table.rows.col(c)});
        known = true;
      }
    if (!known) throw std::invalid_argument(file + ": unknown column '" + table.header[c] + "'");
  }
  problem->Q = DiagonalSchedule(Q, times, std::move(q));
  problem->R = DiagonalSchedule(R, times, std::move(r));
}

Eigen::VectorXd BuildInitialState(const Scenario& scenario, const Reference* reference) {
  if (scenario.plant.x0.from_reference) {
    if (!reference || !reference->has_state())
      throw std::invalid_argument("plant.x0: reference needs a reference with states");
    Eigen::VectorXd x0;
    reference->State(scenario.simulation.t0, &x0);
    return x0;
  }
  return scenario.plant.x0.values;
}

NominalTrajectory NominalFromReference(const Reference& reference, const Plant& plant, double t0,
                                       double tf, NominalInterpolation interpolation) {
  // Knots every 10 ms; the knot derivatives of the cubic interpolant are
  // f(x_ref, u_ref), exact for a dynamically consistent reference (flatness).
  const int K = std::max(1, static_cast<int>(std::ceil((tf - t0) / 0.01 - 1e-9)));
  Eigen::VectorXd times(K + 1);
  Eigen::MatrixXd states(K + 1, plant.num_states()), controls(K + 1, plant.num_controls());
  Eigen::VectorXd x, u;
  for (int k = 0; k <= K; ++k) {
    times(k) = t0 + (tf - t0) * k / K;
    reference.State(times(k), &x);
    reference.Control(times(k), &u);
    states.row(k) = x.transpose();
    controls.row(k) = u.transpose();
  }
  if (interpolation == NominalInterpolation::kCubic)
    return NominalTrajectory::FromCollocation(plant, times, states, controls);
  return NominalTrajectory(times, states, controls, interpolation);
}

ControlBounds MakeControlBounds(const VectorSpec& lower, const VectorSpec& upper, int nu) {
  ControlBounds bounds;
  if (!lower.is_set && !upper.is_set) return bounds;
  bounds.lower = lower.is_set ? lower.Resolve(nu, 0.0) : Eigen::VectorXd::Constant(nu, -INFINITY);
  bounds.upper = upper.is_set ? upper.Resolve(nu, 0.0) : Eigen::VectorXd::Constant(nu, INFINITY);
  return bounds;
}

std::unique_ptr<Controller> MakeFiniteHorizonLqr(std::shared_ptr<const Plant> plant,
                                                 std::shared_ptr<const NominalTrajectory> nominal,
                                                 const FiniteHorizonLqrSpec& spec, double t0,
                                                 double tf, const ControlBounds& bounds,
                                                 const Scenario* scenario) {
  const int nx = plant->num_states(), nu = plant->num_controls();
  FiniteHorizonLqrProblem problem;
  problem.t0 = t0;
  problem.tf = tf;
  problem.nominal = std::move(nominal);
  problem.Q = FiniteHorizonLqrProblem::Constant(spec.Q.Resolve(nx));
  problem.R = FiniteHorizonLqrProblem::Constant(spec.R.Resolve(nu));
  problem.Qf = spec.Qf.is_set ? spec.Qf.Resolve(nx) : spec.Q.Resolve(nx);
  problem.u_bounds = bounds;
  if (!spec.N.empty()) {
    Eigen::MatrixXd N(nx, nu);
    if (static_cast<int>(spec.N.size()) != nx)
      throw std::invalid_argument("N: expected one row per state");
    for (int i = 0; i < nx; ++i) {
      if (spec.N[i].size() != nu) throw std::invalid_argument("N: expected one number per control");
      N.row(i) = spec.N[i].transpose();
    }
    problem.N = FiniteHorizonLqrProblem::Constant(N);
  }
  if (scenario && !spec.desired_file.empty())
    problem.desired = MakeTableReference(ResolveScenarioPath(*scenario, spec.desired_file), *plant);
  if (scenario && !spec.weights_file.empty())
    ScheduleWeights(ResolveScenarioPath(*scenario, spec.weights_file), *plant, &problem,
                    spec.Q.Resolve(nx), spec.R.Resolve(nu));
  FiniteHorizonLqrOptions options;
  options.relative_tolerance = spec.rtol;
  options.absolute_tolerance = spec.atol;
  return std::make_unique<FiniteHorizonLqrController>(std::move(plant), std::move(problem),
                                                      options);
}

std::unique_ptr<Controller> BuildController(const Scenario& scenario, const Plant& plant,
                                            std::shared_ptr<const Reference> reference) {
  if (!scenario.controller) throw std::invalid_argument("the scenario has no controller");
  const ControllerSpec& c = *scenario.controller;
  const ControllerRegistration* r = FindController(c);
  if (r != nullptr)
    return r->make(c.params, ControllerBuildContext{scenario, plant, std::move(reference)});
  throw std::invalid_argument("controller type '" + c.type + "' is not available in this build");
}

}  // namespace nmpc
