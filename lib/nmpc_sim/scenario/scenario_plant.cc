#include "nmpc_sim/scenario/scenario_plant.h"

#include <algorithm>

#include "nmpc_sim/expr/parser.h"
#include "nmpc_sim/models/plant_factory.h"

namespace nmpc {

EquationsSpec ToEquationsSpec(const PlantSpec& plant) {
  EquationsSpec spec;
  spec.states = plant.states;
  spec.controls = plant.controls;
  for (const auto& [name, value] : plant.params) spec.params.emplace_back(name, value);
  for (const NamedExpression& e : plant.define) spec.defines.emplace_back(e.name, e.text);
  for (const NamedExpression& e : plant.equations) spec.equations.emplace_back(e.name, e.text);
  if (!plant.units.empty()) {
    spec.state_units.assign(plant.states.size(), "1");
    spec.control_units.assign(plant.controls.size(), "1");
    int index = 0;
    for (const auto& [name, unit] : plant.units) {
      const auto s = std::find(plant.states.begin(), plant.states.end(), name);
      const auto c = std::find(plant.controls.begin(), plant.controls.end(), name);
      if (s != plant.states.end()) {
        spec.state_units[static_cast<std::size_t>(s - plant.states.begin())] = unit;
      } else if (c != plant.controls.end()) {
        spec.control_units[static_cast<std::size_t>(c - plant.controls.begin())] = unit;
      } else {
        std::vector<std::string> names = plant.states;
        names.insert(names.end(), plant.controls.begin(), plant.controls.end());
        const std::string close = expr::ClosestName(name, names);
        throw EquationsError("units", index, name, 0,
                             "'" + name + "' is neither a state nor a control" +
                                 (close.empty() ? "" : " (did you mean '" + close + "'?)"));
      }
      ++index;
    }
  }
  return spec;
}

std::unique_ptr<Plant> MakeScenarioPlant(const PlantSpec& plant) {
  if (IsEquationsPlantType(plant.type))
    return std::make_unique<EquationsPlant>(ToEquationsSpec(plant));
  return MakePlant(plant.type, plant.params);
}

std::string EquationsErrorPath(const EquationsError& error) {
  std::string section = "plant." + error.section();
  if (error.key().empty()) return section;
  if (error.section() == "states" || error.section() == "controls")
    return section + "[" + std::to_string(error.index()) + "]";
  return section + "." + error.key();
}

std::string EquationsErrorMessage(const EquationsError& error) {
  if (error.column() > 0)
    return "column " + std::to_string(error.column()) + " of the expression: " + error.message();
  return error.message();
}

PlantSpec ControllerModelSpec(const Scenario& scenario) {
  if (!scenario.controller || !scenario.controller->model) return scenario.plant;
  const PlantSpec& model = *scenario.controller->model;
  if (!model.type.empty()) return model;
  PlantSpec spec = scenario.plant;
  for (const auto& [name, value] : model.params) spec.params[name] = value;
  return spec;
}

}  // namespace nmpc
