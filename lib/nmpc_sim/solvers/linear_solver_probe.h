#pragma once
// Whether Ipopt can actually use a linear solver.
//
// Ipopt's option registry lists every linear solver Ipopt knows by name
// (ma27, ma57, ma77, ma86, ma97, pardiso, wsmp, mumps, custom), whether or not
// this build can load it: Debian's coinor-libipopt is built with MUMPS and
// loads the HSL solvers at run time from a separate library (libhsl.so, not
// shipped), so `linear_solver: ma27` passes the registry and then every solve
// stops with Invalid_Option. The probe solves a two-variable equality-
// constrained quadratic program (min z0^2 + z1^2 s.t. z0 + z1 = 1) with the
// solver and reports whether Ipopt built and ran it. The answer is cached per
// name for the life of the process.

#include <string>

namespace nmpc {

/// True if Ipopt solves the probe problem with linear solver `name`; else
/// false and a message ("Ipopt cannot load linear solver 'ma27' (...)"; the
/// solvers that do load among the known ones). Thread-safe.
bool LinearSolverLoads(const std::string& name, std::string* error);

}  // namespace nmpc
