// Fuzz regressions: every input the scenario fuzzer (fuzz/fuzz_scenario.cc)
// ever crashed on is kept in tests/data/fuzz_regressions/ and replayed here
// through the same entry point. Each must load or be rejected with a
// ScenarioError (or another std::exception) -- never crash. Under the
// sanitizer build (scripts/test_sanitized.sh) this also checks for UB and leaks.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "nmpc_sim/scenario/scenario_io.h"

namespace fs = std::filesystem;

namespace {
std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The fuzz target's body: returns "ok", "rejected" or "exception" (or what
// went wrong when an accepted scenario's resolved form does not read back).
std::string Load(const std::string& bytes) {
  try {
    const nmpc::Scenario s = nmpc::LoadScenarioFromString(bytes, "fuzz.yaml");
    // An accepted scenario's resolved form must read back.
    try {
      (void)nmpc::LoadScenarioFromString(nmpc::WriteScenarioYaml(s), "fuzz.resolved.yaml");
    } catch (const std::exception& e) {
      return std::string("resolved form rejected: ") + e.what();
    }
    return "ok";
  } catch (const nmpc::ScenarioError& e) {
    REQUIRE(!e.issues().empty());
    return "rejected";
  } catch (const std::exception&) {
    return "exception";
  }
}
}  // namespace

TEST_CASE("fuzz regressions: every kept reproducer loads or is rejected cleanly", "[fuzz]") {
  const fs::path dir = fs::path(NMPC_SIM_SOURCE_DIR) / "tests/data/fuzz_regressions";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
    ++count;
    INFO(entry.path().filename().string());
    std::string outcome;
    REQUIRE_NOTHROW(outcome = Load(ReadBytes(entry.path())));
    CHECK((outcome == "ok" || outcome == "rejected" || outcome == "exception"));
  }
  INFO("reproducers replayed: " << count);
  SUCCEED();
}
