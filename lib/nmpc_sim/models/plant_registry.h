#pragma once
// The plant registry: the one list of the compiled plants a scenario's
// `plant.type` can name. Everything that needs to know which plants exist
// -- the scenario's choice list, `nmpc-sim keys`, docs/scenarios.md, the
// parameter checks, the factory, the derivative-test factory -- reads it;
// a new compiled plant is its model header plus one line in
// plant_registry.cc (or, from a program linking the library, one
// RegisterPlant call before scenarios are read: examples/custom_plant).
//
// A registration carries the plant's name, a one-line description, its
// default parameters (with their units and ranges) and a factory taking
// parameter overrides. Singular sets come with the plant itself
// (Plant::SingularityMargin), and a compiled plant's evaluation workspace
// with AutoDiffPlant (its tapes: autodiff_plant.h), so the registry and a
// Model need no per-plant code for either.
//
// The equations plant (type "equations", models/equations_plant.h) is not
// in this list: it is built from the scenario's own equations.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "nmpc_sim/models/autodiff_plant.h"
#include "nmpc_sim/models/plant.h"

namespace nmpc {

struct PlantRegistration {
  std::string name;         ///< scenario plant.type
  std::string description;  ///< one line, for docs
  std::function<std::vector<ParameterInfo>()> default_parameters;
  /// Throws std::invalid_argument for an unknown parameter or a value out of range.
  std::function<std::unique_ptr<Plant>(const std::map<std::string, double>&)> make;
};

/// The registration of a compiled plant written as a Model for
/// AutoDiffPlant (autodiff_plant.h lists what a Model provides).
template <typename Model>
PlantRegistration CompiledPlant(std::string description) {
  PlantRegistration r;
  r.name = Model::TypeName();
  r.description = std::move(description);
  r.default_parameters = [] { return Model::Describe(typename Model::Parameters()); };
  r.make = [](const std::map<std::string, double>& overrides) -> std::unique_ptr<Plant> {
    typename Model::Parameters p;
    for (const auto& [name, value] : overrides)
      if (!Model::Assign(name, value, &p))
        throw std::invalid_argument(
            fmt::format("unknown parameter '{}' for plant '{}'", name, Model::TypeName()));
    for (const ParameterInfo& info : Model::Describe(p))
      if (!info.Admits(info.value))
        throw std::invalid_argument(
            fmt::format("plant '{}': parameter {} ({}) must be {}, found {}", Model::TypeName(),
                        info.name, info.description, info.RangeText(), info.value));
    return std::make_unique<AutoDiffPlant<Model>>(p);
  };
  return r;
}

/// Every registered plant: the built-in ones in documentation order, then
/// those added by RegisterPlant, in the order added.
std::vector<PlantRegistration> RegisteredPlants();

/// The registration named `name`, or nullptr.
const PlantRegistration* FindPlant(const std::string& name);

/// Adds a plant (a program's own; call before reading scenarios). Throws
/// std::invalid_argument if the name is taken, empty, or "equations".
/// Thread-safe; registrations live until the program ends.
void RegisterPlant(PlantRegistration registration);

}  // namespace nmpc
