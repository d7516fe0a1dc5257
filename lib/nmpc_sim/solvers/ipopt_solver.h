#pragma once
// IpoptSolver: Ipopt (Waechter & Biegler, "On the implementation of an
// interior-point filter line-search algorithm for large-scale nonlinear
// programming", Math. Prog. 106, 2006) over a Transcription.
//
// The IpoptApplication and the TNLP adapter are built once and reused for
// every solve: the first Solve calls OptimizeTNLP, later ones ReOptimizeTNLP
// (the structure of a Transcription never changes). Between solves the
// caller re-targets the transcription (SetProblemData) and passes a new
// starting point; with multipliers the solve uses warm_start_init_point=yes.
//
// Time limits are per solve and measured here, not by Ipopt: Ipopt 3.11
// (Debian 12's coinor-libipopt) compares its max_cpu_time with the CPU time
// since the first solve of the application (IpoptData records its start once,
// and ReOptimizeTNLP keeps it), so with a reused application the limit would
// accumulate over a closed loop. Instead, the TNLP's intermediate callback
// (TNLP::intermediate_callback, which Ipopt calls once per iteration, also in
// its restoration phase) compares the process CPU time spent since this
// solve began (clock_gettime(CLOCK_PROCESS_CPUTIME_ID): user + system, summed
// over all threads) and the elapsed time (std::chrono::steady_clock) with the
// limits and stops the solve (status Maximum_CpuTime_Exceeded or
// Maximum_WallTime_Exceeded; the iterate is kept). Ipopt's own max_cpu_time
// stays at its default, 1e6 s. A limit is checked between iterations, so one
// long iteration (or the set-up before the first) can overrun it. Neither
// measurement uses Ipopt's clock (Ipopt::CpuTime), so they mean the same
// whether or not a program replaces it (as nmpc-sim does).
//
// Every evaluation callback checks that its outputs are finite and reports a
// non-finite value to Ipopt as an evaluation error (returns false) instead of
// passing it on to the linear solver: Ipopt then cuts the step back, or stops
// (Invalid_Number_Detected or another failure status).
//
// Ipopt itself is not linked into the library: the Ipopt side of this class
// lives in the Ipopt module, which the first IpoptSolver (or the first
// option check) loads (solvers/ipopt_module.h: where it is looked for, and
// what a program that never uses Ipopt saves). If the module cannot be
// loaded, the constructor throws std::runtime_error naming the paths tried
// and Options::IsValid reports the same message.

#include <map>
#include <memory>
#include <string>
#include <variant>

#include <Eigen/Core>

#include "nmpc_sim/ocp/transcription.h"
#include "nmpc_sim/solvers/ipopt_options.h"

namespace nmpc {

namespace ipopt_module {
class Solver;
}

class IpoptSolver {
 public:
  struct Options {
    /// Ipopt "tol": desired convergence tolerance (relative, scaled NLP).
    double tol = 1e-7;
    /// Ipopt "mu_strategy": "adaptive" (reference) or "monotone".
    std::string mu_strategy = "adaptive";
    /// Ipopt "print_level" 0..12; 0 prints nothing (the banner is always off).
    int print_level = 0;
    /// Ipopt "max_iter" per solve.
    int max_iter = 3000;
    /// CPU-time limit of each solve, s: the process CPU time (user +
    /// system, all threads) spent since this solve began, measured by this
    /// class (see above), not Ipopt's "max_cpu_time". 1e6 (the default) or
    /// more: no limit. Also read from `options["max_cpu_time"]` if set there.
    double max_cpu_time = 1e6;
    /// Wall-clock (elapsed, steady clock) limit of each solve, s; 0 = none.
    double max_wall_time = 0.0;
    /// Ipopt "linear_solver" ("mumps" is the one in Debian's build).
    std::string linear_solver = "mumps";
    /// Warm starts (solves given multipliers) also set these Ipopt options,
    /// unless `options` sets them: warm_start_bound_push,
    /// warm_start_mult_bound_push and warm_start_slack_bound_push (all
    /// default 1e-3 in Ipopt, which undoes much of a good warm start).
    double warm_start_push = 1e-6;
    /// Any other Ipopt option by name; applied last (so it overrides the
    /// fields above). Unknown names or bad values are errors.
    std::map<std::string, IpoptOptionValue> options;

    /// Checks the fields and every option name/value against Ipopt's own
    /// registry (builds a throw-away IpoptApplication).
    bool IsValid(std::string* error) const;
  };

  /// Optional multipliers for a warm start (same layout as Ipopt's).
  struct Multipliers {
    Eigen::VectorXd bound_lower;  ///< z_L, size n
    Eigen::VectorXd bound_upper;  ///< z_U, size n
    Eigen::VectorXd constraints;  ///< lambda, size m
  };

  struct Summary {
    std::string status = "Not_Solved";  ///< Ipopt's ApplicationReturnStatus name
    bool success = false;               ///< Solve_Succeeded or Solved_To_Acceptable_Level
    int iterations = 0;
    double objective = 0.0;
    double constraint_violation = 0.0;  ///< max violation of c_L <= c(z) <= c_U at the iterate
    double bound_violation = 0.0;       ///< max violation of z_L <= z <= z_U at the iterate
    bool has_iterate = false;           ///< Ipopt returned an iterate (solution() is it)
    double solve_wall_s = 0.0;          ///< whole Optimize/ReOptimize call
    double eval_wall_s = 0.0;           ///< inside our f/grad/g/jac/h callbacks
    bool warm_started = false;          ///< multipliers were supplied
    /// Callback evaluations that produced NaN or Inf and were refused
    /// (returned false to Ipopt); see ipopt_solver.cc.
    int nonfinite_evaluations = 0;
    std::string BriefReport() const;
  };

  /// `transcription` is not owned and must outlive the solver. Throws
  /// std::invalid_argument if the options are invalid, std::runtime_error
  /// if the Ipopt module cannot be loaded.
  IpoptSolver(Transcription* transcription, const Options& options);
  ~IpoptSolver();
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  /// Solves from z0 (Ipopt projects it into the bounds). With `warm`
  /// non-null, the multipliers are used too (warm_start_init_point=yes).
  /// Never throws for solver failures: they are reported in the summary.
  Summary Solve(const Eigen::VectorXd& z0, const Multipliers* warm = nullptr);

  /// The last solve's final iterate and multipliers (Ipopt's last iterate
  /// when Summary::has_iterate, also after a failure; else z0 and the
  /// previous multipliers).
  const Eigen::VectorXd& solution() const;
  const Multipliers& multipliers() const;

  const Options& options() const { return options_; }
  Transcription* transcription() const { return transcription_; }

 private:
  Transcription* transcription_;
  Options options_;
  std::unique_ptr<ipopt_module::Solver> impl_;  // in the Ipopt module
};

}  // namespace nmpc
