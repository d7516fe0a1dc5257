#pragma once
// The scenario's text before it is read as YAML: well-formed UTF-8 without a
// NUL byte, and exactly one YAML document. Internal to the scenario reader
// and the --set overrides (scenario_reader.cc, scenario_overrides.cc).

#include <cstddef>
#include <string>
#include <vector>

#include "nmpc_sim/scenario/scenario_io.h"

namespace nmpc {

/// The offset of the first byte of `text` that is not well-formed UTF-8
/// (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF), or
/// std::string::npos.
std::size_t FirstInvalidUtf8(const std::string& text);

/// Rejects a NUL byte or ill-formed UTF-8 anywhere in the file, located at its
/// line and column: false, with one issue, if found.
bool CheckScenarioText(const std::string& text, const std::string& file,
                       std::vector<ScenarioIssue>* issues);

/// YAML::Load reads the first document and ignores the rest: a second one
/// (after a '---' line) is an issue where it starts.
void CheckSingleDocument(const std::string& yaml, const std::string& file,
                         std::vector<ScenarioIssue>* issues);

}  // namespace nmpc
