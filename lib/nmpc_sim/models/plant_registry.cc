#include "nmpc_sim/models/plant_registry.h"

#include <deque>
#include <mutex>
#include <stdexcept>

#include "nmpc_sim/models/acrobot.h"
#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/pendulum.h"
#include "nmpc_sim/models/planar_quadrotor.h"
#include "nmpc_sim/models/quadcopter.h"

namespace nmpc {
namespace {

struct Registry {
  std::mutex mutex;
  // A deque: FindPlant's pointers stay valid while plants are added.
  std::deque<PlantRegistration> plants;
  Registry() {
    // The built-in plants, in documentation order: one line each.
    plants.push_back(CompiledPlant<QuadcopterModel>(
        "quadcopter, Euler angles (ZYX), squared rotor speeds as controls"));
    plants.push_back(CompiledPlant<AcrobotModel>("acrobot: two links, torque at the elbow only"));
    plants.push_back(CompiledPlant<PendulumModel>("damped pendulum with a torque"));
    plants.push_back(CompiledPlant<PlanarQuadrotorModel>("planar quadrotor, two rotor thrusts"));
  }
};

Registry& TheRegistry() {
  static Registry registry;
  return registry;
}

}  // namespace

std::vector<PlantRegistration> RegisteredPlants() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return {r.plants.begin(), r.plants.end()};
}

const PlantRegistration* FindPlant(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const PlantRegistration& p : r.plants)
    if (p.name == name) return &p;
  return nullptr;
}

void RegisterPlant(PlantRegistration registration) {
  if (registration.name.empty() || registration.name == EquationsPlant::kTypeName)
    throw std::invalid_argument("RegisterPlant: the name '" + registration.name + "' is reserved");
  if (!registration.make || !registration.default_parameters)
    throw std::invalid_argument("RegisterPlant: '" + registration.name + "' has no factory");
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const PlantRegistration& p : r.plants)
    if (p.name == registration.name)
      throw std::invalid_argument("RegisterPlant: a plant named '" + registration.name +
                                  "' is registered already");
  r.plants.push_back(std::move(registration));
}

}  // namespace nmpc
