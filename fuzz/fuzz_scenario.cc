// libFuzzer target: arbitrary bytes -> nmpc::LoadScenarioFromString (YAML
// parsing, the typed reader, validation and the located error messages),
// with command-line overrides taken from the input itself.
//
// Input layout: a scenario, then optionally trailing lines that are
// overrides, exactly as the command line takes them:
//   --set key.path=value       (nmpc::ParseOverride)
//   --grid key.path=v1,v2,...  (nmpc::ParseSweepGrid; each value is loaded
//                               as one sweep point, the first four at most)
// Those lines are cut off the end of the input; the rest is the scenario.
//
// Expected outcomes: a valid Scenario, or nmpc::ScenarioError / another
// std::exception (bad input rejected). Anything else -- a crash, undefined
// behaviour, a leak, an exception of another type -- is a bug. A valid
// scenario must also write back (WriteScenarioYaml) to text that reads back,
// and a rejection must carry at least one issue.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "nmpc_sim/runner/controllers/built_in_controllers.h"
#include "nmpc_sim/runner/sweep.h"
#include "nmpc_sim/scenario/scenario_io.h"

namespace {

void LoadOnce(const std::string& yaml, const std::vector<nmpc::ScenarioOverride>& overrides) {
  try {
    const nmpc::Scenario scenario = nmpc::LoadScenarioFromString(yaml, "fuzz.yaml", overrides);
    // A scenario that was accepted must serialise, and its resolved form
    // must be accepted too (the resolved file of every run reads back).
    const std::string resolved = nmpc::WriteScenarioYaml(scenario);
    try {
      (void)nmpc::LoadScenarioFromString(resolved, "fuzz.resolved.yaml");
    } catch (const nmpc::ScenarioError& e) {
      std::fprintf(stderr,
                   "accepted scenario's resolved form is rejected:\n%s\n--- resolved:\n%s\n",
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
}

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  nmpc::RegisterBuiltInControllers();  // once; later calls return at once
  std::string yaml(reinterpret_cast<const char*>(data), size);
  // Trailing override lines, last first.
  std::vector<std::string> sets, grids;
  while (true) {
    const size_t end = !yaml.empty() && yaml.back() == '\n' ? yaml.size() - 1 : yaml.size();
    const size_t start = end == 0 ? std::string::npos : yaml.rfind('\n', end - 1);
    const size_t begin = start == std::string::npos ? 0 : start + 1;
    const std::string line = yaml.substr(begin, end - begin);
    if (StartsWith(line, "--set ")) sets.insert(sets.begin(), line.substr(6));
    else if (StartsWith(line, "--grid ")) grids.insert(grids.begin(), line.substr(7));
    else break;
    yaml.resize(begin);
    if (sets.size() + grids.size() > 16) break;  // enough for any case
  }
  std::vector<nmpc::ScenarioOverride> overrides;
  for (const auto& s : sets) {
    try {
      overrides.push_back(nmpc::ParseOverride(s));
    } catch (const std::exception&) {
      // A malformed --set is refused before any scenario is read.
    }
  }
  if (grids.empty()) {
    LoadOnce(yaml, overrides);
    return 0;
  }
  for (const auto& g : grids) {
    nmpc::SweepGrid grid;
    try {
      grid = nmpc::ParseSweepGrid(g);
    } catch (const std::exception&) {
      continue;  // a malformed --grid is refused before any scenario is read
    }
    for (size_t i = 0; i < grid.values.size() && i < 4; ++i) {
      std::vector<nmpc::ScenarioOverride> point = overrides;
      point.push_back({grid.path, grid.values[i]});
      LoadOnce(yaml, point);
    }
  }
  return 0;
}
