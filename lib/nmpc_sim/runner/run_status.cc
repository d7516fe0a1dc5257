#include "nmpc_sim/runner/run_status.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "nmpc_sim/io/result_writers.h"

namespace nmpc {

const char* RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kDegraded:
      return "degraded";
    case RunStatus::kFailed:
      return "failed";
  }
  return "failed";
}

namespace {

nlohmann::ordered_json TimeOrNull(double t) {
  return std::isnan(t) ? nlohmann::ordered_json() : nlohmann::ordered_json(t);
}

}  // namespace

nlohmann::ordered_json Degradation::ToJson() const {
  nlohmann::ordered_json j;
  j["failed_solves"] = failed_solves;
  j["first_failed_solve_t"] = TimeOrNull(first_failed_solve_t);
  j["fallbacks"] = fallbacks;
  j["first_fallback_t"] = TimeOrNull(first_fallback_t);
  j["iterates_used"] = iterates_used;
  j["first_iterate_used_t"] = TimeOrNull(first_iterate_used_t);
  j["state_bound_violation_rows"] = bound_violation_rows;
  j["first_state_bound_violation_t"] = TimeOrNull(first_bound_violation_t);
  if (bound_violation_rows > 0) {
    j["first_violated_state"] = first_violated_state;
    nlohmann::ordered_json excess = nlohmann::ordered_json::object();
    for (const auto& [name, value] : max_bound_excess) excess[name] = value;
    j["max_state_bound_excess"] = excess;
  }
  j["path_constraint_violation_rows"] = path_constraint_violation_rows;
  j["first_path_constraint_violation_t"] = TimeOrNull(first_path_constraint_violation_t);
  return j;
}

std::string Degradation::Brief() const {
  std::vector<std::string> parts;
  if (failed_solves > 0)
    parts.push_back(fmt::format("{} of {} solves failed (first at t = {} s)", failed_solves, solves,
                                FormatNumber(first_failed_solve_t)));
  if (iterates_used > 0)
    parts.push_back(fmt::format("{} of them with {} last iterate applied (first at t = {} s)",
                                iterates_used, iterates_used == 1 ? "its" : "their",
                                FormatNumber(first_iterate_used_t)));
  if (fallbacks > 0)
    parts.push_back(fmt::format("{} fallback{} applied (first at t = {} s)", fallbacks,
                                fallbacks == 1 ? "" : "s", FormatNumber(first_fallback_t)));
  if (bound_violation_rows > 0)
    parts.push_back(fmt::format("state bounds left at {} row{} (first: {} at t = {} s)",
                                bound_violation_rows, bound_violation_rows == 1 ? "" : "s",
                                first_violated_state, FormatNumber(first_bound_violation_t)));
  if (path_constraint_violation_rows > 0)
    parts.push_back(fmt::format("hard path constraints violated at {} row{} (first at t = {} s)",
                                path_constraint_violation_rows,
                                path_constraint_violation_rows == 1 ? "" : "s",
                                FormatNumber(first_path_constraint_violation_t)));
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) out += (i ? ", " : "") + parts[i];
  return out;
}

void CountSolveDegradation(const std::vector<SolveRecord>* solves, Degradation* d) {
  if (!solves) return;
  d->solves = static_cast<int>(solves->size());
  for (const SolveRecord& s : *solves) {
    if (!s.success) {
      if (d->failed_solves++ == 0) d->first_failed_solve_t = s.t;
    }
    if (s.used_iterate) {
      if (d->iterates_used++ == 0) d->first_iterate_used_t = s.t;
    }
    if (s.fallback_used) {
      if (d->fallbacks++ == 0) d->first_fallback_t = s.t;
    }
  }
}

void CountBoundViolations(const std::vector<std::string>& state_names,
                          const Eigen::VectorXd& x_lower, const Eigen::VectorXd& x_upper,
                          const SimulationResult& result, Degradation* d) {
  const Eigen::Index nx = static_cast<Eigen::Index>(state_names.size());
  const bool has_lower = x_lower.size() == nx, has_upper = x_upper.size() == nx;
  if (!has_lower && !has_upper) return;
  std::vector<double> excess(nx, 0.0);
  for (size_t row = 0; row < result.states.size(); ++row) {
    const Eigen::VectorXd& x = result.states[row];
    if (x.size() != nx) continue;
    int first = -1;
    for (Eigen::Index i = 0; i < nx; ++i) {
      // e: how far beyond its bound x_i is (0 inside); it counts when it
      // exceeds the tolerance.
      double e = 0.0;
      bool outside = false;
      if (has_lower && std::isfinite(x_lower(i)) && x(i) < x_lower(i)) {
        e = x_lower(i) - x(i);
        outside = e > kBoundTolerance * (1.0 + std::abs(x_lower(i)));
      }
      if (has_upper && std::isfinite(x_upper(i)) && x(i) > x_upper(i)) {
        e = x(i) - x_upper(i);
        outside = e > kBoundTolerance * (1.0 + std::abs(x_upper(i)));
      }
      if (!std::isfinite(x(i))) e = std::numeric_limits<double>::infinity(), outside = true;
      if (!outside) e = 0.0;
      if (e > 0.0) {
        if (first < 0) first = static_cast<int>(i);
        excess[i] = std::max(excess[i], e);
      }
    }
    if (first >= 0 && d->bound_violation_rows++ == 0) {
      d->first_bound_violation_t = result.times[row];
      d->first_violated_state = state_names[first];
    }
  }
  d->max_bound_excess.clear();
  for (Eigen::Index i = 0; i < nx; ++i)
    if (excess[i] > 0.0) d->max_bound_excess.emplace_back(state_names[i], excess[i]);
}

nlohmann::ordered_json CheckPathConstraintRows(const PathConstraints& constraints,
                                               const std::vector<double>& times,
                                               const std::vector<Eigen::VectorXd>& states,
                                               const std::vector<Eigen::VectorXd>& controls,
                                               const std::vector<bool>& with_control,
                                               Degradation* d) {
  const int n = constraints.size();
  std::vector<double> worst(static_cast<std::size_t>(n), 0.0);
  std::vector<double> first(static_cast<std::size_t>(n), Degradation::kNever);
  for (std::size_t row = 0; row < states.size() && row < times.size(); ++row) {
    if (states[row].size() != constraints.num_states()) continue;
    const bool u_here = row < with_control.size() && with_control[row] && row < controls.size() &&
                        controls[row].size() == constraints.num_controls();
    const Eigen::VectorXd g = constraints.Values(
        states[row], u_here ? controls[row] : Eigen::VectorXd(), times[row], !u_here);
    bool hard_row = false;
    for (int i = 0; i < n; ++i) {
      if (constraints.reads_control(i) && !u_here) continue;
      const PathConstraintSpec& spec = constraints.spec(i);
      const double e = PathConstraints::Violation(spec, g(i));
      worst[static_cast<std::size_t>(i)] = std::max(worst[static_cast<std::size_t>(i)], e);
      const double bound = g(i) < spec.lower ? spec.lower : spec.upper;
      if (!(e > kBoundTolerance * (1.0 + std::abs(bound)))) continue;
      if (std::isnan(first[static_cast<std::size_t>(i)]))
        first[static_cast<std::size_t>(i)] = times[row];
      if (!spec.soft) hard_row = true;
    }
    if (hard_row && d->path_constraint_violation_rows++ == 0)
      d->first_path_constraint_violation_t = times[row];
  }
  auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
  };
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (int i = 0; i < n; ++i) {
    const PathConstraintSpec& spec = constraints.spec(i);
    nlohmann::ordered_json item;
    item["expr"] = spec.expr;
    item["lower"] = number(spec.lower);
    item["upper"] = number(spec.upper);
    item["soft"] = spec.soft;
    // +inf (a non-finite value) is written as the string "inf": JSON has no infinity.
    item["max_violation"] = std::isfinite(worst[static_cast<std::size_t>(i)])
                                ? nlohmann::ordered_json(worst[static_cast<std::size_t>(i)])
                                : nlohmann::ordered_json("inf");
    item["first_violation_time"] = TimeOrNull(first[static_cast<std::size_t>(i)]);
    list.push_back(item);
  }
  return list;
}

RunStatus ClassifyRun(bool completed, const Degradation& d) {
  if (!completed) return RunStatus::kFailed;
  return d.any() ? RunStatus::kDegraded : RunStatus::kOk;
}

}  // namespace nmpc
