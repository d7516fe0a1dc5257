#include "nmpc_sim/controllers/control_bounds.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace nmpc {

bool ControlBounds::IsValid(int nu, std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (empty()) return true;
  if (lower.size() != nu || upper.size() != nu)
    return fail(fmt::format("control bounds must have {} entries each, got {} and {}", nu,
                            lower.size(), upper.size()));
  for (int i = 0; i < nu; ++i) {
    if (std::isnan(lower(i)) || std::isnan(upper(i)))
      return fail(fmt::format("control bound {} is NaN", i));
    if (lower(i) > upper(i))
      return fail(fmt::format("lower control bound {} is above the upper bound {} (control {})",
                              lower(i), upper(i), i));
    if (lower(i) == INFINITY || upper(i) == -INFINITY)
      return fail(fmt::format("the bounds of control {} admit nothing", i));
  }
  return true;
}

Eigen::VectorXd ControlBounds::Excess(const Eigen::VectorXd& u) const {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(u.size());
  if (empty()) return e;
  for (Eigen::Index i = 0; i < u.size(); ++i)
    e(i) = std::max({0.0, lower(i) - u(i), u(i) - upper(i)});
  return e;
}

bool ControlBounds::Clip(Eigen::VectorXd* u) const {
  if (empty()) return false;
  bool saturated = false;
  for (Eigen::Index i = 0; i < u->size(); ++i) {
    const double v = (*u)(i);
    if (v < lower(i)) {
      saturated |= lower(i) - v > kSaturationTolerance * (1.0 + std::abs(lower(i)));
      (*u)(i) = lower(i);
    } else if (v > upper(i)) {
      saturated |= v - upper(i) > kSaturationTolerance * (1.0 + std::abs(upper(i)));
      (*u)(i) = upper(i);
    }
  }
  return saturated;
}

}  // namespace nmpc
