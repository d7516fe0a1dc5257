#include "nmpc_sim/references/flat_output_trajectory.h"

#include <cmath>

namespace nmpc {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

// d^n/dt^n [amplitude * cos(w t + phase)]
double CosDerivative(double amplitude, double w, double phase, double t, int n) {
  return amplitude * std::pow(w, n) * std::cos(w * t + phase + n * kHalfPi);
}

class Lemniscate final : public FlatOutputTrajectory {
 public:
  explicit Lemniscate(const LemniscateOptions& o) : o_(o), w_(std::sqrt(2.0) / o.tfac) {}
  FlatOutputs Evaluate(double t) const override {
    FlatOutputs out;
    for (int n = 0; n <= 4; ++n) {
      // y = (a/2) sin(2 w t) = (a/2) cos(2 w t - pi/2)
      out.derivatives[n] << CosDerivative(o_.amplitude, w_, 0.0, t, n),
          CosDerivative(0.5 * o_.amplitude, 2.0 * w_, -kHalfPi, t, n), n == 0 ? o_.altitude : 0.0,
          0.0;
    }
    return out;
  }

 private:
  LemniscateOptions o_;
  double w_;
};

class Circle final : public FlatOutputTrajectory {
 public:
  explicit Circle(const CircleOptions& o) : o_(o) {}
  FlatOutputs Evaluate(double t) const override {
    FlatOutputs out;
    for (int n = 0; n <= 4; ++n) {
      out.derivatives[n] << CosDerivative(o_.radius, o_.omega, 0.0, t, n),
          CosDerivative(o_.radius, o_.omega, -kHalfPi, t, n), n == 0 ? o_.altitude : 0.0, 0.0;
    }
    return out;
  }

 private:
  CircleOptions o_;
};

class Hover final : public FlatOutputTrajectory {
 public:
  explicit Hover(const HoverOptions& o) : o_(o) {}
  FlatOutputs Evaluate(double) const override {
    FlatOutputs out;
    out.derivatives[0] = o_.point;
    for (int n = 1; n <= 4; ++n) out.derivatives[n].setZero();
    return out;
  }

 private:
  HoverOptions o_;
};

}  // namespace

std::unique_ptr<FlatOutputTrajectory> MakeLemniscate(const LemniscateOptions& o) {
  return std::make_unique<Lemniscate>(o);
}
std::unique_ptr<FlatOutputTrajectory> MakeCircle(const CircleOptions& o) {
  return std::make_unique<Circle>(o);
}
std::unique_ptr<FlatOutputTrajectory> MakeHover(const HoverOptions& o) {
  return std::make_unique<Hover>(o);
}

}  // namespace nmpc
