#pragma once
// Builds a Plant from its scenario type name and parameter overrides.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

/// The type names MakePlant accepts, in documentation order.
const std::vector<std::string>& PlantTypeNames();

/// Default parameters of a plant type (empty if the type is unknown).
std::vector<ParameterInfo> DefaultPlantParameters(const std::string& type);

/// Throws std::invalid_argument for an unknown type or parameter name.
std::unique_ptr<Plant> MakePlant(const std::string& type,
                                 const std::map<std::string, double>& overrides = {});

}  // namespace nmpc
