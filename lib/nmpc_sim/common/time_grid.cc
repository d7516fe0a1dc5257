#include "nmpc_sim/common/time_grid.h"

#include <algorithm>
#include <cmath>

namespace nmpc {
namespace {

constexpr int kMaxPlaces = 15;
constexpr double kExactIntegerLimit = 9007199254740992.0;  // 2^53

double Pow10(int d) {
  double p = 1.0;
  for (int i = 0; i < d; ++i) p *= 10.0;  // exact for d <= 22
  return p;
}

}  // namespace

int DecimalPlaces(double v) {
  if (!std::isfinite(v)) return -1;
  for (int d = 0; d <= kMaxPlaces; ++d) {
    const double scale = Pow10(d);
    const double m = std::nearbyint(v * scale);
    if (std::abs(m) >= kExactIntegerLimit) return -1;
    if (m / scale == v) return d;
  }
  return -1;
}

TimeGrid::TimeGrid(double t0, double dt) : t0_(t0), dt_(dt) {
  const int a = DecimalPlaces(t0), b = DecimalPlaces(dt);
  if (a < 0 || b < 0) return;
  places_ = std::max(a, b);
  scale_ = Pow10(places_);
  start_ = std::nearbyint(t0 * scale_);
  step_ = std::nearbyint(dt * scale_);
  if (!(std::abs(start_) < kExactIntegerLimit && std::abs(step_) < kExactIntegerLimit &&
        start_ / scale_ == t0 && step_ / scale_ == dt))
    places_ = -1;
}

double TimeGrid::operator()(long k) const {
  if (places_ >= 0) {
    const double n = start_ + static_cast<double>(k) * step_;
    // Exact while every partial result is an integer below 2^53.
    if (std::abs(static_cast<double>(k)) * std::abs(step_) < kExactIntegerLimit &&
        std::abs(n) < kExactIntegerLimit)
      return n / scale_;
  }
  return t0_ + static_cast<double>(k) * dt_;
}

}  // namespace nmpc
