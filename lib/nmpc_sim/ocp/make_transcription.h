#pragma once
// Transcription factory by method name.

#include <memory>
#include <string>
#include <vector>

#include "nmpc_sim/ocp/transcription.h"

namespace nmpc {

enum class TranscriptionMethod { kDirectTranscription, kDirectShooting, kHermiteSimpson };

/// "direct_transcription", "direct_shooting", "hermite_simpson".
const char* TranscriptionMethodName(TranscriptionMethod method);
/// The accepted method names, in documentation order.
const std::vector<std::string>& TranscriptionMethodNames();
/// Returns false (and leaves *method alone) for an unknown name.
[[nodiscard]] bool ParseTranscriptionMethod(const std::string& name, TranscriptionMethod* method);

/// Throws std::invalid_argument for an invalid problem or an option the
/// method does not support (e.g. terminal constraints with direct shooting).
std::unique_ptr<Transcription> MakeTranscription(TranscriptionMethod method,
                                                 const OptimalControlProblem& problem);
/// As above; also throws std::invalid_argument for an unknown method name.
std::unique_ptr<Transcription> MakeTranscription(const std::string& method,
                                                 const OptimalControlProblem& problem);

}  // namespace nmpc
