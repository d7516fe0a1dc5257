#pragma once
// The scenario as written beside the results (scenario.resolved.yaml): it
// reruns from any directory and says everything the run used.

#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

/// A copy of `scenario` with every file path (reference and guess tables)
/// made absolute — relative paths are relative to the scenario file they
/// were written in — and every plant parameter written out (the defaults
/// beside the overrides), so that the copy reruns byte-identically from
/// anywhere and later changes of a default do not change what it means.
Scenario ResolvedForRerun(const Scenario& scenario);

}  // namespace nmpc
