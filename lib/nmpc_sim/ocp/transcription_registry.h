#pragma once
// The transcription registry: the one list of the transcription methods a
// scenario's `method` can name. Everything that needs to know which methods
// exist or what one supports -- the scenario's choice lists and per-method
// keys, `nmpc-sim keys`, docs/scenarios.md, the validator's capability
// rules, the SQP solver's check, the factory, the generic tests -- reads it.
// A new method is its class plus one registration line in
// transcription_registry.cc (or, from a program linking the library, one
// RegisterTranscription call before scenarios are read).
//
// A registration carries the method's name, a one-line description, its
// capabilities (transcription_capabilities.h) and a factory. The factory
// enforces the capabilities: MakeTranscription throws for an option of the
// problem the registration does not claim, whatever the class's own
// constructor checks.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nmpc_sim/ocp/optimal_control_problem.h"
#include "nmpc_sim/ocp/transcription.h"
#include "nmpc_sim/ocp/transcription_capabilities.h"
#include "nmpc_sim/ocp/transcription_defaults.h"

namespace nmpc {

struct TranscriptionRegistration {
  std::string name;         ///< scenario method, Transcription::method_name()
  std::string description;  ///< one line, for docs
  TranscriptionCapabilities capabilities;
  /// Throws std::invalid_argument for an invalid problem.
  std::function<std::unique_ptr<Transcription>(const OptimalControlProblem&)> make;
};

/// The registration of a Transcription subclass T with a constructor
/// T(const OptimalControlProblem&) and a static `kMethodName`.
template <class T>
TranscriptionRegistration TranscriptionClass(std::string description,
                                             const TranscriptionCapabilities& capabilities) {
  TranscriptionRegistration r;
  r.name = T::kMethodName;
  r.description = std::move(description);
  r.capabilities = capabilities;
  r.make = [](const OptimalControlProblem& problem) -> std::unique_ptr<Transcription> {
    return std::make_unique<T>(problem);
  };
  return r;
}

/// Every registered method: the built-in ones in documentation order, then
/// those added by RegisterTranscription, in the order added.
std::vector<TranscriptionRegistration> RegisteredTranscriptions();
/// The registration named `name`, or nullptr.
const TranscriptionRegistration* FindTranscription(const std::string& name);
/// Adds a method (a program's own; call before reading scenarios). Throws
/// std::invalid_argument if the name is taken or empty or there is no
/// factory. Thread-safe; registrations live until the program ends.
void RegisterTranscription(TranscriptionRegistration registration);

/// The registered names, in registration order (the scenario's choices).
std::vector<std::string> TranscriptionMethodNames();
/// Null for an unknown method name.
const TranscriptionCapabilities* CapabilitiesOf(const std::string& method);
/// The methods whose capabilities have `flag` set, as "a, b" (for messages).
std::string MethodsWith(bool TranscriptionCapabilities::*flag);

/// The registered methods and their capabilities as a Markdown table (the
/// end of `nmpc-sim keys` and docs/scenarios.md).
std::string TranscriptionTableMarkdown();

/// Throws std::invalid_argument naming the first option of `problem` that a
/// method with capabilities `c` (named `method` in the message) does not
/// support: state bounds without state variables, a terminal state
/// constraint, a terminal control constraint without a last-knot control,
/// a control_hold other than linear, path constraints at midpoints, an
/// initial_state other than constraint. Every built-in transcription's
/// constructor calls it with its registration, and so does MakeTranscription.
void RequireSupported(const TranscriptionCapabilities& c, const std::string& method,
                      const OptimalControlProblem& problem);
/// As above with the registration of `method` (std::invalid_argument for
/// an unknown method).
void RequireSupported(const std::string& method, const OptimalControlProblem& problem);

/// Builds the registered method `method` for `problem`. Throws
/// std::invalid_argument for an unknown method (listing the registered
/// ones), an invalid problem or an option the method does not support.
std::unique_ptr<Transcription> MakeTranscription(const std::string& method,
                                                 const OptimalControlProblem& problem);

}  // namespace nmpc
