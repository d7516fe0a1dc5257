#include "nmpc_sim/ocp/make_transcription.h"

#include <stdexcept>

#include "nmpc_sim/ocp/direct_shooting.h"
#include "nmpc_sim/ocp/direct_transcription.h"
#include "nmpc_sim/ocp/hermite_simpson.h"

namespace nmpc {

std::unique_ptr<Transcription> MakeTranscription(TranscriptionMethod method,
                                                 const OptimalControlProblem& problem) {
  switch (method) {
    case TranscriptionMethod::kDirectTranscription:
      return std::make_unique<DirectTranscription>(problem);
    case TranscriptionMethod::kDirectShooting:
      return std::make_unique<DirectShooting>(problem);
    case TranscriptionMethod::kHermiteSimpson:
      return std::make_unique<HermiteSimpson>(problem);
  }
  throw std::invalid_argument("unknown transcription method");
}

std::unique_ptr<Transcription> MakeTranscription(const std::string& method,
                                                 const OptimalControlProblem& problem) {
  TranscriptionMethod m;
  if (!ParseTranscriptionMethod(method, &m))
    throw std::invalid_argument("unknown transcription method '" + method +
                                "' (expected direct_transcription, direct_shooting or "
                                "hermite_simpson)");
  return MakeTranscription(m, problem);
}

}  // namespace nmpc
