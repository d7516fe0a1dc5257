#pragma once
// Whether Ipopt can actually use a linear solver.
//
// Ipopt's option registry lists every linear solver Ipopt knows by name
// (ma27, ma57, ma77, ma86, ma97, pardiso, wsmp, mumps, custom), whether or not
// this build can load it: Debian's coinor-libipopt is built with MUMPS and
// loads the HSL solvers at run time from a separate library (libhsl.so, not
// shipped), so `linear_solver: ma27` passes the registry and then every solve
// stops with Invalid_Option (or, for ma97, Ipopt 3.11 ends the process).
// The probe first asks Ipopt's HSL loader (HSLLoader.h: LSL_loadHSL, then
// LSL_isMA..available) for an HSL solver, then solves a two-variable
// equality-constrained quadratic program (min z0^2 + z1^2 s.t. z0 + z1 = 1)
// with the solver and reports whether Ipopt built and ran it. Loading the
// HSL library is what Ipopt's first solve with it would do; the library
// stays loaded, as it would then. Nothing is cached: each call probes
// (one solve of the two-variable problem).

#include <string>

namespace nmpc {

/// True if Ipopt solves the probe problem with linear solver `name`; else
/// false and a message ("Ipopt cannot load linear solver 'ma27' in this
/// build (why); expected " and the known solvers that do load).
bool LinearSolverLoads(const std::string& name, std::string* error);

}  // namespace nmpc
