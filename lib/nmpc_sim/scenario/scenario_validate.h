#pragma once
// Semantic checks of a parsed scenario: sizes for the chosen plant, signs,
// bounds, definiteness of weights, table shapes, memory limits.

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "nmpc_sim/scenario/scenario.h"
#include "nmpc_sim/scenario/scenario_io.h"

namespace nmpc {

/// key path -> (line, column), 1-based, recorded while reading.
using ScenarioMarks = std::map<std::string, std::pair<int, int>>;

/// Limits that keep a scenario from exhausting memory.
struct ScenarioLimits {
  static constexpr int kMaxHorizon = 100000;
  static constexpr double kMaxRows = 1e7;
};

void ValidateScenario(const Scenario& scenario, const ScenarioMarks& marks,
                      std::vector<ScenarioIssue>* issues);

/// Resolves a path relative to the scenario file's folder.
std::string ResolveScenarioPath(const Scenario& scenario, const std::string& path);

/// " (did you mean 'x'?)" or "".
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace nmpc
