#include "nmpc_sim/models/plant_factory.h"

#include <stdexcept>

#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/plant_registry.h"

namespace nmpc {

std::vector<std::string> PlantTypeNames() {
  std::vector<std::string> names;
  for (const PlantRegistration& p : RegisteredPlants()) names.push_back(p.name);
  return names;
}

std::vector<std::string> ScenarioPlantTypes() {
  std::vector<std::string> names = PlantTypeNames();
  names.push_back(EquationsPlant::kTypeName);
  return names;
}

bool IsEquationsPlantType(const std::string& type) { return type == EquationsPlant::kTypeName; }

std::vector<ParameterInfo> DefaultPlantParameters(const std::string& type) {
  const PlantRegistration* p = FindPlant(type);
  return p ? p->default_parameters() : std::vector<ParameterInfo>{};
}

std::unique_ptr<Plant> MakePlant(const std::string& type,
                                 const std::map<std::string, double>& overrides) {
  const PlantRegistration* p = FindPlant(type);
  if (!p) throw std::invalid_argument("unknown plant type '" + type + "'");
  return p->make(overrides);
}

}  // namespace nmpc
