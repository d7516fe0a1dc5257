#pragma once
// The controller registry: the one list of the controller types a
// scenario's `controller.type` can name. Everything that needs to know which
// controllers exist or what one of them does -- the scenario's choice list,
// the reader, writer and documenter of its keys (`nmpc-sim keys`,
// docs/scenarios.md), the name resolution of its per-state keys, the
// validator, the sampled-loop checks, the builder and the run summary --
// asks the registration, never the name. A new controller is one file
// (its spec, keys, checks and builder: runner/controllers/*_entry.cc) plus
// one line in runner/controllers/built_in_controllers.cc; from a program
// linking the library, one RegisterController call before scenarios are read.
//
// This layer holds the list but fills none of it: the built-in
// registrations carry builders, which belong to the runner, so the runner's
// RegisterBuiltInControllers() (runner/controllers/built_in_controllers.h)
// hands them over, and every program that reads scenarios calls it once
// first (the registry refuses to answer before; no static initialiser,
// which a static library's linker would drop).
//
// A registration is written typed (ControllerType<Spec>, Spec the struct of
// the type's own keys, default-constructed = the keys' defaults) and stored
// erased (ControllerRegistration over AnySpec).

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/scenario/any_spec.h"
#include "nmpc_sim/scenario/controller_checks.h"
#include "nmpc_sim/scenario/scenario.h"
#include "nmpc_sim/scenario/spec_archive.h"

namespace nmpc {

class Controller;
class Plant;
class Reference;

/// What a builder receives besides its spec.
struct ControllerBuildContext {
  const Scenario& scenario;
  const Plant& model;  ///< the controller's internal model (runner/scenario_objects.h)
  std::shared_ptr<const Reference> reference;  ///< null when reference.type is none
};

using AbsolutePathFn = std::function<std::string(const std::string&)>;

/// A registration over the erased spec. Every function may be null
/// (the fact does not apply) except make_spec, serialize and make.
struct ControllerRegistration {
  std::string name;         ///< scenario controller.type
  std::string description;  ///< one line, for docs
  /// The type reads controller.model (an internal model).
  bool has_model = false;
  /// The sample period of a spec [s] (as written, perhaps invalid), or
  /// nullopt for a continuous one. Null: always continuous. A type that can
  /// be sampled reads controller.delay and u_rate_max; a sampled one may be
  /// given a measurement and an estimator (simulation/sampled_loop.h).
  std::function<std::optional<double>(const AnySpec&)> sample_period;
  /// When sample_period may be nullopt: what makes it sampled ("with mode:
  /// discrete"), for messages; empty: always sampled.
  std::string sampled_when;
  /// What qualifies the type in messages ("with mode: continuous").
  std::function<std::string(const AnySpec&)> qualifier;
  /// The transcription method, reported in summary.json.
  std::function<std::string(const AnySpec&)> method;
  /// The declared safe region (empty vectors: none); summary.json counts
  /// the samples outside it.
  std::function<void(const AnySpec&, int nx, Eigen::VectorXd* lower, Eigen::VectorXd* upper)>
      state_bounds;
  /// Path constraints checked along the closed loop (summary.json).
  std::function<std::vector<ConstraintSpec>(const AnySpec&)> path_constraints;

  std::function<AnySpec()> make_spec;                     ///< the defaults
  std::function<void(SpecArchive*, AnySpec*)> serialize;  ///< the own keys
  std::function<void(AnySpec*, NamedVectors*)> resolve_names;
  /// Makes every file the spec names absolute (a resolved scenario re-runs elsewhere).
  std::function<void(AnySpec*, const AbsolutePathFn&)> absolute_files;
  std::function<void(const AnySpec&, ControllerChecks*)> validate;
  std::function<std::unique_ptr<Controller>(const AnySpec&, const ControllerBuildContext&)> make;
};

/// A registration written over the type's own spec.
template <class Spec>
struct ControllerType {
  std::string name;
  std::string description;
  bool has_model = false;
  std::function<std::optional<double>(const Spec&)> sample_period;
  std::string sampled_when;
  std::function<std::string(const Spec&)> qualifier;
  std::function<std::string(const Spec&)> method;
  std::function<void(const Spec&, int, Eigen::VectorXd*, Eigen::VectorXd*)> state_bounds;
  std::function<std::vector<ConstraintSpec>(const Spec&)> path_constraints;
  std::function<void(SpecArchive*, Spec*)> serialize;
  std::function<void(Spec*, NamedVectors*)> resolve_names;
  std::function<void(Spec*, const AbsolutePathFn&)> absolute_files;
  std::function<void(const Spec&, ControllerChecks*)> validate;
  std::function<std::unique_ptr<Controller>(const Spec&, const ControllerBuildContext&)> make;

  ControllerRegistration Erase() const;
};

/// Sets the built-in controllers, in documentation order (what
/// RegisterBuiltInControllers() in runner/controllers/built_in_controllers.h
/// calls; a program calls that). Throws std::logic_error when they are set
/// already, std::invalid_argument as RegisterController does.
void SetBuiltInControllers(std::vector<ControllerRegistration> registrations);

/// Every registered controller: the built-in ones in documentation order,
/// then those added by RegisterController, in the order added. This and
/// every query below throw std::logic_error until SetBuiltInControllers was
/// called (a program that forgot RegisterBuiltInControllers()).
std::vector<ControllerRegistration> RegisteredControllers();

/// The names of RegisteredControllers(), in order (controller.type's choices).
std::vector<std::string> ControllerTypeNames();

/// The registration named `name`, or nullptr.
const ControllerRegistration* FindController(const std::string& name);

/// Adds a controller (a program's own; call before reading scenarios; before
/// or after the built-in ones are set, it is listed after them).
/// Throws std::invalid_argument if the name is empty or taken, or a
/// required function is missing. Thread-safe; registrations live until the
/// program ends.
void RegisterController(ControllerRegistration registration);
template <class Spec>
void RegisterController(const ControllerType<Spec>& type) {
  RegisterController(type.Erase());
}

/// Removes the controller added last by RegisterController, which must be
/// named `name` (a test's own, registered for its duration); throws
/// std::invalid_argument otherwise. Pointers to it become invalid.
void UnregisterController(const std::string& name);

/// The registration of a scenario's controller, or nullptr (no controller,
/// or a type no registration names).
const ControllerRegistration* FindController(const ControllerSpec& spec);

/// The controller is sampled (its registration's sample_period has a value).
bool IsSampled(const ControllerSpec& spec);

/// The controller's sample period as written [s]; 0 for a continuous (or
/// unknown) one.
double SamplePeriodOf(const ControllerSpec& spec);

/// controller.type as messages name it ("lqr with mode: continuous").
std::string QualifiedTypeOf(const ControllerSpec& spec);

/// "nmpc, or lqr with mode: discrete": the types that can be sampled.
std::string SampledControllerTypesText();

// ------------------------------------------------------------------------

namespace controller_registry_detail {
template <class Spec>
const Spec& Get(const AnySpec& s, const std::string& name) {
  if (const Spec* p = s.get_if<Spec>()) return *p;
  throw std::logic_error("controller '" + name + "': its keys are not of its registered type");
}
template <class Spec>
Spec& Get(AnySpec* s) {
  if (Spec* p = s->get_if<Spec>()) return *p;
  return s->emplace<Spec>();
}
}  // namespace controller_registry_detail

template <class Spec>
ControllerRegistration ControllerType<Spec>::Erase() const {
  using controller_registry_detail::Get;
  ControllerRegistration r;
  r.name = name;
  r.description = description;
  r.has_model = has_model;
  r.sampled_when = sampled_when;
  const std::string n = name;
  if (sample_period)
    r.sample_period = [f = sample_period, n](const AnySpec& s) { return f(Get<Spec>(s, n)); };
  if (qualifier) r.qualifier = [f = qualifier, n](const AnySpec& s) { return f(Get<Spec>(s, n)); };
  if (method) r.method = [f = method, n](const AnySpec& s) { return f(Get<Spec>(s, n)); };
  if (state_bounds)
    r.state_bounds = [f = state_bounds, n](const AnySpec& s, int nx, Eigen::VectorXd* lo,
                                           Eigen::VectorXd* hi) { f(Get<Spec>(s, n), nx, lo, hi); };
  if (path_constraints)
    r.path_constraints = [f = path_constraints, n](const AnySpec& s) { return f(Get<Spec>(s, n)); };
  r.make_spec = [] {
    AnySpec s;
    s.emplace<Spec>();
    return s;
  };
  if (serialize) r.serialize = [f = serialize](SpecArchive* a, AnySpec* s) { f(a, &Get<Spec>(s)); };
  if (resolve_names)
    r.resolve_names = [f = resolve_names](AnySpec* s, NamedVectors* v) { f(&Get<Spec>(s), v); };
  if (absolute_files)
    r.absolute_files = [f = absolute_files](AnySpec* s, const AbsolutePathFn& abs) {
      f(&Get<Spec>(s), abs);
    };
  if (validate)
    r.validate = [f = validate, n](const AnySpec& s, ControllerChecks* c) {
      f(Get<Spec>(s, n), c);
    };
  if (make)
    r.make = [f = make, n](const AnySpec& s, const ControllerBuildContext& ctx) {
      return f(Get<Spec>(s, n), ctx);
    };
  return r;
}

}  // namespace nmpc
