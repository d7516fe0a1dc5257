#include "nmpc_sim/runner/scenario_objects.h"

#include <stdexcept>

#include "nmpc_sim/controllers/constant_controller.h"
#include "nmpc_sim/controllers/open_loop_controller.h"
#include "nmpc_sim/models/autodiff_plant.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/models/quadcopter.h"
#include "nmpc_sim/references/constant_reference.h"
#include "nmpc_sim/references/flatness_reference.h"
#include "nmpc_sim/references/table_reference.h"
#include "nmpc_sim/scenario/scenario_validate.h"

namespace nmpc {

std::unique_ptr<Plant> BuildPlant(const Scenario& scenario) {
  return MakePlant(scenario.plant.type, scenario.plant.params);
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
  if (r.type == "table") {
    const CsvTable table = ReadCsvTable(ResolveScenarioPath(scenario, r.file));
    const Eigen::Index K = table.rows.rows();
    Eigen::MatrixXd states(K, nx), controls(K, nu);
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
    return std::make_shared<TableReference>(nx, nu, table.rows.col(0),
                                            found_states ? states : Eigen::MatrixXd(),
                                            found_controls ? controls : Eigen::MatrixXd());
  }
  throw std::invalid_argument("unknown reference type '" + r.type + "'");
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

std::unique_ptr<Controller> BuildController(const Scenario& scenario, const Plant& plant,
                                            std::shared_ptr<const Reference> reference) {
  if (!scenario.controller) throw std::invalid_argument("the scenario has no controller");
  const ControllerSpec& c = *scenario.controller;
  const int nu = plant.num_controls();
  if (c.type == "constant") return std::make_unique<ConstantController>(c.u.Resolve(nu, 0.0));
  if (c.type == "open_loop") {
    if (!reference || !reference->has_control())
      throw std::invalid_argument("open_loop needs a reference with controls");
    return std::make_unique<OpenLoopController>(reference);
  }
  throw std::invalid_argument("controller type '" + c.type + "' is not available in this build");
}

}  // namespace nmpc
