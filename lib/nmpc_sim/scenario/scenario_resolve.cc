#include "nmpc_sim/scenario/scenario_resolve.h"

#include <filesystem>
#include <system_error>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/scenario_validate.h"

namespace nmpc {
namespace {

std::string Absolute(const Scenario& scenario, const std::string& path) {
  if (path.empty()) return path;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p = fs::absolute(ResolveScenarioPath(scenario, path), ec);
  return ec ? path : p.lexically_normal().string();
}

}  // namespace

Scenario ResolvedForRerun(const Scenario& scenario) {
  Scenario s = scenario;
  if (s.reference.type == "table") s.reference.file = Absolute(scenario, s.reference.file);
  if (s.controller) {
    const ControllerRegistration* r = FindController(*s.controller);
    if (r && r->absolute_files)
      r->absolute_files(&s.controller->params,
                        [&](const std::string& path) { return Absolute(scenario, path); });
  }
  if (s.trajopt) {
    for (GuessSpec* g : {&s.trajopt->state_guess, &s.trajopt->control_guess})
      if (g->type == "table") g->file = Absolute(scenario, g->file);
  }
  for (const ParameterInfo& p : DefaultPlantParameters(s.plant.type))
    s.plant.params.emplace(p.name, p.value);  // keeps the overrides
  if (s.controller && s.controller->model && !s.controller->model->type.empty())
    for (const ParameterInfo& p : DefaultPlantParameters(s.controller->model->type))
      s.controller->model->params.emplace(p.name, p.value);
  return s;
}

}  // namespace nmpc
