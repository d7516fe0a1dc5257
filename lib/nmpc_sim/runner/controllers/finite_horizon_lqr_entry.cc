#include "nmpc_sim/runner/controllers/finite_horizon_lqr_entry.h"

#include <limits>
#include <stdexcept>

#include "nmpc_sim/controllers/finite_horizon_lqr_controller.h"
#include "nmpc_sim/runner/scenario_objects.h"
#include "nmpc_sim/scenario/scenario_serialize.h"

namespace nmpc {

ControllerRegistration FiniteHorizonLqrControllerEntry() {
  ControllerType<FiniteHorizonLqrSpec> t;
  t.name = FiniteHorizonLqrController::kTypeName;
  t.description = "finite-horizon LQR tracking the reference (Riccati differential equation)";
  t.has_model = true;
  t.serialize = [](SpecArchive* a, FiniteHorizonLqrSpec* l) { SerializeFhLqr(a, l, true); };
  t.resolve_names = [](FiniteHorizonLqrSpec* l, NamedVectors* v) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    v->StateWeight("controller.Q", &l->Q);
    v->ControlWeight("controller.R", &l->R);
    v->StateWeight("controller.Qf", &l->Qf);
    v->Controls("controller.u_lower", &l->u_lower, -kInf);
    v->Controls("controller.u_upper", &l->u_upper, kInf);
  };
  t.absolute_files = [](FiniteHorizonLqrSpec* l, const AbsolutePathFn& absolute) {
    l->desired_file = absolute(l->desired_file);
    l->weights_file = absolute(l->weights_file);
  };
  t.validate = [](const FiniteHorizonLqrSpec& l, ControllerChecks* c) {
    c->FiniteHorizonLqr("controller", l);
    c->Bounds("controller.u_lower", l.u_lower, "controller.u_upper", l.u_upper, c->nu(), "control");
    if (!c->reference_has_state() || !c->reference_has_control())
      c->Error("controller.type",
               "finite_horizon_lqr tracks the reference as its nominal: it "
               "needs a reference with state and control parts");
  };
  t.make = [](const FiniteHorizonLqrSpec& l, const ControllerBuildContext& ctx) {
    if (!ctx.reference) throw std::invalid_argument("finite_horizon_lqr needs a reference");
    const double t0 = l.t0;
    const double tf = l.tf > l.t0 ? l.tf : ctx.scenario.simulation.t_end;
    auto nominal = std::make_shared<NominalTrajectory>(NominalFromReference(
        *ctx.reference, ctx.model, t0, tf, ParseNominalInterpolation(l.nominal_interpolation)));
    return MakeFiniteHorizonLqr(BuildControllerModel(ctx.scenario), nominal, l, t0, tf,
                                MakeControlBounds(l.u_lower, l.u_upper, ctx.model.num_controls()),
                                &ctx.scenario);
  };
  return t.Erase();
}

}  // namespace nmpc
