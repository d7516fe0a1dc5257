#pragma once
// Builds a Plant from its scenario type name and parameter overrides, from
// the plant registry (plant_registry.h).

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

/// The type names MakePlant accepts (the registry's), in documentation order.
std::vector<std::string> PlantTypeNames();

/// Every value plant.type may take: the registered plants, then the
/// equations plant's type (models/equations_plant.h).
std::vector<std::string> ScenarioPlantTypes();
/// The type names the equations plant (written in the scenario).
bool IsEquationsPlantType(const std::string& type);

/// Default parameters of a plant type (empty if the type is unknown).
std::vector<ParameterInfo> DefaultPlantParameters(const std::string& type);

/// Throws std::invalid_argument for an unknown type or parameter name.
std::unique_ptr<Plant> MakePlant(const std::string& type,
                                 const std::map<std::string, double>& overrides = {});

}  // namespace nmpc
