#include "nmpc_sim/ocp/transcription_registry.h"

#include <cmath>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "nmpc_sim/ocp/direct_shooting.h"
#include "nmpc_sim/ocp/direct_transcription.h"
#include "nmpc_sim/ocp/hermite_simpson.h"

namespace nmpc {
namespace {

// The built-in methods' capabilities: the one statement of the table
// (TranscriptionTableMarkdown prints it into `nmpc-sim keys` and
// docs/scenarios.md).
TranscriptionCapabilities DirectTranscriptionCapabilities() {
  TranscriptionCapabilities c;
  c.state_bounds = true;
  c.terminal_state_constraint = true;
  c.terminal_control_constraint = false;
  c.rk4_substeps = true;
  c.control_hold_option = false;
  c.initial_state_option = true;
  c.threads = true;
  c.midpoint_constraints = false;
  c.linear_controls = false;
  c.sqp = true;
  return c;
}

TranscriptionCapabilities DirectShootingCapabilities() {
  TranscriptionCapabilities c;
  c.state_bounds = false;
  c.terminal_state_constraint = false;
  c.terminal_control_constraint = false;
  c.rk4_substeps = true;
  c.control_hold_option = false;
  c.initial_state_option = false;
  c.threads = true;
  c.midpoint_constraints = false;
  c.linear_controls = false;
  c.sqp = false;
  return c;
}

TranscriptionCapabilities HermiteSimpsonCapabilities() {
  TranscriptionCapabilities c;
  c.state_bounds = true;
  c.terminal_state_constraint = true;
  c.terminal_control_constraint = true;
  c.rk4_substeps = false;
  c.control_hold_option = true;
  c.initial_state_option = false;
  c.threads = false;
  c.midpoint_constraints = true;
  c.linear_controls = true;
  c.sqp = true;
  return c;
}

struct Registry {
  std::mutex mutex;
  // A deque: FindTranscription's pointers stay valid while methods are added.
  std::deque<TranscriptionRegistration> methods;
  Registry() {
    // The built-in methods, in documentation order: one line each.
    methods.push_back(TranscriptionClass<DirectTranscription>(
        "multiple shooting: states and controls at the knots, RK4 defects between",
        DirectTranscriptionCapabilities()));
    methods.push_back(TranscriptionClass<DirectShooting>(
        "single shooting: controls only, states rolled out by RK4", DirectShootingCapabilities()));
    methods.push_back(
        TranscriptionClass<HermiteSimpson>("compressed Hermite-Simpson collocation: states and "
                                           "controls at the knots, cubic states between",
                                           HermiteSimpsonCapabilities()));
  }
};

Registry& TheRegistry() {
  static Registry registry;
  return registry;
}

}  // namespace

std::vector<TranscriptionRegistration> RegisteredTranscriptions() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return {r.methods.begin(), r.methods.end()};
}

const TranscriptionRegistration* FindTranscription(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const TranscriptionRegistration& m : r.methods)
    if (m.name == name) return &m;
  return nullptr;
}

void RegisterTranscription(TranscriptionRegistration registration) {
  if (registration.name.empty())
    throw std::invalid_argument("RegisterTranscription: a method needs a name");
  if (!registration.make)
    throw std::invalid_argument("RegisterTranscription: '" + registration.name +
                                "' has no factory");
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const TranscriptionRegistration& m : r.methods)
    if (m.name == registration.name)
      throw std::invalid_argument("RegisterTranscription: a method named '" + registration.name +
                                  "' is registered already");
  r.methods.push_back(std::move(registration));
}

std::vector<std::string> TranscriptionMethodNames() {
  std::vector<std::string> names;
  for (const TranscriptionRegistration& m : RegisteredTranscriptions()) names.push_back(m.name);
  return names;
}

const TranscriptionCapabilities* CapabilitiesOf(const std::string& method) {
  const TranscriptionRegistration* m = FindTranscription(method);
  return m ? &m->capabilities : nullptr;
}

std::string MethodsWith(bool TranscriptionCapabilities::*flag) {
  std::string out;
  for (const TranscriptionRegistration& m : RegisteredTranscriptions())
    if (m.capabilities.*flag) out += (out.empty() ? "" : ", ") + m.name;
  return out;
}

const std::string& DefaultTrajoptMethod() {
  static const std::string name = HermiteSimpson::kMethodName;
  return name;
}

const std::string& DefaultNmpcMethod() {
  static const std::string name = DirectTranscription::kMethodName;
  return name;
}

std::string TranscriptionTableMarkdown() {
  const std::vector<std::pair<bool TranscriptionCapabilities::*, const char*>> columns = {
      {&TranscriptionCapabilities::state_bounds, "state bounds"},
      {&TranscriptionCapabilities::terminal_state_constraint, "terminal_state_constraint"},
      {&TranscriptionCapabilities::terminal_control_constraint, "terminal_control_constraint"},
      {&TranscriptionCapabilities::rk4_substeps, "nh"},
      {&TranscriptionCapabilities::control_hold_option, "control_hold"},
      {&TranscriptionCapabilities::initial_state_option, "initial_state"},
      {&TranscriptionCapabilities::threads, "threads"},
      {&TranscriptionCapabilities::midpoint_constraints, "at: knots_and_midpoints"},
      {&TranscriptionCapabilities::linear_controls, "controls linear in time"},
      {&TranscriptionCapabilities::sqp, "solver: sqp"},
  };
  std::string out =
      "\nTranscription methods (`controller.method`, `trajopt.method`) and what each "
      "supports:\n\n| method | description |";
  std::string rule = "|---|---|";
  for (const auto& column : columns) {
    out += fmt::format(" {} |", column.second);
    rule += "---|";
  }
  out += "\n" + rule + "\n";
  for (const TranscriptionRegistration& m : RegisteredTranscriptions()) {
    out += fmt::format("| {} | {} |", m.name, m.description);
    for (const auto& column : columns) out += m.capabilities.*column.first ? " yes |" : " no |";
    out += "\n";
  }
  return out;
}

void RequireSupported(const TranscriptionCapabilities& c, const std::string& method,
                      const OptimalControlProblem& problem) {
  const auto finite_any = [](const Eigen::VectorXd& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (std::isfinite(v(i))) return true;
    return false;
  };
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("{} does not support {}", method, what));
  };
  if (!c.state_bounds && (finite_any(problem.x_lower) || finite_any(problem.x_upper)))
    fail("state bounds (it has no state variables)");
  if (!c.terminal_state_constraint && problem.terminal_state_constraint)
    fail("a terminal state constraint");
  if (!c.terminal_control_constraint && problem.terminal_control_constraint)
    fail("a terminal control constraint (it has no control at the last knot)");
  if (!c.control_hold_option && problem.control_hold != OptimalControlProblem::ControlHold::kLinear)
    fail("control_hold zero_order (its controls are held over each interval already)");
  if (!c.midpoint_constraints && problem.path_constraints &&
      problem.path_constraints->has_midpoints())
    fail(fmt::format("path constraints at midpoints (at: knots_and_midpoints is {}'s)",
                     MethodsWith(&TranscriptionCapabilities::midpoint_constraints)));
  if (!c.initial_state_option &&
      problem.initial_state != OptimalControlProblem::InitialState::kConstraint)
    fail("initial_state bounds");
}

void RequireSupported(const std::string& method, const OptimalControlProblem& problem) {
  const TranscriptionRegistration* m = FindTranscription(method);
  if (!m) throw std::invalid_argument("unknown transcription method '" + method + "'");
  RequireSupported(m->capabilities, m->name, problem);
}

std::unique_ptr<Transcription> MakeTranscription(const std::string& method,
                                                 const OptimalControlProblem& problem) {
  const TranscriptionRegistration* m = FindTranscription(method);
  if (!m) {
    std::string names;
    const std::vector<std::string> all = TranscriptionMethodNames();
    for (std::size_t i = 0; i < all.size(); ++i)
      names += (i == 0 ? "" : i + 1 == all.size() ? " or " : ", ") + all[i];
    throw std::invalid_argument("unknown transcription method '" + method + "' (expected " + names +
                                ")");
  }
  std::unique_ptr<Transcription> transcription = m->make(problem);
  RequireSupported(m->capabilities, m->name, problem);
  return transcription;
}

}  // namespace nmpc
