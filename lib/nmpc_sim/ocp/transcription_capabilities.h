#pragma once
// What each transcription supports, in one table: the scenario reader (which
// keys a method takes), the validator and the transcriptions' own
// constructors all ask it, so the three cannot disagree.
//
//                               DT    DS    HS
//   state variables (bounds)    yes   no    yes
//   terminal state constraint   yes   no    yes
//   control at the last knot    no    no    yes   (terminal control constraint)
//   RK4 substeps nh             yes   yes   no
//   control_hold option         no    no    yes
//   initial_state option        yes   no    no
//   derivative threads          yes   yes   no
//   path constraints            yes   yes   yes
//   ... at midpoints            no    no    yes   (at: knots_and_midpoints)
//   controls linear in time     no    no    yes   (unless control_hold: zero_order)
//   solver sqp                  yes   no    yes   (solvers/sqp_solver.h)
//
// With the names (transcription_method.cc) and the factory
// (make_transcription.cc) this is the transcriptions' registry: no other
// file of the library names a method.

#include <string>

#include "nmpc_sim/ocp/make_transcription.h"
#include "nmpc_sim/ocp/optimal_control_problem.h"

namespace nmpc {

struct TranscriptionCapabilities {
  bool state_bounds = false;
  bool terminal_state_constraint = false;
  bool terminal_control_constraint = false;
  bool rk4_substeps = false;
  bool control_hold_option = false;
  bool initial_state_option = false;
  bool threads = false;
  bool midpoint_constraints = false;
  /// The plan's controls interpolate linearly between knots (unless
  /// control_hold: zero_order); otherwise each u_k is held over its interval.
  bool linear_controls = false;
  /// The SQP solver takes its NLP (stagewise RK4 maps).
  bool sqp = false;

  /// Variables of one NLP with horizon N, as Transcription lays them out:
  /// N controls (N + 1 with a control at the last knot), N + 1 states if it
  /// has state variables.
  double NlpVariables(int N, int nx, int nu) const {
    return double(N + (terminal_control_constraint ? 1 : 0)) * nu +
           (state_bounds ? double(N + 1) * nx : 0.0);
  }
};

/// The methods whose capabilities have `flag` set, as "a, b" (for messages).
std::string MethodsWith(bool TranscriptionCapabilities::*flag);

const TranscriptionCapabilities& CapabilitiesOf(TranscriptionMethod method);
/// Null for an unknown method name.
const TranscriptionCapabilities* CapabilitiesOf(const std::string& method);

/// Throws std::invalid_argument naming the first option of `problem` the
/// method does not support (state bounds with direct shooting, a terminal
/// control constraint without a last-knot control, a control_hold other
/// than linear outside Hermite-Simpson, an initial_state other than
/// constraint outside direct transcription). Every transcription's
/// constructor calls it.
void RequireSupported(TranscriptionMethod method, const OptimalControlProblem& problem);

}  // namespace nmpc
