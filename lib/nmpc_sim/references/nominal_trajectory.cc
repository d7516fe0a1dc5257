#include "nmpc_sim/references/nominal_trajectory.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

namespace nmpc {

const char* NominalInterpolationName(NominalInterpolation interpolation) {
  return interpolation == NominalInterpolation::kCubic ? "cubic" : "linear";
}

NominalInterpolation ParseNominalInterpolation(const std::string& name) {
  if (name == "linear") return NominalInterpolation::kLinear;
  if (name == "cubic") return NominalInterpolation::kCubic;
  throw std::invalid_argument(
      fmt::format("unknown nominal interpolation '{}' (expected 'linear' or 'cubic')", name));
}

const char* NominalControlName(NominalControl control) {
  return control == NominalControl::kZeroOrder ? "zero_order" : "linear";
}

NominalTrajectory::NominalTrajectory(const Eigen::VectorXd& times, const Eigen::MatrixXd& states,
                                     const Eigen::MatrixXd& controls,
                                     NominalInterpolation interpolation,
                                     const Eigen::MatrixXd& state_derivatives,
                                     NominalControl control,
                                     const Eigen::MatrixXd& left_state_derivatives)
    : times_(times),
      states_(states),
      controls_(controls),
      state_derivatives_(state_derivatives),
      left_state_derivatives_(left_state_derivatives),
      interpolation_(interpolation),
      control_(control) {
  const Eigen::Index K = times_.size();
  if (K == 0) throw std::invalid_argument("NominalTrajectory: at least one knot is needed");
  if (!times_.allFinite()) throw std::invalid_argument("NominalTrajectory: non-finite knot time");
  for (Eigen::Index k = 0; k + 1 < K; ++k)
    if (!(times_(k + 1) > times_(k)))
      throw std::invalid_argument(fmt::format(
          "NominalTrajectory: knot times must be strictly increasing (t[{}] = {} >= t[{}] = {})", k,
          times_(k), k + 1, times_(k + 1)));
  if (states_.rows() != K || states_.cols() == 0)
    throw std::invalid_argument(
        fmt::format("NominalTrajectory: states must be {} x nx with nx > 0, got {} x {}", K,
                    states_.rows(), states_.cols()));
  if (controls_.rows() != K && !(controls_.size() == 0 && controls_.cols() == 0))
    throw std::invalid_argument(
        fmt::format("NominalTrajectory: controls must have {} rows, got {}", K, controls_.rows()));
  if (controls_.size() == 0) controls_.resize(K, controls_.cols());
  if (!states_.allFinite() || !controls_.allFinite())
    throw std::invalid_argument("NominalTrajectory: non-finite state or control");
  if (interpolation_ == NominalInterpolation::kCubic || state_derivatives_.size() != 0) {
    if (state_derivatives_.rows() != K || state_derivatives_.cols() != states_.cols())
      throw std::invalid_argument(fmt::format(
          "NominalTrajectory: {} interpolation needs state derivatives of size {} x {}, got "
          "{} x {}",
          NominalInterpolationName(interpolation_), K, states_.cols(), state_derivatives_.rows(),
          state_derivatives_.cols()));
    if (!state_derivatives_.allFinite())
      throw std::invalid_argument("NominalTrajectory: non-finite state derivative");
  }
  if (left_state_derivatives_.size() == 0) {
    left_state_derivatives_ = state_derivatives_;
  } else if (left_state_derivatives_.rows() != state_derivatives_.rows() ||
             left_state_derivatives_.cols() != state_derivatives_.cols() ||
             !left_state_derivatives_.allFinite()) {
    throw std::invalid_argument(fmt::format(
        "NominalTrajectory: the left knot derivatives must be finite and {} x {}, got {} x {}",
        state_derivatives_.rows(), state_derivatives_.cols(), left_state_derivatives_.rows(),
        left_state_derivatives_.cols()));
  }
}

NominalTrajectory NominalTrajectory::FromCollocation(const Plant& plant,
                                                     const Eigen::VectorXd& times,
                                                     const Eigen::MatrixXd& states,
                                                     const Eigen::MatrixXd& controls,
                                                     NominalControl control) {
  const Eigen::Index K = times.size();
  if (states.rows() != K || states.cols() != plant.num_states() || controls.rows() != K ||
      controls.cols() != plant.num_controls())
    throw std::invalid_argument(fmt::format(
        "NominalTrajectory::FromCollocation: expected {} knots of {} states and {} controls, "
        "got states {} x {}, controls {} x {}",
        K, plant.num_states(), plant.num_controls(), states.rows(), states.cols(), controls.rows(),
        controls.cols()));
  Eigen::MatrixXd derivatives(K, states.cols());
  Eigen::VectorXd f;
  const std::unique_ptr<PlantWorkspace> ws = plant.MakeWorkspace();
  for (Eigen::Index k = 0; k < K; ++k) {
    plant.Dynamics(*ws, states.row(k).transpose(), controls.row(k).transpose(), times(k), &f);
    derivatives.row(k) = f.transpose();
  }
  Eigen::MatrixXd left = derivatives;
  if (control == NominalControl::kZeroOrder) {
    for (Eigen::Index k = 1; k < K; ++k) {
      plant.Dynamics(*ws, states.row(k).transpose(), controls.row(k - 1).transpose(), times(k), &f);
      left.row(k) = f.transpose();
    }
  }
  return NominalTrajectory(times, states, controls, NominalInterpolation::kCubic, derivatives,
                           control, left);
}

bool NominalTrajectory::Locate(double t, bool left_limit, int* k, double* s) const {
  const int last = num_knots() - 1;
  if (last == 0 || t < times_(0) || (left_limit && t == times_(0))) {
    *k = 0;
    *s = 0.0;
    return false;
  }
  if (t > times_(last)) {
    *k = last;
    *s = 0.0;
    return false;
  }
  // First knot strictly greater than t; the segment to its left contains t
  // (right segment at an interior knot), clamped to the last segment at t_N.
  const double* begin = times_.data();
  const int upper = static_cast<int>(std::upper_bound(begin, begin + last + 1, t) - begin);
  *k = std::min(upper - 1, last - 1);
  if (left_limit && *k > 0 && t == times_(*k)) --*k;  // the left segment, s = 1
  *s = (t - times_(*k)) / (times_(*k + 1) - times_(*k));
  return true;
}

void NominalTrajectory::Evaluate(double t, Eigen::VectorXd* x, Eigen::VectorXd* xdot,
                                 Eigen::VectorXd* u, bool left_limit) const {
  if (std::isnan(t)) throw std::invalid_argument("NominalTrajectory: time is NaN");
  int k = 0;
  double s = 0.0;
  const bool inside = Locate(t, left_limit, &k, &s);
  if (!inside) {
    if (x) *x = states_.row(k).transpose();
    if (xdot) xdot->setZero(states_.cols());
    if (u) *u = controls_.row(k).transpose();
    return;
  }
  const double h = times_(k + 1) - times_(k);
  if (u) {
    if (control_ == NominalControl::kLinear)
      *u = ((1.0 - s) * controls_.row(k) + s * controls_.row(k + 1)).transpose();
    else  // held; at t_N itself the last knot's control
      *u = controls_.row(!left_limit && k + 2 == num_knots() && t >= times_(k + 1) ? k + 1 : k)
               .transpose();
  }
  if (interpolation_ == NominalInterpolation::kLinear) {
    if (x) *x = ((1.0 - s) * states_.row(k) + s * states_.row(k + 1)).transpose();
    if (xdot) *xdot = ((states_.row(k + 1) - states_.row(k)) / h).transpose();
    return;
  }
  const double s2 = s * s, s3 = s2 * s;
  if (x) {
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
    const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    *x = (h00 * states_.row(k) + (h * h10) * state_derivatives_.row(k) + h01 * states_.row(k + 1) +
          (h * h11) * left_state_derivatives_.row(k + 1))
             .transpose();
  }
  if (xdot) {
    // d/dt = (1/h) d/ds.
    const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1;
    const double d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
    *xdot = ((d00 / h) * states_.row(k) + d10 * state_derivatives_.row(k) +
             (d01 / h) * states_.row(k + 1) + d11 * left_state_derivatives_.row(k + 1))
                .transpose();
  }
}

void NominalTrajectory::State(double t, Eigen::VectorXd* x) const {
  Evaluate(t, x, nullptr, nullptr);
}

void NominalTrajectory::Control(double t, Eigen::VectorXd* u) const {
  Evaluate(t, nullptr, nullptr, u);
}

void NominalTrajectory::StateDerivative(double t, Eigen::VectorXd* xdot) const {
  Evaluate(t, nullptr, xdot, nullptr);
}

}  // namespace nmpc
