#pragma once
// The status of a finished run, and what degraded it.
//
// A run is
//   ok       : it reached its end, every solve succeeded, no fallback was
//              applied, the plant stayed inside the scenario's state
//              bounds (its declared safe region, if it has one), and no hard
//              path constraint was violated beyond kBoundTolerance (a run:
//              on the closed-loop rows; a trajopt: on the plan's knots);
//   degraded : it reached its end, but at least one of those did not hold;
//   failed   : it did not reach its end (a fault, a failed plan).
// The command line maps them to exit codes 0, 3 and 1 (--allow-degraded
// maps degraded to 0). Every count a Degradation holds is reported, with the
// first time it happened, in summary.json and in the one-line report.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/ocp/path_constraints.h"
#include "nmpc_sim/simulation/simulator.h"

namespace nmpc {

enum class RunStatus { kOk, kDegraded, kFailed };

/// "ok", "degraded", "failed".
const char* RunStatusName(RunStatus status);

/// The tolerance of the state-bound check: a state counts as outside its
/// bound when it is beyond it by more than kBoundTolerance (1 + |bound|).
inline constexpr double kBoundTolerance = 1e-6;

struct Degradation {
  static constexpr double kNever = std::numeric_limits<double>::quiet_NaN();

  int solves = 0;                        ///< solves recorded
  int failed_solves = 0;                 ///< solves that did not succeed
  double first_failed_solve_t = kNever;  ///< s
  int fallbacks = 0;                     ///< samples whose control came from the fallback
  double first_fallback_t = kNever;      ///< s
  /// Failed solves whose feasible last iterate was applied (on_failure:
  /// use_iterate); each is also one of failed_solves, none is a fallback.
  int iterates_used = 0;
  double first_iterate_used_t = kNever;  ///< s

  /// Rows of the trajectory with a state outside the state bounds, the first
  /// such row's time and state, and the largest excess per state name.
  int bound_violation_rows = 0;
  double first_bound_violation_t = kNever;
  std::string first_violated_state;
  std::vector<std::pair<std::string, double>> max_bound_excess;

  /// Rows at which some HARD path constraint is violated by more than
  /// kBoundTolerance (1 + |bound|), and the first such row's time (soft
  /// constraints are reported, never counted).
  int path_constraint_violation_rows = 0;
  double first_path_constraint_violation_t = kNever;

  bool any() const {
    return failed_solves > 0 || fallbacks > 0 || bound_violation_rows > 0 ||
           path_constraint_violation_rows > 0;
  }
  /// The JSON object summary.json carries under "degradation".
  nlohmann::ordered_json ToJson() const;
  /// One clause for the terminal, e.g. "25 of 26 solves failed (first at
  /// t = 0.1 s), 25 fallbacks, state bounds left at 40 rows (first: z at
  /// t = 0.4 s)", with "k iterates applied" when a failed solve's iterate
  /// was used; empty when !any().
  std::string Brief() const;
};

/// Counts the failed solves, applied iterates and fallbacks of `solves`
/// (may be null).
void CountSolveDegradation(const std::vector<SolveRecord>* solves, Degradation* d);

/// Checks every recorded row of `result` against the bounds (empty vectors:
/// none; -inf / +inf entries: none for that state).
void CountBoundViolations(const std::vector<std::string>& state_names,
                          const Eigen::VectorXd& x_lower, const Eigen::VectorXd& x_upper,
                          const SimulationResult& result, Degradation* d);

/// Evaluates every path constraint on the rows given: state-only ones on
/// every row, ones reading a control on the rows with with_control[row]
/// (controls[row] is then the applied control). Returns, per constraint,
/// {expr, lower, upper, soft, max_violation, first_violation_time} (the
/// largest distance outside [lower, upper], +inf for a non-finite value;
/// the first row beyond the tolerance, null if none), and counts the rows
/// with a hard violation beyond kBoundTolerance (1 + |bound|) into `d`.
nlohmann::ordered_json CheckPathConstraintRows(const PathConstraints& constraints,
                                               const std::vector<double>& times,
                                               const std::vector<Eigen::VectorXd>& states,
                                               const std::vector<Eigen::VectorXd>& controls,
                                               const std::vector<bool>& with_control,
                                               Degradation* d);

/// failed if !completed, else degraded if d.any(), else ok.
RunStatus ClassifyRun(bool completed, const Degradation& d);

}  // namespace nmpc
