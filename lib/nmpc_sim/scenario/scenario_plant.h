#pragma once
// The plant a scenario's plant section describes: a built-in type with
// parameter overrides (models/plant_factory.h), or type `equations`, whose
// right-hand side is written in the scenario (models/equations_plant.h):
// states, controls, params (the constants' values), define, equations and
// units {name: unit} (every unnamed one is "1").

#include <memory>
#include <string>

#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

/// Throws std::invalid_argument (EquationsError for an equations plant).
std::unique_ptr<Plant> MakeScenarioPlant(const PlantSpec& plant);

/// The plant section of the controller's internal model: the plant's own
/// when the controller has no `model`; the plant's with `model.params`
/// overriding its parameters when the model names no type; the model as
/// written (a plant of its own) when it does.
PlantSpec ControllerModelSpec(const Scenario& scenario);

/// The EquationsSpec of a plant section of type equations; throws
/// EquationsError for a units entry that names neither a state nor a control.
EquationsSpec ToEquationsSpec(const PlantSpec& plant);

/// The scenario key path an EquationsError is about: plant.states[i],
/// plant.define.<name>, plant.equations.<state>, plant.params.<name>,
/// plant.units.<name> (or the section alone).
std::string EquationsErrorPath(const EquationsError& error);

/// The error as a scenario message: "column c of the expression: ..." for an
/// error inside an expression, the message alone otherwise.
std::string EquationsErrorMessage(const EquationsError& error);

}  // namespace nmpc
