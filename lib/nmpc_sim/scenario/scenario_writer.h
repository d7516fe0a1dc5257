#pragma once
// How the scenario writer (WriteScenarioYaml, scenario_io.h) spells single
// values, for the documenter's defaults (scenario_documenter.cc).

#include <string>

#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

/// A number as written: shortest round-trip text, +-infinity as .inf / -.inf.
std::string ScenarioNumberText(double v);

/// A vector or matrix as written, in YAML flow style (e.g. [1, 2] or 0.5).
std::string ScenarioValueText(const VectorSpec& v);
std::string ScenarioValueText(const MatrixSpec& m);

}  // namespace nmpc
