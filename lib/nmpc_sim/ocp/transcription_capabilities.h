#pragma once
// What a transcription method supports: one value per method, held by its
// registration (transcription_registry.h; the built-in methods' values are
// the registrations in transcription_registry.cc, the one place the table is
// written; `nmpc-sim keys` and docs/scenarios.md print it from there). The scenario reader (which
// keys a method takes), the validator, the factory and the transcriptions' own constructors all ask
// it, so they cannot disagree.

namespace nmpc {

struct TranscriptionCapabilities {
  /// The NLP has state variables, so x_lower / x_upper bound them.
  bool state_bounds = false;
  /// terminal_state_constraint: x_N = x_ref,N.
  bool terminal_state_constraint = false;
  /// A control at the last knot, so terminal_control_constraint u_N = u_ref,N.
  bool terminal_control_constraint = false;
  /// The intervals are RK4 maps with nh substeps.
  bool rk4_substeps = false;
  /// The control_hold option (linear | zero_order) is read.
  bool control_hold_option = false;
  /// The initial_state option (constraint | bounds) is read.
  bool initial_state_option = false;
  /// The intervals' derivatives are evaluated on several threads.
  bool threads = false;
  /// Path constraints also at the interval midpoints (at: knots_and_midpoints).
  bool midpoint_constraints = false;
  /// The plan's controls interpolate linearly between knots (unless
  /// control_hold: zero_order); otherwise each u_k is held over its interval.
  bool linear_controls = false;
  /// The SQP solver takes its NLP (solvers/sqp_solver.h: stagewise RK4 maps).
  bool sqp = false;

  /// Variables of one NLP with horizon N, as Transcription lays them out:
  /// N controls (N + 1 with a control at the last knot), N + 1 states if it
  /// has state variables.
  double NlpVariables(int N, int nx, int nu) const {
    return double(N + (terminal_control_constraint ? 1 : 0)) * nu +
           (state_bounds ? double(N + 1) * nx : 0.0);
  }
};

}  // namespace nmpc
