#include "nmpc_sim/models/equations_plant.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "nmpc_sim/common/checks.h"
#include "nmpc_sim/expr/parser.h"

namespace nmpc {

EquationsError::EquationsError(std::string section, int index, std::string key, int column,
                               std::string message)
    : std::invalid_argument(section + (key.empty() ? "" : "." + key) +
                            (column > 0 ? ", column " + std::to_string(column) : "") + ": " +
                            message),
      section_(std::move(section)),
      index_(index),
      key_(std::move(key)),
      column_(column),
      message_(std::move(message)) {}

namespace {

bool IsIdentifier(const std::string& s) {
  if (s.empty()) return false;
  if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

EquationsPlant::EquationsPlant(EquationsSpec spec) : spec_(std::move(spec)) {
  // Every name: an identifier, not reserved, not taken.
  enum Kind { kState, kControl, kParam, kDefine };
  static const char* const kKindName[] = {"a state", "a control", "a parameter", "a define"};
  static const char* const kSection[] = {"states", "controls", "params", "define"};
  std::map<std::string, std::pair<Kind, int>> taken;
  auto declare = [&](Kind kind, int index, const std::string& name) {
    const std::string section = kSection[kind];
    if (!IsIdentifier(name))
      throw EquationsError(section, index, name, 0,
                           "'" + name +
                               "' is not a valid name (a letter or '_', then letters, "
                               "digits or '_')");
    const std::string what = kind == kDefine ? "a define" : "a name";
    if (name == "t")
      throw EquationsError(section, index, name, 0, what + " cannot be 't': it shadows the time t");
    if (name == "pi")
      throw EquationsError(section, index, name, 0,
                           what + " cannot be 'pi': it shadows the constant pi");
    if (name == "if" || expr::FindFunction(name))
      throw EquationsError(section, index, name, 0,
                           what + " cannot be '" + name + "': it is a function name");
    const auto found = taken.find(name);
    if (found != taken.end())
      throw EquationsError(section, index, name, 0,
                           std::string(kind == kDefine ? "the define '" : "'") + name +
                               "' shadows " + kKindName[found->second.first] + " of that name");
    taken.emplace(name, std::make_pair(kind, index));
  };
  if (spec_.states.empty())
    throw EquationsError("states", 0, "", 0, "an equations plant needs at least one state");
  for (std::size_t i = 0; i < spec_.states.size(); ++i)
    declare(kState, static_cast<int>(i), spec_.states[i]);
  for (std::size_t i = 0; i < spec_.controls.size(); ++i)
    declare(kControl, static_cast<int>(i), spec_.controls[i]);
  for (std::size_t i = 0; i < spec_.params.size(); ++i) {
    declare(kParam, static_cast<int>(i), spec_.params[i].first);
    if (!std::isfinite(spec_.params[i].second))
      throw EquationsError("params", static_cast<int>(i), spec_.params[i].first, 0,
                           "the value is not finite");
  }
  for (std::size_t i = 0; i < spec_.defines.size(); ++i)
    declare(kDefine, static_cast<int>(i), spec_.defines[i].first);

  // The scope: states, controls, params, t, pi, then the defines in order.
  expr::ProgramBuilder builder;
  expr::Scope scope;
  std::vector<int> values;
  for (std::size_t i = 0; i < spec_.states.size(); ++i) {
    scope.names.push_back(spec_.states[i]);
    values.push_back(builder.State(static_cast<int>(i)));
  }
  for (std::size_t i = 0; i < spec_.controls.size(); ++i) {
    scope.names.push_back(spec_.controls[i]);
    values.push_back(builder.Control(static_cast<int>(i)));
  }
  for (const auto& [name, value] : spec_.params) {
    scope.names.push_back(name);
    values.push_back(builder.Constant(value));
  }
  scope.names.push_back("t");
  values.push_back(builder.Time());
  scope.names.push_back("pi");
  values.push_back(builder.Constant(M_PI));

  int current_define = -1;
  scope.explain_unknown = [&](const std::string& name) -> std::string {
    for (std::size_t j = 0; j < spec_.defines.size(); ++j) {
      if (spec_.defines[j].first != name) continue;
      if (static_cast<int>(j) == current_define)
        return "the define '" + name + "' uses itself (a define cannot be recursive)";
      return "'" + name + "' is defined later (define number " + std::to_string(j + 1) +
             "); a define may use only the defines written before it, so a cycle or a forward "
             "reference is an error";
    }
    return "";
  };
  for (std::size_t i = 0; i < spec_.defines.size(); ++i) {
    current_define = static_cast<int>(i);
    const auto& [name, text] = spec_.defines[i];
    try {
      const expr::Expression e = expr::Parse(text, scope);
      define_roots_.push_back(builder.Lower(e, values));
    } catch (const expr::ParseError& error) {
      throw EquationsError("define", static_cast<int>(i), name, error.column(), error.message());
    }
    scope.names.push_back(name);
    values.push_back(define_roots_.back());
  }
  current_define = -1;

  const int nx = num_states();
  equation_roots_.assign(static_cast<std::size_t>(nx), -1);
  equation_entry_.assign(static_cast<std::size_t>(nx), -1);
  for (std::size_t i = 0; i < spec_.equations.size(); ++i) {
    const auto& [name, text] = spec_.equations[i];
    const auto found = taken.find(name);
    const int index = static_cast<int>(i);
    if (found == taken.end() || found->second.first != kState) {
      std::string message = "'" + name + "' is not a state";
      if (found != taken.end())
        message += " (it is " + std::string(kKindName[found->second.first]) + ")";
      else if (!expr::ClosestName(name, spec_.states).empty())
        message += " (did you mean '" + expr::ClosestName(name, spec_.states) + "'?)";
      message += "; equations give d/dt of the states: " + Join(spec_.states);
      throw EquationsError("equations", index, name, 0, message);
    }
    const int state = found->second.second;
    if (equation_roots_[static_cast<std::size_t>(state)] >= 0)
      throw EquationsError(
          "equations", index, name, 0,
          "a second equation for state '" + name + "' (each state has exactly one)");
    try {
      const expr::Expression e = expr::Parse(text, scope);
      equation_roots_[static_cast<std::size_t>(state)] = builder.Lower(e, values);
      equation_entry_[static_cast<std::size_t>(state)] = index;
    } catch (const expr::ParseError& error) {
      throw EquationsError("equations", index, name, error.column(), error.message());
    }
  }
  for (int s = 0; s < nx; ++s)
    if (equation_roots_[static_cast<std::size_t>(s)] < 0)
      throw EquationsError("equations", static_cast<int>(spec_.equations.size()),
                           spec_.states[static_cast<std::size_t>(s)], 0,
                           "state '" + spec_.states[static_cast<std::size_t>(s)] +
                               "' has no equation (every state needs exactly one: " +
                               spec_.states[static_cast<std::size_t>(s)] + ": <d/dt of it>)");
  auto units = [&](const std::vector<std::string>& given, const std::vector<std::string>& names,
                   const char* section) {
    if (given.empty()) return std::vector<std::string>(names.size(), "1");
    if (given.size() != names.size())
      throw EquationsError(section, 0, "", 0,
                           "units: " + std::to_string(given.size()) + " given for " +
                               std::to_string(names.size()) + " " + section +
                               " (one per name, in order, or none)");
    return given;
  };
  state_units_ = units(spec_.state_units, spec_.states, "states");
  control_units_ = units(spec_.control_units, spec_.controls, "controls");
  all_code_ = builder.instructions();
  compiled_ = std::make_shared<const expr::CompiledEquations>(all_code_, equation_roots_, nx,
                                                              num_controls());
}

std::vector<ParameterInfo> EquationsPlant::parameters() const {
  std::vector<ParameterInfo> out;
  for (const auto& [name, value] : spec_.params) {
    ParameterInfo p{name, value, "", "parameter of the equations"};
    p.lower = -std::numeric_limits<double>::max();
    p.upper = std::numeric_limits<double>::max();
    out.push_back(p);
  }
  return out;
}

// The program's registers and the Jacobian's scratch (on cache lines of
// their own: workspaces used by different threads share none).
struct alignas(64) EquationsPlant::Workspace final : PlantWorkspace {
  std::unique_ptr<expr::CompiledEquations::Workspace> program;
  Eigen::MatrixXd jacobian;
};

std::unique_ptr<PlantWorkspace> EquationsPlant::DoMakeWorkspace() const {
  auto ws = std::make_unique<Workspace>();
  ws->program = compiled_->NewWorkspace();
  ws->jacobian.resize(num_states(), num_variables());
  return ws;
}

void EquationsPlant::DoDynamics(PlantWorkspace& ws, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& u, double t, Eigen::VectorXd* xdot) const {
  xdot->resize(num_states());
  compiled_->Evaluate(static_cast<Workspace&>(ws).program.get(), x.data(), u.data(), t,
                      xdot->data());
}

void EquationsPlant::DoLinearize(PlantWorkspace& ws, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& u, double t, Eigen::VectorXd* f,
                                 Eigen::MatrixXd* fx, Eigen::MatrixXd* fu) const {
  Workspace& w = static_cast<Workspace&>(ws);
  const int nx = num_states(), nu = num_controls();
  f->resize(nx);
  compiled_->Jacobian(w.program.get(), x.data(), u.data(), t, f->data(), w.jacobian.data());
  *fx = w.jacobian.leftCols(nx);
  *fu = w.jacobian.rightCols(nu);
}

void EquationsPlant::DoWeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x,
                                       const Eigen::VectorXd& u, double t,
                                       const Eigen::VectorXd& mu, Eigen::VectorXd* f,
                                       Eigen::MatrixXd* jacobian, Eigen::MatrixXd* hessian) const {
  f->resize(num_states());
  jacobian->resize(num_states(), num_variables());
  hessian->setZero(num_variables(), num_variables());
  compiled_->Hessian(static_cast<Workspace&>(ws).program.get(), x.data(), u.data(), t, mu.data(),
                     f->data(), jacobian->data(), hessian->data(), false);
}

void EquationsPlant::DoWeightedHessianOnly(PlantWorkspace& ws, const Eigen::VectorXd& x,
                                           const Eigen::VectorXd& u, double t,
                                           const Eigen::VectorXd& mu,
                                           Eigen::MatrixXd* hessian) const {
  hessian->setZero(num_variables(), num_variables());
  compiled_->Hessian(static_cast<Workspace&>(ws).program.get(), x.data(), u.data(), t, mu.data(),
                     nullptr, nullptr, hessian->data(), false);
}

void EquationsPlant::NonlinearWeightedHessians(PlantWorkspace& ws, const Eigen::MatrixXd& X,
                                               const Eigen::VectorXd& u, const double* t,
                                               const Eigen::MatrixXd& Mu,
                                               Eigen::MatrixXd* hessians) const {
  NMPC_DEMAND(X.rows() == num_states() && Mu.rows() == num_states() && Mu.cols() == X.cols() &&
              u.size() == num_controls() && (t != nullptr || X.cols() == 0));
  const int count = static_cast<int>(X.cols());
  const int m = static_cast<int>(nonlinear_variables().size());
  hessians->resize(m, count * m);
  expr::CompiledEquations::Workspace* program = CheckedWorkspace<Workspace>(ws).program.get();
  for (int l = 0; l < count; ++l)
    compiled_->Hessian(program, X.col(l).data(), u.data(), t[l], Mu.col(l).data(), nullptr, nullptr,
                       hessians->data() + static_cast<std::size_t>(l) * m * m, true);
}

std::optional<EquationsError> EquationsPlant::FindNonFinite(const Eigen::VectorXd& x,
                                                            const Eigen::VectorXd& u,
                                                            double t) const {
  NMPC_DEMAND(x.size() == num_states() && u.size() == num_controls());
  std::vector<double> values(all_code_.size());
  for (std::size_t i = 0; i < all_code_.size(); ++i)
    values[i] = expr::EvaluateInstruction(all_code_[i], values.data(), x.data(), u.data(), t);
  auto shown = [](double v) {
    return std::isnan(v) ? std::string("NaN") : v > 0 ? "+Inf" : "-Inf";
  };
  for (std::size_t i = 0; i < define_roots_.size(); ++i) {
    const double v = values[static_cast<std::size_t>(define_roots_[i])];
    if (!std::isfinite(v))
      return EquationsError("define", static_cast<int>(i), spec_.defines[i].first, 0,
                            "the value is " + shown(v) + " at t = " + std::to_string(t) +
                                " and the given state and control");
  }
  const int nx = num_states();
  std::vector<int> written(spec_.equations.size(), -1);
  for (int s = 0; s < nx; ++s)
    written[static_cast<std::size_t>(equation_entry_[static_cast<std::size_t>(s)])] = s;
  for (int s : written) {
    const double v = values[static_cast<std::size_t>(equation_roots_[static_cast<std::size_t>(s)])];
    if (!std::isfinite(v))
      return EquationsError("equations", equation_entry_[static_cast<std::size_t>(s)],
                            spec_.states[static_cast<std::size_t>(s)], 0,
                            "the value is " + shown(v) + " at t = " + std::to_string(t) +
                                " and the given state and control");
  }
  Eigen::VectorXd f;
  Eigen::MatrixXd fx, fu;
  Linearize(*MakeWorkspace(), x, u, t, &f, &fx, &fu);
  for (int s : written)
    for (int j = 0; j < num_variables(); ++j) {
      const double d = j < nx ? fx(s, j) : fu(s, j - nx);
      if (std::isfinite(d)) continue;
      const std::string& wrt = j < nx ? spec_.states[static_cast<std::size_t>(j)]
                                      : spec_.controls[static_cast<std::size_t>(j - nx)];
      return EquationsError("equations", equation_entry_[static_cast<std::size_t>(s)],
                            spec_.states[static_cast<std::size_t>(s)], 0,
                            "the derivative with respect to '" + wrt + "' is " + shown(d) +
                                " at t = " + std::to_string(t) +
                                " and the given state and control (e.g. sqrt at 0, atan2 at "
                                "the origin)");
    }
  return std::nullopt;
}

}  // namespace nmpc
