#include "nmpc_sim/models/plant_factory.h"

#include <stdexcept>

#include <fmt/format.h>

#include "nmpc_sim/models/acrobot.h"
#include "nmpc_sim/models/autodiff_plant.h"
#include "nmpc_sim/models/pendulum.h"
#include "nmpc_sim/models/planar_quadrotor.h"
#include "nmpc_sim/models/quadcopter.h"

namespace nmpc {
namespace {

template <typename Model>
std::unique_ptr<Plant> Build(const std::map<std::string, double>& overrides) {
  typename Model::Parameters p;
  for (const auto& [name, value] : overrides) {
    if (!Model::Assign(name, value, &p))
      throw std::invalid_argument("unknown parameter '" + name + "' for plant '" +
                                  Model::TypeName() + "'");
  }
  for (const ParameterInfo& info : Model::Describe(p))
    if (!info.Admits(info.value))
      throw std::invalid_argument(fmt::format("plant '{}': parameter {} ({}) must be {}, found {}",
                                              Model::TypeName(), info.name, info.description,
                                              info.RangeText(), info.value));
  return std::make_unique<AutoDiffPlant<Model>>(p);
}

}  // namespace

const std::vector<std::string>& PlantTypeNames() {
  static const std::vector<std::string> names = {"quadcopter", "acrobot", "pendulum",
                                                 "planar_quadrotor"};
  return names;
}

std::vector<ParameterInfo> DefaultPlantParameters(const std::string& type) {
  if (type == "quadcopter") return QuadcopterModel::Describe({});
  if (type == "acrobot") return AcrobotModel::Describe({});
  if (type == "pendulum") return PendulumModel::Describe({});
  if (type == "planar_quadrotor") return PlanarQuadrotorModel::Describe({});
  return {};
}

std::unique_ptr<Plant> MakePlant(const std::string& type,
                                 const std::map<std::string, double>& overrides) {
  if (type == "quadcopter") return Build<QuadcopterModel>(overrides);
  if (type == "acrobot") return Build<AcrobotModel>(overrides);
  if (type == "pendulum") return Build<PendulumModel>(overrides);
  if (type == "planar_quadrotor") return Build<PlanarQuadrotorModel>(overrides);
  throw std::invalid_argument("unknown plant type '" + type + "'");
}

}  // namespace nmpc
