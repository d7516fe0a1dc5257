// libFuzzer target: arbitrary bytes -> nmpc::LoadScenarioFromString (YAML
// parsing, the typed reader, validation and the located error messages).
//
// Expected outcomes: a valid Scenario, or nmpc::ScenarioError / another
// std::exception (bad input rejected). Anything else -- a crash, undefined
// behaviour, a leak, an exception of another type -- is a bug. A valid
// scenario must also write back (WriteScenarioYaml) to text that reads back.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "nmpc_sim/scenario/scenario_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nmpc::Scenario scenario = nmpc::LoadScenarioFromString(text, "fuzz.yaml");
    // A scenario that was accepted must serialise, and its resolved form
    // must be accepted too (the resolved file of every run reads back).
    const std::string resolved = nmpc::WriteScenarioYaml(scenario);
    try {
      (void)nmpc::LoadScenarioFromString(resolved, "fuzz.resolved.yaml");
    } catch (const nmpc::ScenarioError& e) {
      std::fprintf(stderr, "accepted scenario's resolved form is rejected:\n%s\n--- resolved:\n%s\n",
                   e.what(), resolved.c_str());
      std::abort();
    }
  } catch (const nmpc::ScenarioError& e) {
    if (e.issues().empty()) {
      std::fprintf(stderr, "ScenarioError without issues\n");
      std::abort();
    }
    for (const auto& issue : e.issues()) (void)issue.ToString();
  } catch (const std::exception&) {
    // Rejected by a library check (still an expected outcome).
  }
  // Any other exception type propagates: libFuzzer reports it as a crash.
  return 0;
}
