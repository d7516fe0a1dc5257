#pragma once
// Reading, validating, writing and documenting scenarios. Implemented by
// concept: scenario_reader.cc (LoadScenario*), scenario_overrides.cc
// (ParseOverride and applying --set), scenario_writer.cc (WriteScenarioYaml),
// scenario_documenter.cc (DescribeScenarioKeys, ScenarioKeysMarkdown),
// scenario_issue.cc (ScenarioIssue, ScenarioError), scenario_text.cc (the
// text's UTF-8 and one-document checks).

#include <stdexcept>
#include <string>
#include <vector>

#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

/// One problem found in a scenario, located in its file.
struct ScenarioIssue {
  std::string file;
  int line = 0;                  ///< 1-based; 0 if unknown
  int column = 0;                ///< 1-based
  std::string path;              ///< key path, e.g. controller.Q
  std::string message;           ///< "expected ..., found ..."
  std::string ToString() const;  ///< file:line:column: path: message
};

/// Thrown by LoadScenario with every problem found (not only the first).
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<ScenarioIssue> issues);
  const std::vector<ScenarioIssue>& issues() const { return issues_; }

 private:
  std::vector<ScenarioIssue> issues_;
};

/// A command-line override: key.path=value (value parsed as YAML).
struct ScenarioOverride {
  std::string path;
  std::string value;
};

/// Parses "key.path=value"; throws std::invalid_argument when malformed.
ScenarioOverride ParseOverride(const std::string& text);

/// Reads, applies the overrides, and validates; throws ScenarioError.
Scenario LoadScenario(const std::string& path, const std::vector<ScenarioOverride>& overrides = {});

/// Same, from text (file_label names it in messages).
Scenario LoadScenarioFromString(const std::string& yaml, const std::string& file_label,
                                const std::vector<ScenarioOverride>& overrides = {});

/// The resolved scenario (every default filled in) as YAML text.
std::string WriteScenarioYaml(const Scenario& scenario);

/// One documented key of the format.
struct ScenarioKeyDoc {
  std::string path;  ///< e.g. controller[type=nmpc].N
  std::string type;  ///< number, integer, bool, string, one of ..., vector, matrix, ...
  std::string default_value;
  std::string doc;
  bool required = false;
};
std::vector<ScenarioKeyDoc> DescribeScenarioKeys();

/// Every key (type, default, meaning) and every plant parameter as Markdown
/// tables: the generated part of docs/scenarios.md.
std::string ScenarioKeysMarkdown();

}  // namespace nmpc
