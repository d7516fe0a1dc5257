#include "nmpc_sim/runner/controllers/open_loop_entry.h"

#include <stdexcept>

#include "nmpc_sim/controllers/open_loop_controller.h"

namespace nmpc {

ControllerRegistration OpenLoopControllerEntry() {
  ControllerType<OpenLoopControllerSpec> t;
  t.name = OpenLoopController::kTypeName;
  t.description = "the reference's control, open loop";
  t.serialize = [](SpecArchive* a, OpenLoopControllerSpec* s) {
    a->Choice("source", &s->source, {"reference"}, "where u(t) comes from");
  };
  t.validate = [](const OpenLoopControllerSpec&, ControllerChecks* c) {
    if (!c->reference_has_control())
      c->Error("controller.source", "open_loop needs a reference with a control part");
  };
  t.make = [](const OpenLoopControllerSpec&, const ControllerBuildContext& ctx) {
    if (!ctx.reference || !ctx.reference->has_control())
      throw std::invalid_argument("open_loop needs a reference with controls");
    return std::unique_ptr<Controller>(std::make_unique<OpenLoopController>(ctx.reference));
  };
  return t.Erase();
}

}  // namespace nmpc
