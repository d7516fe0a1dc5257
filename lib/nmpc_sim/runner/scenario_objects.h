#pragma once
// Builds the run-time objects a validated scenario describes: the plant, the
// reference, the initial state and the controller. Data flows one way:
// Scenario (validated) -> objects; nothing here reads YAML.

#include <memory>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/references/reference.h"
#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

std::unique_ptr<Plant> BuildPlant(const Scenario& scenario);

/// Null when reference.type is none.
std::shared_ptr<const Reference> BuildReference(const Scenario& scenario, const Plant& plant);

Eigen::VectorXd BuildInitialState(const Scenario& scenario, const Reference* reference);

std::unique_ptr<Controller> BuildController(const Scenario& scenario, const Plant& plant,
                                            std::shared_ptr<const Reference> reference);

}  // namespace nmpc
