#pragma once
// A dummy transcription for the registry tests: direct transcription under
// another name, claiming fewer capabilities (no threads, no SQP, no
// initial_state option). It exists only to show that a new method is one
// file plus one RegisterTranscription line (test_registry_dummies.cc), and
// that the capabilities of the registration -- not the class's -- are what
// the scenario reader, the validator and the factory enforce.

#include "nmpc_sim/ocp/direct_transcription.h"
#include "nmpc_sim/ocp/transcription_registry.h"

namespace dummies {

class RenamedDirectTranscription : public nmpc::DirectTranscription {
 public:
  static constexpr const char* kMethodName = "dummy_direct";
  using DirectTranscription::DirectTranscription;
  const char* method_name() const override { return kMethodName; }

  static nmpc::TranscriptionCapabilities Capabilities() {
    nmpc::TranscriptionCapabilities c = *nmpc::CapabilitiesOf(DirectTranscription::kMethodName);
    c.threads = c.sqp = c.initial_state_option = false;
    return c;
  }
};

}  // namespace dummies
