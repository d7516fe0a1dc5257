#include "nmpc_sim/ocp/path_constraints.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "nmpc_sim/expr/parser.h"

namespace nmpc {

const char* PenaltyName(PathConstraintSpec::Penalty penalty) {
  return penalty == PathConstraintSpec::Penalty::kL1 ? "l1" : "l2";
}

bool ParsePenalty(const std::string& name, PathConstraintSpec::Penalty* penalty) {
  if (name == "l1") *penalty = PathConstraintSpec::Penalty::kL1;
  else if (name == "l2") *penalty = PathConstraintSpec::Penalty::kL2;
  else return false;
  return true;
}

PathConstraintError::PathConstraintError(int index, std::string field, int column,
                                         const std::string& message)
    : std::invalid_argument(fmt::format("constraint {} {}{}: {}", index, field,
                                        column > 0 ? fmt::format(", column {}", column) : "",
                                        message)),
      index_(index),
      field_(std::move(field)),
      column_(column),
      message_(message) {}

PathConstraints::PathConstraints(std::vector<PathConstraintSpec> specs, const Plant& plant)
    : specs_(std::move(specs)), nx_(plant.num_states()), nu_(plant.num_controls()) {
  expr::ProgramBuilder builder;
  expr::Scope scope;
  std::vector<int> values;
  for (int i = 0; i < nx_; ++i) {
    scope.names.push_back(plant.state_names()[static_cast<std::size_t>(i)]);
    values.push_back(builder.State(i));
  }
  for (int i = 0; i < nu_; ++i) {
    scope.names.push_back(plant.control_names()[static_cast<std::size_t>(i)]);
    values.push_back(builder.Control(i));
  }
  for (const ParameterInfo& p : plant.parameters()) {
    scope.names.push_back(p.name);
    values.push_back(builder.Constant(p.value));
  }
  scope.names.push_back("t");
  values.push_back(builder.Time());
  scope.names.push_back("pi");
  values.push_back(builder.Constant(M_PI));

  std::vector<int> roots;
  for (int i = 0; i < size(); ++i) {
    const PathConstraintSpec& s = specs_[static_cast<std::size_t>(i)];
    if (std::isnan(s.lower) || std::isnan(s.upper))
      throw PathConstraintError(i, std::isnan(s.lower) ? "lower" : "upper", 0, "a bound is NaN");
    if (s.lower == -INFINITY && s.upper == INFINITY)
      throw PathConstraintError(i, "lower", 0,
                                "give lower, upper or both (neither constrains nothing)");
    if (s.lower > s.upper)
      throw PathConstraintError(i, "lower", 0,
                                fmt::format("lower {} is above upper {}", s.lower, s.upper));
    if (s.lower == INFINITY)
      throw PathConstraintError(i, "lower", 0, "a lower bound of +inf admits nothing");
    if (s.upper == -INFINITY)
      throw PathConstraintError(i, "upper", 0, "an upper bound of -inf admits nothing");
    if (s.soft && !(s.weight > 0.0 && std::isfinite(s.weight)))
      throw PathConstraintError(
          i, "soft.weight", 0, fmt::format("soft weight must be finite and > 0, got {}", s.weight));
    if (s.state_index >= 0) {
      if (s.state_index >= nx_)
        throw PathConstraintError(i, "expr", 0,
                                  fmt::format("state index {} out of range", s.state_index));
      roots.push_back(values[static_cast<std::size_t>(s.state_index)]);
      continue;
    }
    try {
      roots.push_back(builder.Lower(expr::Parse(s.expr, scope), values));
    } catch (const expr::ParseError& e) {
      throw PathConstraintError(i, "expr", e.column(), e.message());
    }
  }
  // Which variables each expression reads (structurally: every branch).
  std::vector<bool> reads_control(static_cast<std::size_t>(size()), false);
  if (size() > 0) {
    const expr::CompiledEquations all(builder.instructions(), roots, nx_, nu_);
    reads_time_ = all.reads_time();
    for (int i = 0; i < size(); ++i) {
      const std::vector<int>& vars = all.jacobian_structure()[static_cast<std::size_t>(i)];
      if (vars.empty())
        throw PathConstraintError(i, "expr", 0,
                                  "the expression reads no state and no control (it constrains "
                                  "nothing the solver can change)");
      for (int v : vars)
        if (v >= nx_) reads_control[static_cast<std::size_t>(i)] = true;
    }
  }
  for (int group = 0; group < kNumGroups; ++group) {
    std::vector<int> outputs;
    for (int i = 0; i < size(); ++i)
      if (reads_control[static_cast<std::size_t>(i)] == !IsStateGroup(group) &&
          (group < 2 || specs_[static_cast<std::size_t>(i)].at_midpoints)) {
        members_[group].push_back(i);
        outputs.push_back(roots[static_cast<std::size_t>(i)]);
      }
    if (!outputs.empty())
      programs_[group] = std::make_shared<const expr::CompiledEquations>(builder.instructions(),
                                                                         outputs, nx_, nu_);
  }
  reads_control_ = reads_control;
}

Eigen::VectorXd PathConstraints::Values(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                        double t, bool state_only) const {
  Eigen::VectorXd g = Eigen::VectorXd::Constant(size(), std::numeric_limits<double>::quiet_NaN());
  const Eigen::VectorXd u0 = u.size() == nu_ ? u : Eigen::VectorXd::Zero(nu_);
  for (int group : {kStateGroup, kControlGroup}) {
    if (group == kControlGroup && state_only) continue;
    const expr::CompiledEquations* p = program(group);
    if (!p) continue;
    const std::vector<int>& m = members(group);
    std::vector<double> out(m.size());
    p->Evaluate(p->NewWorkspace().get(), x.data(), u0.data(), t, out.data());
    for (std::size_t k = 0; k < m.size(); ++k) g(m[k]) = out[k];
  }
  return g;
}

double PathConstraints::Violation(const PathConstraintSpec& spec, double g) {
  if (!std::isfinite(g)) return std::numeric_limits<double>::infinity();
  return std::max({0.0, spec.lower - g, g - spec.upper});
}

}  // namespace nmpc
