#pragma once
// Semantic checks of a parsed scenario: sizes for the chosen plant, signs,
// bounds, definiteness of weights, table shapes, memory limits.

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "nmpc_sim/scenario/scenario.h"
#include "nmpc_sim/scenario/scenario_io.h"

namespace nmpc {

/// key path -> (line, column), 1-based, recorded while reading.
using ScenarioMarks = std::map<std::string, std::pair<int, int>>;

/// Sets issue's line and column from the closest recorded mark: the key
/// path itself or its nearest parent (a.b[2].c -> a.b[2] -> a.b -> a).
inline void LocateIssue(const ScenarioMarks& marks, const std::string& path, ScenarioIssue* issue) {
  for (std::string p = path;;) {
    const auto it = marks.find(p);
    if (it != marks.end()) {
      issue->line = it->second.first;
      issue->column = it->second.second;
      return;
    }
    const auto dot = p.find_last_of(".[");
    if (dot == std::string::npos) return;
    p = p.substr(0, dot);
  }
}

/// Limits that keep a scenario from exhausting memory or running for hours:
/// each is checked before anything of that size is allocated, and a
/// scenario beyond one is refused with a located error (docs/scenarios.md,
/// "Limits").
struct ScenarioLimits {
  static constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;  ///< scenario file: 1 MiB
  static constexpr long kMaxListLength = 100000;     ///< items of any list (x0, times, values, ...)
  static constexpr long kMaxMatrixDimension = 1000;  ///< rows of a weight matrix or diagonal
  static constexpr int kMaxHorizon = 10000;          ///< N of controller and trajopt
  static constexpr int kMaxSubsteps = 1000;          ///< nh
  static constexpr double kMaxHorizonSteps = 1e6;    ///< N x nh: RK4 steps of one evaluation
  static constexpr double kMaxNlpVariables = 1e6;    ///< variables of one NLP
  static constexpr double kMaxRows = 1e6;            ///< controller samples; trajectory rows
  static constexpr double kMaxPlanRows = 1e6;        ///< plans.csv rows: samples x (N + 1)
  static constexpr double kMaxClosedLoopVariables = 1e8;  ///< samples x NLP variables
  static constexpr double kMaxIntegratorSteps = 1e7;      ///< (t_end - t0) / max_step
  static constexpr std::size_t kMaxIssues = 100;          ///< errors listed (then "N more")
  static constexpr double kMinTolerance = 1e-14;          ///< rtol, atol, tol in [min, max)
  static constexpr double kMaxTolerance = 1.0;
};

void ValidateScenario(const Scenario& scenario, const ScenarioMarks& marks,
                      std::vector<ScenarioIssue>* issues);

/// Resolves a path relative to the scenario file's folder.
std::string ResolveScenarioPath(const Scenario& scenario, const std::string& path);

/// A user's text as a message quotes it: control characters escaped as \xNN,
/// at most 64 bytes of it, then "... (N bytes)".
std::string ShownText(const std::string& text);

/// " (did you mean 'x'?)" or "" (no suggestion for a word over 64 bytes).
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace nmpc
