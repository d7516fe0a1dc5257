// The transcription methods' names (declared in make_transcription.h), in a
// unit of their own: the scenario reader and the fuzz target need the names
// without the transcriptions themselves.
#include <string>
#include <vector>

#include "nmpc_sim/ocp/make_transcription.h"

namespace nmpc {

const char* TranscriptionMethodName(TranscriptionMethod method) {
  switch (method) {
    case TranscriptionMethod::kDirectTranscription: return "direct_transcription";
    case TranscriptionMethod::kDirectShooting: return "direct_shooting";
    case TranscriptionMethod::kHermiteSimpson: return "hermite_simpson";
  }
  return "unknown";
}

const std::vector<std::string>& TranscriptionMethodNames() {
  static const std::vector<std::string> names = {"direct_transcription", "direct_shooting",
                                                 "hermite_simpson"};
  return names;
}

bool ParseTranscriptionMethod(const std::string& name, TranscriptionMethod* method) {
  for (TranscriptionMethod m : {TranscriptionMethod::kDirectTranscription,
                                TranscriptionMethod::kDirectShooting,
                                TranscriptionMethod::kHermiteSimpson}) {
    if (name == TranscriptionMethodName(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

}  // namespace nmpc
