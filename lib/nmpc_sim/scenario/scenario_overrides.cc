// The --set key.path=value overrides: parsed from the command line
// (ParseOverride, scenario_io.h), checked as the file's text is, and applied
// to the YAML tree before it is read (ApplyOverride, scenario_overrides.h).
#include "nmpc_sim/scenario/scenario_overrides.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "nmpc_sim/scenario/scenario_text.h"
#include "nmpc_sim/scenario/scenario_validate.h"

namespace nmpc {

namespace {

// An override's text is checked as the file's is: an empty value would set
// the key to null, which reads as "not given" and silently restores the
// default; control characters and ill-formed UTF-8 are refused.
bool CheckOverrideText(const ScenarioOverride& o, const std::string& file,
                       std::vector<ScenarioIssue>* issues) {
  if (o.value.find_first_not_of(" \t") == std::string::npos) {
    issues->push_back({file, 0, 0, o.path,
                       "expected a value after '=' (to restore the default, remove the --set)"});
    return false;
  }
  for (const std::string* text : {&o.path, &o.value}) {
    for (const char ch : *text) {
      const unsigned char c = static_cast<unsigned char>(ch);
      if (c < 0x20 || c == 0x7f) {
        issues->push_back({file, 0, 0, o.path,
                           fmt::format("expected printable text, found the control character "
                                       "\\x{:02x} in '{}'",
                                       c, ShownText(*text))});
        return false;
      }
    }
    if (FirstInvalidUtf8(*text) != std::string::npos) {
      issues->push_back(
          {file, 0, 0, o.path, fmt::format("expected UTF-8 text, found '{}'", ShownText(*text))});
      return false;
    }
  }
  return true;
}

}  // namespace

// Applies key.path=value to the tree (creating maps as needed). A path
// component may index into a list the scenario already holds: name[i] (or
// name[i][j] for a list of lists); an index into a missing list, a value that
// is not a list, or past its end is an issue, with the list's place in the file.
void ApplyOverride(const YAML::Node& root, const ScenarioOverride& o, const std::string& file,
                   std::vector<ScenarioIssue>* issues) {
  auto fail = [&](const std::string& message) {
    issues->push_back({file, 0, 0, o.path, "--set: " + message});
  };
  struct Step {
    std::string key;
    std::vector<std::size_t> indices;
  };
  std::vector<Step> steps;
  std::stringstream ss(o.path);
  if (!CheckOverrideText(o, file, issues)) return;
  for (std::string k; std::getline(ss, k, '.');) {
    Step step;
    const auto open = k.find('[');
    step.key = k.substr(0, open);
    for (auto pos = open; pos != std::string::npos && pos < k.size();) {
      const auto close = k.find(']', pos);
      const std::string digits =
          close == std::string::npos ? "" : k.substr(pos + 1, close - pos - 1);
      if (k[pos] != '[' || digits.empty() || digits.size() > 9 ||
          !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        fail(fmt::format("malformed key path '{}': expected name or name[index] (index 0, 1, ...)",
                         o.path));
        return;
      }
      step.indices.push_back(std::stoul(digits));
      pos = close + 1;
    }
    if (step.key.empty()) {
      fail(fmt::format("malformed key path '{}'", o.path));
      return;
    }
    steps.push_back(step);
  }
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception&) {
    issues->push_back({file, 0, 0, o.path,
                       fmt::format("--set value '{}' is not valid YAML", ShownText(o.value))});
    return;
  }
  auto where = [](const YAML::Node& n) {
    return n.Mark().is_null()
               ? std::string()
               : fmt::format(" (line {}:{})", n.Mark().line + 1, n.Mark().column + 1);
  };
  // Handles, never reassigned: assigning one yaml-cpp node to another would
  // rewrite the tree.
  std::vector<YAML::Node> chain{root};
  std::string walked;
  for (size_t i = 0; i < steps.size(); ++i) {
    const Step& step = steps[i];
    const bool last = i + 1 == steps.size();
    if (!chain.back().IsMap()) {
      fail(fmt::format("'{}' is not a map{}", walked, where(chain.back())));
      return;
    }
    walked += (walked.empty() ? "" : ".") + step.key;
    if (step.indices.empty() && last) {
      chain.back()[step.key] = value;
      return;
    }
    YAML::Node next = chain.back()[step.key];
    if (step.indices.empty()) {
      if (next && !next.IsNull() && !next.IsMap()) {
        fail(fmt::format("'{}' is not a map{}", step.key, where(next)));
        return;
      }
      if (!next || next.IsNull()) {
        chain.back()[step.key] = YAML::Node(YAML::NodeType::Map);
        next = chain.back()[step.key];
      }
      chain.push_back(next);
      continue;
    }
    if (!next || next.IsNull()) {
      fail(
          fmt::format("'{}' is not set in the scenario, so it has no element [{}]; set the whole "
                      "list instead (--set {}=[...])",
                      walked, step.indices.front(), walked));
      return;
    }
    chain.push_back(next);
    for (size_t j = 0; j < step.indices.size(); ++j) {
      const YAML::Node seq = chain.back();
      const std::size_t index = step.indices[j];
      if (!seq.IsSequence()) {
        fail(fmt::format("'{}' is not a list{}, so it has no element [{}]", walked, where(seq),
                         index));
        return;
      }
      if (index >= seq.size()) {
        fail(fmt::format("index [{}] is out of range: '{}'{} has {} element{}", index, walked,
                         where(seq), seq.size(), seq.size() == 1 ? "" : "s"));
        return;
      }
      walked += fmt::format("[{}]", index);
      if (last && j + 1 == step.indices.size()) {
        chain.back()[index] = value;
        return;
      }
      chain.push_back(chain.back()[index]);
    }
  }
}

ScenarioOverride ParseOverride(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set expects key.path=value, found '" + text + "'");
  ScenarioOverride o{text.substr(0, eq), text.substr(eq + 1)};
  if (o.value.find_first_not_of(" \t") == std::string::npos)
    throw std::invalid_argument("--set " + o.path + "=: empty value (give a YAML value, e.g. " +
                                o.path + "='' for an empty string)");
  if (o.path.front() == '.' || o.path.back() == '.' || o.path.find("..") != std::string::npos)
    throw std::invalid_argument("--set: malformed key path '" + o.path + "'");
  return o;
}

}  // namespace nmpc
