#pragma once
// Per-state and per-control vectors written by name.
//
// Every scenario key that takes one value per state or per control (x0,
// state and control bounds, goals, equilibria, the constant reference, the
// constant control and guess, the diagonal of a weight) may be a map
// {name: value} by the plant's declared names instead of a list by position:
//
//   x_upper: {theta: 3.2, omega: 8}
//
// A name the map leaves out takes the key's default: no bound (-inf / +inf)
// for bounds, 0 for weights, goals, equilibria and the constant reference.
// A key with no default — plant.x0, controller.u (constant) and a constant
// guess's value — must name every state (control). The names are the
// plant's: an equations plant's `states` / `controls`, a built-in plant's
// from its registration (`nmpc-sim keys`). An unknown name is a located
// error with "did you mean"; a control named where a state is expected (or
// the reverse) says so.
//
// ResolveNamedVectors turns each map into the positional vector it means
// (by_name emptied), so that everything after reading — the validator, the
// runners, the resolved scenario (which writes positions) — sees positions
// only. A map that cannot be resolved (an error reported here, or a plant
// whose names are unknown because its type is wrong) is left unset.

#include <vector>

#include "nmpc_sim/scenario/scenario.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/scenario/scenario_validate.h"

namespace nmpc {

void ResolveNamedVectors(Scenario* scenario, const ScenarioMarks& marks,
                         std::vector<ScenarioIssue>* issues);

}  // namespace nmpc
