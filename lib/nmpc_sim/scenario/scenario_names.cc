#include "nmpc_sim/scenario/scenario_names.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/scenario/controller_registry.h"

namespace nmpc {
namespace {

enum class Axis { kState, kControl };

std::string List(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

class Resolver {
 public:
  Resolver(Scenario* s, const ScenarioMarks& marks, std::vector<ScenarioIssue>* issues)
      : s_(*s), marks_(marks), issues_(issues) {
    const PlantSpec& p = s_.plant;
    // A names list that could not be read whole would make every name it
    // lost "unknown": its own error says enough.
    for (const ScenarioIssue& issue : *issues)
      for (const char* key : {"plant.type", "plant.states", "plant.controls"})
        if (issue.path.rfind(key, 0) == 0) return;
    if (IsEquationsPlantType(p.type)) {
      states_ = p.states;
      controls_ = p.controls;
      known_ = !p.states.empty();
      return;
    }
    const auto& types = PlantTypeNames();
    if (std::find(types.begin(), types.end(), p.type) == types.end()) return;
    try {
      const auto plant = MakePlant(p.type);  // the names do not depend on the parameters
      states_ = plant->state_names();
      controls_ = plant->control_names();
      known_ = true;
    } catch (const std::exception&) {
    }
  }

  /// A per-state or per-control vector; `fill` is the value of a name left
  /// out (none: every name is required).
  void Vector(const std::string& path, VectorSpec* v, Axis axis, std::optional<double> fill) {
    if (v->by_name.empty()) return;
    Eigen::VectorXd values;
    const bool ok = Resolve(path, v->by_name, axis, fill, &values);
    v->by_name.clear();
    v->is_set = ok;
    v->values = ok ? values : Eigen::VectorXd();
  }

  /// A weight's diagonal by name; a name left out weighs 0.
  void Matrix(const std::string& path, MatrixSpec* m, Axis axis) {
    if (m->by_name.empty()) return;
    Eigen::VectorXd values;
    const bool ok = Resolve(path, m->by_name, axis, 0.0, &values);
    m->by_name.clear();
    m->is_set = ok;
    m->form = MatrixSpec::Form::kDiagonal;
    m->values = ok ? Eigen::MatrixXd(values) : Eigen::MatrixXd();
  }

  void InitialState(const std::string& path, InitialStateSpec* x0) {
    if (x0->by_name.empty()) return;
    Eigen::VectorXd values;
    if (Resolve(path, x0->by_name, Axis::kState, std::nullopt, &values)) x0->values = values;
    x0->by_name.clear();
  }

  /// A vector that is not per state or control (e.g. the hover point).
  void Positional(const std::string& path, VectorSpec* v, const std::string& expected) {
    if (v->by_name.empty()) return;
    Error(path, fmt::format("expected {}, found a map (this key has no names)", expected));
    v->by_name.clear();
    v->is_set = false;
  }

 private:
  bool Resolve(const std::string& path, const std::vector<NamedValue>& named, Axis axis,
               std::optional<double> fill, Eigen::VectorXd* out) {
    if (!known_) return false;  // the plant's own error is reported
    const bool state = axis == Axis::kState;
    const std::vector<std::string>& names = state ? states_ : controls_;
    const std::vector<std::string>& other = state ? controls_ : states_;
    const char* what = state ? "state" : "control";
    const char* other_what = state ? "control" : "state";
    *out = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(names.size()), fill.value_or(NAN));
    std::vector<bool> seen(names.size(), false);
    bool ok = true;
    for (const NamedValue& e : named) {
      const auto it = std::find(names.begin(), names.end(), e.name);
      const std::string entry = path + "." + ShownText(e.name);
      if (it == names.end()) {
        ok = false;
        if (std::find(other.begin(), other.end(), e.name) != other.end())
          Error(entry, fmt::format("'{}' is a {}, not a {}: this key takes one value per {} ({})",
                                   e.name, other_what, what, what, List(names)));
        else
          Error(entry, fmt::format("unknown {} '{}'{}; expected one of {}", what, ShownText(e.name),
                                   DidYouMean(e.name, names), List(names)));
        continue;
      }
      const std::size_t i = static_cast<std::size_t>(it - names.begin());
      seen[i] = true;
      (*out)(static_cast<Eigen::Index>(i)) = e.value;
    }
    if (!fill) {
      std::vector<std::string> missing;
      for (std::size_t i = 0; i < names.size(); ++i)
        if (!seen[i]) missing.push_back("'" + names[i] + "'");
      if (!missing.empty()) {
        ok = false;
        Error(path,
              fmt::format("missing {}{} {}: this key has no default, so a map names "
                          "every {} ({})",
                          what, missing.size() == 1 ? "" : "s", List(missing), what, List(names)));
      }
    }
    return ok;
  }

  void Error(const std::string& path, const std::string& message) {
    ScenarioIssue issue{s_.source_file, 0, 0, path, message};
    LocateIssue(marks_, path, &issue);
    issues_->push_back(issue);
  }

  Scenario& s_;
  const ScenarioMarks& marks_;
  std::vector<ScenarioIssue>* issues_;
  std::vector<std::string> states_, controls_;
  bool known_ = false;
};

constexpr double kInf = INFINITY;

}  // namespace

void ResolveNamedVectors(Scenario* scenario, const ScenarioMarks& marks,
                         std::vector<ScenarioIssue>* issues) {
  Resolver r(scenario, marks, issues);
  const Axis X = Axis::kState, U = Axis::kControl;
  r.InitialState("plant.x0", &scenario->plant.x0);
  ReferenceSpec& ref = scenario->reference;
  r.Vector("reference.state", &ref.state, X, 0.0);
  r.Vector("reference.control", &ref.control, U, 0.0);
  r.Positional("reference.trajectory.point", &ref.trajectory.point, "a list [x, y, z, psi]");
  auto bounds = [&](const std::string& at, VectorSpec* xl, VectorSpec* xu, VectorSpec* ul,
                    VectorSpec* uu) {
    if (xl) r.Vector(at + ".x_lower", xl, X, -kInf);
    if (xu) r.Vector(at + ".x_upper", xu, X, kInf);
    r.Vector(at + ".u_lower", ul, U, -kInf);
    r.Vector(at + ".u_upper", uu, U, kInf);
  };
  auto fh_lqr = [&](const std::string& at, FiniteHorizonLqrSpec* l) {
    r.Matrix(at + ".Q", &l->Q, X);
    r.Matrix(at + ".R", &l->R, U);
    r.Matrix(at + ".Qf", &l->Qf, X);
  };
  if (scenario->controller) {
    // The controller's own keys: named by its registration.
    ControllerSpec& c = *scenario->controller;
    const ControllerRegistration* reg = FindController(c);
    if (reg && reg->resolve_names) {
      struct Names final : NamedVectors {
        Resolver* r;
        explicit Names(Resolver* resolver) : r(resolver) {}
        void States(const std::string& p, VectorSpec* v, std::optional<double> fill) override {
          r->Vector(p, v, Axis::kState, fill);
        }
        void Controls(const std::string& p, VectorSpec* v, std::optional<double> fill) override {
          r->Vector(p, v, Axis::kControl, fill);
        }
        void StateWeight(const std::string& p, MatrixSpec* m) override {
          r->Matrix(p, m, Axis::kState);
        }
        void ControlWeight(const std::string& p, MatrixSpec* m) override {
          r->Matrix(p, m, Axis::kControl);
        }
      } names(&r);
      reg->resolve_names(&c.params, &names);
    }
  }
  if (scenario->trajopt) {
    TrajoptSpec& t = *scenario->trajopt;
    r.Matrix("trajopt.Q", &t.Q, X);
    r.Matrix("trajopt.QN", &t.QN, X);
    r.Matrix("trajopt.R", &t.R, U);
    bounds("trajopt", &t.x_lower, &t.x_upper, &t.u_lower, &t.u_upper);
    r.Vector("trajopt.x_goal", &t.x_goal, X, 0.0);
    r.Vector("trajopt.u_goal", &t.u_goal, U, 0.0);
    r.Vector("trajopt.state_guess.value", &t.state_guess.value, X, std::nullopt);
    r.Vector("trajopt.control_guess.value", &t.control_guess.value, U, std::nullopt);
  }
  fh_lqr("replay.lqr", &scenario->replay.lqr);
}

}  // namespace nmpc
