#pragma once
// Flat-output trajectories sigma(t) = [x, y, z, psi] with exact analytic time
// derivatives up to order 4, the inputs of the quadcopter flatness map.
//
//   lemniscate:  x = a cos(w t),  y = (a/2) sin(2 w t),  z = z0,  psi = 0,
//                w = sqrt(2) / tfac  (the notebooks' figure eight: a = 2, tfac = 1.2)
//   circle:      x = r cos(w t),  y = r sin(w t),  z = z0,  psi = 0
//   hover:       x, y, z, psi constant
//
// d^n/dt^n cos(w t) = w^n cos(w t + n pi/2) and likewise for sin, so every
// derivative is exact (no finite differences, no AD needed).

#include <array>
#include <memory>
#include <string>

#include <Eigen/Core>

namespace nmpc {

/// sigma and its derivatives: derivatives[n] is d^n sigma / dt^n, n = 0..4.
struct FlatOutputs {
  std::array<Eigen::Vector4d, 5> derivatives;
};

class FlatOutputTrajectory {
 public:
  virtual ~FlatOutputTrajectory() = default;
  virtual FlatOutputs Evaluate(double t) const = 0;
};

struct LemniscateOptions {
  double tfac = 1.2;       ///< time scale: w = sqrt(2) / tfac
  double amplitude = 2.0;  ///< m, half-width along x
  double altitude = 0.0;   ///< m, constant z
};

struct CircleOptions {
  double radius = 1.0;    ///< m
  double omega = 1.0;     ///< rad/s
  double altitude = 0.0;  ///< m
};

struct HoverOptions {
  Eigen::Vector4d point = Eigen::Vector4d::Zero();  ///< [x, y, z, psi]
};

std::unique_ptr<FlatOutputTrajectory> MakeLemniscate(const LemniscateOptions& options);
std::unique_ptr<FlatOutputTrajectory> MakeCircle(const CircleOptions& options);
std::unique_ptr<FlatOutputTrajectory> MakeHover(const HoverOptions& options);

}  // namespace nmpc
