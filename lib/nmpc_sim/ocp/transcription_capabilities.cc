#include "nmpc_sim/ocp/transcription_capabilities.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace nmpc {

const TranscriptionCapabilities& CapabilitiesOf(TranscriptionMethod method) {
  static const TranscriptionCapabilities kDirectTranscription = [] {
    TranscriptionCapabilities c;
    c.state_bounds = c.terminal_state_constraint = c.rk4_substeps = c.initial_state_option =
        c.threads = c.sqp = true;
    return c;
  }();
  static const TranscriptionCapabilities kDirectShooting = [] {
    TranscriptionCapabilities c;
    c.rk4_substeps = c.threads = true;
    return c;
  }();
  static const TranscriptionCapabilities kHermiteSimpson = [] {
    TranscriptionCapabilities c;
    c.state_bounds = c.terminal_state_constraint = c.terminal_control_constraint =
        c.control_hold_option = c.midpoint_constraints = c.linear_controls = c.sqp = true;
    return c;
  }();
  switch (method) {
    case TranscriptionMethod::kDirectTranscription: return kDirectTranscription;
    case TranscriptionMethod::kDirectShooting: return kDirectShooting;
    case TranscriptionMethod::kHermiteSimpson: return kHermiteSimpson;
  }
  throw std::logic_error("CapabilitiesOf: unknown TranscriptionMethod");
}

const TranscriptionCapabilities* CapabilitiesOf(const std::string& method) {
  TranscriptionMethod m;
  if (!ParseTranscriptionMethod(method, &m)) return nullptr;
  return &CapabilitiesOf(m);
}

std::string MethodsWith(bool TranscriptionCapabilities::*flag) {
  std::string out;
  for (const std::string& name : TranscriptionMethodNames())
    if (CapabilitiesOf(name)->*flag) out += (out.empty() ? "" : ", ") + name;
  return out;
}

void RequireSupported(TranscriptionMethod method, const OptimalControlProblem& problem) {
  const TranscriptionCapabilities& c = CapabilitiesOf(method);
  const char* name = TranscriptionMethodName(method);
  const auto finite_any = [](const Eigen::VectorXd& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (std::isfinite(v(i))) return true;
    return false;
  };
  const auto fail = [&](const char* what) {
    throw std::invalid_argument(fmt::format("{} does not support {}", name, what));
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
    fail("path constraints at midpoints (at: knots_and_midpoints is hermite_simpson's)");
  if (!c.initial_state_option &&
      problem.initial_state != OptimalControlProblem::InitialState::kConstraint)
    fail("initial_state bounds");
}

}  // namespace nmpc
