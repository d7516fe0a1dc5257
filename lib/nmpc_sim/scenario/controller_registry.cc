#include "nmpc_sim/scenario/controller_registry.h"

#include <deque>
#include <mutex>
#include <stdexcept>

#include "nmpc_sim/runner/controllers/constant_entry.h"
#include "nmpc_sim/runner/controllers/finite_horizon_lqr_entry.h"
#include "nmpc_sim/runner/controllers/lqr_entry.h"
#include "nmpc_sim/runner/controllers/nmpc_entry.h"
#include "nmpc_sim/runner/controllers/open_loop_entry.h"

namespace nmpc {
namespace {

struct Registry {
  std::mutex mutex;
  // A deque: FindController's pointers stay valid while controllers are added.
  std::deque<ControllerRegistration> controllers;
  std::size_t built_in = 0;
  Registry() {
    // The built-in controllers, in documentation order: one line each.
    controllers.push_back(ConstantControllerEntry());
    controllers.push_back(OpenLoopControllerEntry());
    controllers.push_back(NmpcControllerEntry());
    controllers.push_back(LqrControllerEntry());
    controllers.push_back(FiniteHorizonLqrControllerEntry());
    built_in = controllers.size();
  }
};

Registry& TheRegistry() {
  static Registry registry;
  return registry;
}

}  // namespace

std::vector<ControllerRegistration> RegisteredControllers() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return {r.controllers.begin(), r.controllers.end()};
}

std::vector<std::string> ControllerTypeNames() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const ControllerRegistration& c : r.controllers) names.push_back(c.name);
  return names;
}

const ControllerRegistration* FindController(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const ControllerRegistration& c : r.controllers)
    if (c.name == name) return &c;
  return nullptr;
}

void RegisterController(ControllerRegistration registration) {
  if (registration.name.empty())
    throw std::invalid_argument("RegisterController: a controller needs a name");
  if (!registration.make_spec || !registration.serialize || !registration.make)
    throw std::invalid_argument("RegisterController: '" + registration.name +
                                "' needs a spec, its keys (serialize) and a builder (make)");
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const ControllerRegistration& c : r.controllers)
    if (c.name == registration.name)
      throw std::invalid_argument("RegisterController: a controller named '" + registration.name +
                                  "' is registered already");
  r.controllers.push_back(std::move(registration));
}

void UnregisterController(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (r.controllers.size() <= r.built_in || r.controllers.back().name != name)
    throw std::invalid_argument("UnregisterController: '" + name +
                                "' is not the controller registered last");
  r.controllers.pop_back();
}

const ControllerRegistration* FindController(const ControllerSpec& spec) {
  const ControllerRegistration* r = FindController(spec.type);
  return r && spec.params.has_value() ? r : nullptr;
}

bool IsSampled(const ControllerSpec& spec) {
  const ControllerRegistration* r = FindController(spec);
  return r && r->sample_period && r->sample_period(spec.params).has_value();
}

double SamplePeriodOf(const ControllerSpec& spec) {
  const ControllerRegistration* r = FindController(spec);
  return r && r->sample_period ? r->sample_period(spec.params).value_or(0.0) : 0.0;
}

std::string QualifiedTypeOf(const ControllerSpec& spec) {
  const ControllerRegistration* r = FindController(spec);
  if (!r || !r->qualifier) return spec.type;
  const std::string q = r->qualifier(spec.params);
  return q.empty() ? spec.type : spec.type + " " + q;
}

std::string SampledControllerTypesText() {
  std::vector<std::string> items;
  const std::vector<ControllerRegistration> all = RegisteredControllers();
  for (const ControllerRegistration& c : all)
    if (c.sample_period && c.sampled_when.empty()) items.push_back(c.name);
  for (const ControllerRegistration& c : all)
    if (c.sample_period && !c.sampled_when.empty()) items.push_back(c.name + " " + c.sampled_when);
  std::string text;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) text += ", ";
    if (i > 0 && i + 1 == items.size()) text += "or ";
    text += items[i];
  }
  return text;
}

}  // namespace nmpc
