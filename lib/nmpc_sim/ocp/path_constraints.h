#pragma once
// PathConstraints: nonlinear path constraints  lower <= g_i(x, u, t) <= upper
// of an optimal control problem, written as expressions over the plant's
// state and control names, its parameters (constants, at the model's
// values), the time `t` and `pi` (grammar: expr/parser.h), compiled once by
// the expression compiler (expr/compiled.h) into programs with exact first
// and second derivatives and structural sparsity read off the expressions.
//
// Where they are imposed (the knots t_k = t0 + k dt of the horizon):
//   a constraint that reads no control ("state-only"): k = 1..N. x_0 is the
//     measured state, not a decision: a constraint on it alone could only
//     make the problem infeasible;
//   a constraint that reads a control: at every control knot, k = 0..K_u-1
//     (K_u = N for direct transcription and direct shooting, N+1 for
//     Hermite-Simpson), with that knot's state x_k and control u_k.
//   at_midpoints (Hermite-Simpson only): also at every interval's midpoint
//     t_k + dt/2, k = 0..N-1, on the collocation midpoint state
//     x_c = (x_k + x_{k+1})/2 + dt/8 (f_k - f_{k+1}) and control u_c
//     (hermite_simpson.h), whatever the constraint reads.
// Direct shooting imposes them on the rolled-out states
// (ocp/direct_shooting.h).
// Whether an expression reads a control is structural (it names one, in any
// branch). An expression that reads neither a state nor a control is an
// error (it constrains nothing).
//
// Soft constraints: a slack per constraint per knot, so that an infeasible
// instant is paid for instead of failing the solve:
//   penalty l1 (exact penalty): one slack s >= 0 per bound given,
//     g + s >= lower and/or g - s' <= upper, cost weight * (s + s');
//     for weight above the constraint's multiplier the solution equals the
//     hard one whenever that is feasible;
//   penalty l2: one free slack s, lower <= g + s <= upper, cost weight * s^2
//     (smooth, never exact).
// The slack cost is not weighted by dt (dt_weighted only scales the
// tracking terms).

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/expr/compiled.h"
#include "nmpc_sim/models/plant.h"

namespace nmpc {

struct PathConstraintSpec {
  enum class Penalty { kL1, kL2 };
  /// The expression; ignored when state_index >= 0.
  std::string expr;
  /// >= 0: the constraint is the state x[state_index] itself (soft state
  /// bounds are written so).
  int state_index = -1;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool soft = false;
  double weight = 0.0;  ///< soft: > 0, finite
  Penalty penalty = Penalty::kL1;
  /// Also at the Hermite-Simpson midpoints.
  bool at_midpoints = false;
};

/// "l1" / "l2".
const char* PenaltyName(PathConstraintSpec::Penalty penalty);
[[nodiscard]] bool ParsePenalty(const std::string& name, PathConstraintSpec::Penalty* penalty);

/// An error in constraint `index`: in its expression (field "expr"; column
/// >= 1, 1-based, inside it, or 0 for the expression as a whole) or in its
/// bounds or soft settings (field "lower", "upper" or "soft.weight").
class PathConstraintError : public std::invalid_argument {
 public:
  PathConstraintError(int index, std::string field, int column, const std::string& message);
  int index() const { return index_; }
  const std::string& field() const { return field_; }
  int column() const { return column_; }
  const std::string& message() const { return message_; }

 private:
  int index_;
  std::string field_;
  int column_;
  std::string message_;
};

class PathConstraints {
 public:
  /// Compiles `specs` against `plant`'s names and parameter values. Throws
  /// PathConstraintError (unknown names with "did you mean", syntax errors,
  /// no bound, lower > upper, a NaN bound, a soft weight not > 0 or not
  /// finite, an expression that reads no state or control).
  PathConstraints(std::vector<PathConstraintSpec> specs, const Plant& plant);

  int size() const { return static_cast<int>(specs_.size()); }
  int num_states() const { return nx_; }
  int num_controls() const { return nu_; }
  const PathConstraintSpec& spec(int i) const { return specs_[static_cast<std::size_t>(i)]; }

  /// Group 0: state-only constraints; group 1: constraints reading a
  /// control; groups 2 and 3: the same with at_midpoints (the midpoint rows).
  static constexpr int kStateGroup = 0, kControlGroup = 1, kStateMidpointGroup = 2,
                       kControlMidpointGroup = 3, kNumGroups = 4;
  static bool IsStateGroup(int group) { return group % 2 == 0; }
  /// Whether some constraint is imposed at the midpoints.
  bool has_midpoints() const { return !members_[2].empty() || !members_[3].empty(); }
  /// The constraints of a group (indices into the specs), in the order of
  /// its program's outputs.
  const std::vector<int>& members(int group) const { return members_[group]; }
  /// The group's compiled program (null when the group is empty); inputs
  /// v = [x; u].
  const expr::CompiledEquations* program(int group) const { return programs_[group].get(); }
  /// True when some constraint reads t.
  bool reads_time() const { return reads_time_; }
  /// Whether constraint i reads a control (structurally).
  bool reads_control(int i) const { return reads_control_[static_cast<std::size_t>(i)]; }

  /// g_i(x, u, t) for every constraint i (size()); u may be empty when
  /// `state_only`, then only the state-only constraints are evaluated and
  /// the others are NaN. Allocates its own workspaces (for reports, not for
  /// the solver's loops).
  Eigen::VectorXd Values(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                         bool state_only) const;
  /// How far g lies outside [lower, upper] (0 inside; +inf for a NaN or
  /// infinite g).
  static double Violation(const PathConstraintSpec& spec, double g);

 private:
  std::vector<PathConstraintSpec> specs_;
  int nx_ = 0, nu_ = 0;
  std::vector<int> members_[kNumGroups];
  std::shared_ptr<const expr::CompiledEquations> programs_[kNumGroups];
  bool reads_time_ = false;
  std::vector<bool> reads_control_;
};

}  // namespace nmpc
