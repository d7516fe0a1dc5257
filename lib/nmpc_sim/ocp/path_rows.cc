#include "nmpc_sim/ocp/path_rows.h"

#include <cmath>
#include <limits>
#include <map>

namespace nmpc {

PathRows::PathRows(const PathConstraints& constraints, int N, int num_control_knots, bool midpoints)
    : constraints_(constraints),
      nx_(constraints.num_states()),
      nu_(constraints.num_controls()),
      nv_(constraints.num_states() + constraints.num_controls()) {
  for (int k = 0; k <= N; ++k)
    for (int group = 0; group < 2; ++group) {
      const int count = static_cast<int>(constraints.members(group).size());
      if (count == 0) continue;
      const bool in = group == PathConstraints::kStateGroup ? k >= 1 : k < num_control_knots;
      if (!in) continue;
      entries_.push_back({group, k, num_rows_, count});
      for (int i = 0; i < count; ++i) {
        row_constraint_.push_back(constraints.members(group)[static_cast<std::size_t>(i)]);
        row_knot_.push_back(2 * k);  // knots even, midpoints odd (the shift's key)
      }
      num_rows_ += count;
    }
  for (int k = 0; midpoints && k < N; ++k)
    for (int group = 2; group < kGroups; ++group) {
      const int count = static_cast<int>(constraints.members(group).size());
      if (count == 0) continue;
      entries_.push_back({group, k, num_rows_, count, true});
      for (int i = 0; i < count; ++i) {
        row_constraint_.push_back(constraints.members(group)[static_cast<std::size_t>(i)]);
        row_knot_.push_back(2 * k + 1);
      }
      num_rows_ += count;
    }
  for (int r = 0; r < num_rows_; ++r) {
    const PathConstraintSpec& s = constraints.spec(row_constraint_[static_cast<std::size_t>(r)]);
    if (!s.soft) continue;
    if (s.penalty == PathConstraintSpec::Penalty::kL2) {
      slacks_.push_back({r, 1.0, s.weight, true});
      continue;
    }
    if (std::isfinite(s.lower)) slacks_.push_back({r, 1.0, s.weight, false});
    if (std::isfinite(s.upper)) slacks_.push_back({r, -1.0, s.weight, false});
  }
  // Shift: the same constraint at the next knot where it is imposed.
  std::map<std::pair<int, int>, int> row_of;  // (constraint, knot) -> row
  for (int r = 0; r < num_rows_; ++r)
    row_of[{row_constraint_[static_cast<std::size_t>(r)], row_knot_[static_cast<std::size_t>(r)]}] =
        r;
  shift_row_.resize(static_cast<std::size_t>(num_rows_));
  for (int r = 0; r < num_rows_; ++r) {
    const auto it = row_of.find(
        {row_constraint_[static_cast<std::size_t>(r)], row_knot_[static_cast<std::size_t>(r)] + 2});
    shift_row_[static_cast<std::size_t>(r)] = it == row_of.end() ? r : it->second;
  }
  std::map<std::pair<int, double>, int> slack_of;  // (row, sign) -> slack
  for (int j = 0; j < num_slacks(); ++j) slack_of[{slacks_[j].row, slacks_[j].sign}] = j;
  shift_slack_.resize(slacks_.size());
  for (int j = 0; j < num_slacks(); ++j) {
    const auto it =
        slack_of.find({shift_row_[static_cast<std::size_t>(slacks_[j].row)], slacks_[j].sign});
    shift_slack_[static_cast<std::size_t>(j)] = it == slack_of.end() ? j : it->second;
  }
  for (int group = 0; group < kGroups; ++group) {
    const expr::CompiledEquations* p = constraints.program(group);
    const int count = static_cast<int>(constraints.members(group).size());
    jacobian_mask_[group].setConstant(count, nv_, false);
    hessian_mask_[group].setConstant(nv_, nv_, false);
    if (!p) continue;
    for (int i = 0; i < count; ++i)
      for (int v : p->jacobian_structure()[static_cast<std::size_t>(i)])
        jacobian_mask_[group](i, v) = true;
    for (int a : p->nonlinear_variables())
      for (int b : p->nonlinear_variables()) hessian_mask_[group](a, b) = true;
    workspace_[group] = p->NewWorkspace();
  }
  zero_u_.setZero(nu_);
  for (int group = 0; group < kGroups; ++group) {
    const int count = static_cast<int>(constraints.members(group).size());
    g_[group].setZero(count);
    J_[group].setZero(count, nv_);
  }
  H_.setZero(nv_, nv_);
}

bool PathRows::HasCurvature(int group) const {
  const expr::CompiledEquations* p = constraints_.program(group);
  return p && !p->nonlinear_variables().empty();
}

void PathRows::RowBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  lower->resize(num_rows_);
  upper->resize(num_rows_);
  for (int r = 0; r < num_rows_; ++r) {
    const PathConstraintSpec& s = constraints_.spec(row_constraint_[static_cast<std::size_t>(r)]);
    (*lower)(r) = s.lower;
    (*upper)(r) = s.upper;
  }
}

void PathRows::SlackBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  const double inf = std::numeric_limits<double>::infinity();
  lower->resize(num_slacks());
  upper->setConstant(num_slacks(), inf);
  for (int j = 0; j < num_slacks(); ++j) (*lower)(j) = slacks_[j].l2 ? -inf : 0.0;
}

const Eigen::VectorXd& PathRows::Evaluate(const Entry& e, const double* x, const double* u,
                                          double t) {
  if (PathConstraints::IsStateGroup(e.group)) u = zero_u_.data();
  constraints_.program(e.group)->Evaluate(workspace_[e.group].get(), x, u, t, g_[e.group].data());
  return g_[e.group];
}

const Eigen::MatrixXd& PathRows::Jacobian(const Entry& e, const double* x, const double* u,
                                          double t) {
  if (PathConstraints::IsStateGroup(e.group)) u = zero_u_.data();
  Eigen::MatrixXd& J = J_[e.group];
  J.setZero();
  constraints_.program(e.group)->Jacobian(workspace_[e.group].get(), x, u, t, g_[e.group].data(),
                                          J.data());
  return J;
}

const Eigen::MatrixXd& PathRows::Hessian(const Entry& e, const double* x, const double* u, double t,
                                         const double* mu) {
  if (PathConstraints::IsStateGroup(e.group)) u = zero_u_.data();
  H_.setZero();
  if (HasCurvature(e.group))
    constraints_.program(e.group)->Hessian(workspace_[e.group].get(), x, u, t, mu, nullptr, nullptr,
                                           H_.data(), false);
  return H_;
}

double PathRows::SlackCost(const Eigen::Ref<const Eigen::VectorXd>& s) const {
  double J = 0.0;
  for (int j = 0; j < num_slacks(); ++j)
    J += slacks_[j].l2 ? slacks_[j].weight * s(j) * s(j) : slacks_[j].weight * s(j);
  return J;
}

void PathRows::SlackGradient(const Eigen::Ref<const Eigen::VectorXd>& s,
                             Eigen::Ref<Eigen::VectorXd> gradient) const {
  for (int j = 0; j < num_slacks(); ++j)
    gradient(j) = slacks_[j].l2 ? 2.0 * slacks_[j].weight * s(j) : slacks_[j].weight;
}

}  // namespace nmpc
