#include "nmpc_sim/runner/controllers/lqr_entry.h"

#include <limits>

#include "nmpc_sim/controllers/lqr_controller.h"
#include "nmpc_sim/runner/scenario_objects.h"

namespace nmpc {
namespace {

bool Discrete(const LqrSpec& l) { return l.mode == "discrete"; }

}  // namespace

ControllerRegistration LqrControllerEntry() {
  ControllerType<LqrSpec> t;
  t.name = LqrController::kTypeName;
  t.description = "infinite-horizon LQR about an equilibrium (CARE, or DARE when sampled)";
  t.has_model = true;
  t.sample_period = [](const LqrSpec& l) {
    return Discrete(l) ? std::optional<double>(l.dt) : std::nullopt;
  };
  t.sampled_when = "with mode: discrete";
  t.qualifier = [](const LqrSpec& l) { return "with mode: " + l.mode; };
  t.serialize = [](SpecArchive* a, LqrSpec* l) {
    a->Choice("mode", &l->mode, {"continuous", "discrete"}, "CARE or DARE (ZOH discretised)");
    a->Field("dt", &l->dt, "sample period for mode: discrete [s]");
    a->Field("x_eq", &l->x_eq, "equilibrium state: vector or {state: value} (default 0)");
    a->Field("u_eq", &l->u_eq, "equilibrium control: vector or {control: value} (default 0)");
    a->Field("Q", &l->Q, "state weight", true);
    a->Field("R", &l->R, "control weight", true);
    a->Field(
        "u_lower", &l->u_lower,
        "the control is clipped to these: scalar, per control, or {control: bound} (default none)");
    a->Field(
        "u_upper", &l->u_upper,
        "the control is clipped to these: scalar, per control, or {control: bound} (default none)");
  };
  t.resolve_names = [](LqrSpec* l, NamedVectors* v) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    v->States("controller.x_eq", &l->x_eq, 0.0);
    v->Controls("controller.u_eq", &l->u_eq, 0.0);
    v->StateWeight("controller.Q", &l->Q);
    v->ControlWeight("controller.R", &l->R);
    v->Controls("controller.u_lower", &l->u_lower, -kInf);
    v->Controls("controller.u_upper", &l->u_upper, kInf);
  };
  t.validate = [](const LqrSpec& l, ControllerChecks* c) {
    const int nx = c->nx(), nu = c->nu();
    c->Weight("controller.Q", l.Q, nx, false, false);
    c->Weight("controller.R", l.R, nu, true, false);
    c->FiniteVector("controller.x_eq", l.x_eq, nx, "state");
    c->FiniteVector("controller.u_eq", l.u_eq, nu, "control");
    if (Discrete(l)) {
      c->Positive("controller.dt", l.dt);
      if (l.dt > 0) c->CheckSamples("controller.dt", l.dt);
    }
    c->Bounds("controller.u_lower", l.u_lower, "controller.u_upper", l.u_upper, nu, "control");
  };
  t.make = [](const LqrSpec& l, const ControllerBuildContext& ctx) {
    const Plant& plant = ctx.model;
    const int nx = plant.num_states(), nu = plant.num_controls();
    LqrControllerOptions options;
    options.sample_period = Discrete(l) ? l.dt : 0.0;
    options.linearization_time = ctx.scenario.simulation.t0;
    options.u_bounds = MakeControlBounds(l.u_lower, l.u_upper, nu);
    return std::unique_ptr<Controller>(std::make_unique<LqrController>(
        plant, l.x_eq.Resolve(nx, 0.0), l.u_eq.Resolve(nu, 0.0), l.Q.Resolve(nx), l.R.Resolve(nu),
        Eigen::MatrixXd(), options));
  };
  return t.Erase();
}

}  // namespace nmpc
