#include "nmpc_sim/io/result_writers.h"

#include <cmath>
#include <exception>

#include <fmt/format.h>

namespace nmpc {

std::string FormatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

std::string TrajectoryCsv(const Plant& plant, const Reference* reference,
                          const SimulationResult& result,
                          const std::vector<std::pair<std::string, std::vector<double>>>& extra) {
  const bool with_ref = reference != nullptr && reference->has_state();
  const bool with_ref_u = reference != nullptr && reference->has_control();
  std::string out = "t";
  for (const auto& n : plant.state_names()) out += "," + n;
  for (const auto& n : plant.control_names()) out += "," + n;
  if (with_ref)
    for (const auto& n : plant.state_names()) out += ",ref_" + n;
  if (with_ref_u)
    for (const auto& n : plant.control_names()) out += ",ref_" + n;
  for (const auto& column : extra) out += "," + column.first;
  out += "\n";
  // A reference that cannot be evaluated at a row (it may be what ended the
  // run) gives nan columns, never a lost file.
  Eigen::VectorXd r;
  const auto append_reference = [&](void (Reference::*eval)(double, Eigen::VectorXd*) const, int n,
                                    double t) {
    try {
      (reference->*eval)(t, &r);
    } catch (const std::exception&) {
      r.resize(0);
    }
    if (r.size() != n) r.setConstant(n, NAN);
    for (Eigen::Index j = 0; j < n; ++j) out += "," + FormatNumber(r(j));
  };
  for (size_t i = 0; i < result.times.size(); ++i) {
    const double t = result.times[i];
    out += FormatNumber(t);
    for (Eigen::Index j = 0; j < result.states[i].size(); ++j)
      out += "," + FormatNumber(result.states[i](j));
    for (Eigen::Index j = 0; j < result.controls[i].size(); ++j)
      out += "," + FormatNumber(result.controls[i](j));
    if (with_ref) append_reference(&Reference::State, plant.num_states(), t);
    if (with_ref_u) append_reference(&Reference::Control, plant.num_controls(), t);
    for (const auto& column : extra)
      out += "," + FormatNumber(i < column.second.size() ? column.second[i] : NAN);
    out += "\n";
  }
  return out;
}

std::string SolvesCsv(const std::vector<SolveRecord>& solves) {
  std::string out =
      "t,status,iterations,objective,constraint_violation,solve_wall_s,eval_wall_s,used_iterate,"
      "start,prepare_wall_s,feedback_wall_s,qp_iterations\n";
  for (const auto& s : solves)
    out += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{}\n", FormatNumber(s.t), s.status, s.iterations,
        FormatNumber(s.objective), FormatNumber(s.constraint_violation),
        FormatNumber(s.solve_wall_s), FormatNumber(s.eval_wall_s), s.used_iterate ? 1 : 0, s.start,
        FormatNumber(s.prepare_wall_s), FormatNumber(s.feedback_wall_s), s.qp_iterations);
  return out;
}

std::string PlansCsv(const Plant& plant, const std::vector<PlanRecord>& plans) {
  std::string out = "t_solve,k,t";
  for (const auto& n : plant.state_names()) out += "," + n;
  for (const auto& n : plant.control_names()) out += "," + n;
  out += "\n";
  for (const auto& p : plans) {
    for (Eigen::Index k = 0; k < p.times.size(); ++k) {
      out += fmt::format("{},{},{}", FormatNumber(p.t_solve), k, FormatNumber(p.times(k)));
      for (Eigen::Index j = 0; j < p.states.cols(); ++j)
        out += "," + FormatNumber(k < p.states.rows() ? p.states(k, j) : NAN);
      for (Eigen::Index j = 0; j < p.controls.cols(); ++j)
        out += "," + FormatNumber(k < p.controls.rows() ? p.controls(k, j) : NAN);
      out += "\n";
    }
  }
  return out;
}

}  // namespace nmpc
