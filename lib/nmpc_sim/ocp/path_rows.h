#pragma once
// PathRows: the rows and slack variables a transcription adds for its
// problem's path constraints (path_constraints.h), and their evaluation.
//
// Layout. The entries are (group, knot) pairs in knot order, at each knot
// the state-only group (knots 1..N) before the control group (knots
// 0..K_u-1); then, with midpoints, the midpoint entries of intervals
// k = 0..N-1 (their groups: the constraints with at_midpoints). An entry's
// rows are its group's constraints in program order, consecutive. Slacks (soft constraints only)
// are numbered per row in row order: penalty l1 gives one slack >= 0 per finite bound (sign +1 for
// the lower bound: g + s >= lower; sign -1 for the upper: g - s <= upper), l2 one free slack with
// sign +1. A row is  lower <= g + sum_j sign_j s_j <= upper. Cost: weight * s (l1) or weight * s^2
// (l2) per slack.
//
// Evaluation uses one workspace per program (not thread-safe: the
// transcriptions evaluate path rows on the calling thread) and does not
// allocate after construction.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/ocp/path_constraints.h"

namespace nmpc {

class PathRows {
 public:
  struct Entry {
    int group = 0, knot = 0, row0 = 0, count = 0;
    bool midpoint = false;  ///< the midpoint of interval `knot`
  };
  struct Slack {
    int row = 0;        ///< local row (0-based among the path rows)
    double sign = 1.0;  ///< +1 or -1 in the row
    double weight = 0.0;
    bool l2 = false;
  };

  /// `constraints` must outlive this object.
  /// `midpoints`: add the midpoint entries (Hermite-Simpson).
  PathRows(const PathConstraints& constraints, int N, int num_control_knots, bool midpoints);

  int num_states() const { return nx_; }
  int num_controls() const { return nu_; }
  int num_rows() const { return num_rows_; }
  int num_slacks() const { return static_cast<int>(slacks_.size()); }
  const std::vector<Entry>& entries() const { return entries_; }
  const std::vector<Slack>& slacks() const { return slacks_; }
  bool reads_control(const Entry& e) const { return !PathConstraints::IsStateGroup(e.group); }

  /// Row bounds (num_rows()) and slack bounds (num_slacks()).
  void RowBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const;
  void SlackBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const;

  /// Local row / slack that the warm-start shift copies into row / slack r:
  /// the same constraint one knot later, or itself at the last knot.
  int ShiftSourceRow(int r) const { return shift_row_[static_cast<std::size_t>(r)]; }
  int ShiftSourceSlack(int j) const { return shift_slack_[static_cast<std::size_t>(j)]; }

  /// Structural masks of an entry's local Jacobian (count x nv over [x; u])
  /// and of its Lagrangian Hessian (nv x nv).
  const Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>& JacobianMask(int group) const {
    return jacobian_mask_[group];
  }
  const Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>& HessianMask(int group) const {
    return hessian_mask_[group];
  }
  /// True when the group's constraints have curvature.
  bool HasCurvature(int group) const;

  /// g of an entry's rows at (x, u, t) (entry.count values; u is not read
  /// for the state-only group and may be null there).
  const Eigen::VectorXd& Evaluate(const Entry& e, const double* x, const double* u, double t);
  /// The local Jacobian (count x nv over [x; u]) at (x, u, t); g is left in
  /// values(e).
  const Eigen::MatrixXd& Jacobian(const Entry& e, const double* x, const double* u, double t);
  /// Hess_[x;u](mu' g) (nv x nv) at (x, u, t).
  const Eigen::MatrixXd& Hessian(const Entry& e, const double* x, const double* u, double t,
                                 const double* mu);
  /// The g of the latest Evaluate or Jacobian of the entry's group.
  const Eigen::VectorXd& values(const Entry& e) const { return g_[e.group]; }

  /// The slack cost, its gradient (written) and the diagonal of its Hessian.
  double SlackCost(const Eigen::Ref<const Eigen::VectorXd>& s) const;
  void SlackGradient(const Eigen::Ref<const Eigen::VectorXd>& s,
                     Eigen::Ref<Eigen::VectorXd> gradient) const;

 private:
  const PathConstraints& constraints_;
  int nx_, nu_, nv_;
  int num_rows_ = 0;
  std::vector<Entry> entries_;
  std::vector<Slack> slacks_;
  std::vector<int> row_constraint_, row_knot_, shift_row_, shift_slack_;
  static constexpr int kGroups = PathConstraints::kNumGroups;
  Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> jacobian_mask_[kGroups],
      hessian_mask_[kGroups];
  std::unique_ptr<expr::CompiledEquations::Workspace> workspace_[kGroups];
  Eigen::VectorXd zero_u_;
  Eigen::VectorXd g_[kGroups];
  Eigen::MatrixXd J_[kGroups], H_;
};

}  // namespace nmpc
