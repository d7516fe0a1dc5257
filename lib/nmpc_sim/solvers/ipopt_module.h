#pragma once
// The boundary between the library and Ipopt: Ipopt, MUMPS, BLAS, LAPACK and
// the Fortran runtime are loaded only when something uses Ipopt.
//
// Everything that calls Ipopt (the TNLP adapter, the option registry, the
// linear-solver probe) lives in a separate shared module,
// libnmpc_sim_ipopt.so (lib/ipopt_module/), which links libipopt; the
// library itself does not. The first use of Ipopt (an IpoptSolver, an
// option check in validation) loads the module with dlopen(RTLD_NOW |
// RTLD_LOCAL): nothing it or Ipopt defines joins the process's global symbol
// scope, and nothing else of the process changes. The module stays loaded
// (it is never dlclose'd: Ipopt objects may live until exit). A program that
// never uses Ipopt (solver sqp, LQR, validation of such a scenario) never
// loads it: start-up then maps about half as many shared libraries.
//
// Where the module is looked for, first found wins:
//  1. $NMPC_SIM_IPOPT_MODULE, if set (a path to the file; nothing else is
//     tried then);
//  2. relative to the object holding this code (the executable when the
//     static library is linked into it, found through /proc/self/exe; the
//     shared library otherwise): ../<libdir>/nmpc_sim/ and nmpc_sim/ beside
//     it (the install layout: bin/nmpc-sim, lib/nmpc_sim/libnmpc_sim_ipopt.so);
//  3. the module in the build tree that built the library;
//  4. the install location configured at build time (<prefix>/<libdir>/nmpc_sim/).
// A module from another build is refused (kAbiVersion and the layout sizes
// below must match). If none loads, Load returns null and a message naming
// every path tried and the loader's reason; callers turn that into an error
// (a located validation error, an exception from IpoptSolver), never a crash.
//
// Only the library and the module include this header; the module calls no
// function of the library (only virtual functions and inline accessors of
// the Transcription it is given), so it links nothing of nmpc-sim.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/ocp/transcription.h"
#include "nmpc_sim/solvers/ipopt_options.h"
#include "nmpc_sim/solvers/ipopt_solver.h"

namespace nmpc {
namespace ipopt_module {

inline constexpr int kAbiVersion = 1;

/// One IpoptSolver's Ipopt objects (application and TNLP), in the module.
class Solver {
 public:
  virtual ~Solver() = default;
  /// IpoptSolver::Solve after its argument checks.
  virtual IpoptSolver::Summary Solve(const Eigen::VectorXd& z0,
                                     const IpoptSolver::Multipliers* warm) = 0;
  virtual const Eigen::VectorXd& solution() const = 0;
  virtual const IpoptSolver::Multipliers& multipliers() const = 0;
};

/// What the module provides (its one exported symbol, kEntryPoint, returns it).
struct Api {
  int abi_version;
  std::size_t options_size;      ///< sizeof(IpoptSolver::Options) in the module
  std::size_t summary_size;      ///< sizeof(IpoptSolver::Summary)
  std::size_t multipliers_size;  ///< sizeof(IpoptSolver::Multipliers)
  /// Whether Ipopt builds an application with `options` (its registry
  /// accepts every field and option); else false and a message.
  bool (*application_accepts)(const IpoptSolver::Options& options, std::string* error);
  /// LinearSolverLoads (linear_solver_probe.h).
  bool (*linear_solver_loads)(const std::string& name, std::string* error);
  /// CheckIpoptOption and IpoptOptionNames (ipopt_options.h).
  bool (*check_option)(const std::string& name, const IpoptOptionValue& value, std::string* error);
  std::vector<std::string> (*option_names)();
  /// A solver over `transcription` (not owned) whose constraint bounds are
  /// c_lower..c_upper; null and a message if Ipopt refuses the options.
  Solver* (*make_solver)(Transcription* transcription, const Eigen::VectorXd& c_lower,
                         const Eigen::VectorXd& c_upper, const IpoptSolver::Options& options,
                         std::string* error);
};

/// The module's exported function: `const Api* nmpc_sim_ipopt_module_api()`.
inline constexpr const char* kEntryPoint = "nmpc_sim_ipopt_module_api";

/// The module, loaded on the first call (thread-safe; later calls return the
/// same table, or fail the same way without trying again). Null and a
/// message if it cannot be loaded.
const Api* Load(std::string* error);

}  // namespace ipopt_module
}  // namespace nmpc
