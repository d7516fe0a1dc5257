#pragma once
// Applying the command line's --set key.path=value overrides to the scenario's
// YAML tree before it is read (ParseOverride, the text's own checks:
// scenario_io.h). Internal to scenario_reader.cc.

#include <string>
#include <vector>

#include "nmpc_sim/scenario/scenario_io.h"

namespace YAML {
class Node;
}  // namespace YAML

namespace nmpc {

/// Applies key.path=value to the tree (creating maps as needed). A path
/// component may index into a list the scenario already holds: name[i] (or
/// name[i][j] for a list of lists); an index into a missing list, a value that
/// is not a list, or past its end is an issue, with the list's place in the
/// file. An empty value, a control character or ill-formed UTF-8 in the path
/// or the value is an issue too (the tree is then left as it was).
void ApplyOverride(const YAML::Node& root, const ScenarioOverride& o, const std::string& file,
                   std::vector<ScenarioIssue>* issues);

}  // namespace nmpc
