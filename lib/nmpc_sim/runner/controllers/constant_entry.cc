#include "nmpc_sim/runner/controllers/constant_entry.h"

#include "nmpc_sim/controllers/constant_controller.h"
#include "nmpc_sim/models/plant.h"

namespace nmpc {

ControllerRegistration ConstantControllerEntry() {
  ControllerType<ConstantControllerSpec> t;
  t.name = ConstantController::kTypeName;
  t.description = "a constant control";
  t.serialize = [](SpecArchive* a, ConstantControllerSpec* s) {
    a->Field("u", &s->u,
             "the constant control: scalar, vector, or {control: value} naming every control",
             true);
  };
  t.resolve_names = [](ConstantControllerSpec* s, NamedVectors* v) {
    v->Controls("controller.u", &s->u, std::nullopt);
  };
  t.validate = [](const ConstantControllerSpec& s, ControllerChecks* c) {
    if (!s.u.is_set) return;  // reported as missing
    c->FiniteVector("controller.u", s.u, c->nu(), "control");
  };
  t.make = [](const ConstantControllerSpec& s, const ControllerBuildContext& ctx) {
    return std::unique_ptr<Controller>(
        std::make_unique<ConstantController>(s.u.Resolve(ctx.model.num_controls(), 0.0)));
  };
  return t.Erase();
}

}  // namespace nmpc
