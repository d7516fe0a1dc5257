#include "nmpc_sim/scenario/controller_registry.h"

#include <deque>
#include <mutex>
#include <stdexcept>

namespace nmpc {
namespace {

struct Registry {
  std::mutex mutex;
  bool built_in_set = false;
  // Deques: FindController's pointers stay valid while controllers are added.
  std::deque<ControllerRegistration> built_in;  ///< documentation order
  std::deque<ControllerRegistration> added;     ///< RegisterController's, in order

  /// Throws std::logic_error before the built-in controllers are set.
  void RequireBuiltIn() const {
    if (!built_in_set)
      throw std::logic_error(
          "the controller registry is empty: call nmpc::RegisterBuiltInControllers() "
          "(nmpc_sim/runner/controllers/built_in_controllers.h) before reading scenarios");
  }
  const ControllerRegistration* Find(const std::string& name) const {
    for (const std::deque<ControllerRegistration>* list : {&built_in, &added})
      for (const ControllerRegistration& c : *list)
        if (c.name == name) return &c;
    return nullptr;
  }
  /// Throws std::invalid_argument unless `registration` can be added.
  void CheckNew(const ControllerRegistration& registration) const {
    if (registration.name.empty())
      throw std::invalid_argument("RegisterController: a controller needs a name");
    if (!registration.make_spec || !registration.serialize || !registration.make)
      throw std::invalid_argument("RegisterController: '" + registration.name +
                                  "' needs a spec, its keys (serialize) and a builder (make)");
    if (Find(registration.name))
      throw std::invalid_argument("RegisterController: a controller named '" + registration.name +
                                  "' is registered already");
  }
};

Registry& TheRegistry() {
  static Registry registry;
  return registry;
}

}  // namespace

void SetBuiltInControllers(std::vector<ControllerRegistration> registrations) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (r.built_in_set)
    throw std::logic_error("SetBuiltInControllers: the built-in controllers are set already");
  for (ControllerRegistration& c : registrations) {
    r.CheckNew(c);
    r.built_in.push_back(std::move(c));
  }
  r.built_in_set = true;
}

std::vector<ControllerRegistration> RegisteredControllers() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.RequireBuiltIn();
  std::vector<ControllerRegistration> all(r.built_in.begin(), r.built_in.end());
  all.insert(all.end(), r.added.begin(), r.added.end());
  return all;
}

std::vector<std::string> ControllerTypeNames() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.RequireBuiltIn();
  std::vector<std::string> names;
  for (const std::deque<ControllerRegistration>* list : {&r.built_in, &r.added})
    for (const ControllerRegistration& c : *list) names.push_back(c.name);
  return names;
}

const ControllerRegistration* FindController(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.RequireBuiltIn();
  return r.Find(name);
}

void RegisterController(ControllerRegistration registration) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.CheckNew(registration);
  r.added.push_back(std::move(registration));
}

void UnregisterController(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (r.added.empty() || r.added.back().name != name)
    throw std::invalid_argument("UnregisterController: '" + name +
                                "' is not the controller registered last");
  r.added.pop_back();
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
