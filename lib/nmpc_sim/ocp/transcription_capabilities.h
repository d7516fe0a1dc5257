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
};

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
