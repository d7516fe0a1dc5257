#include "nmpc_sim/references/quadcopter_flatness.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace nmpc {

Eigen::Matrix<double, 16, 1> QuadcopterFlatnessMap(const FlatOutputs& sigma,
                                                   const QuadcopterParameters& p) {
  using Eigen::Vector3d;
  const Eigen::Vector4d& s0 = sigma.derivatives[0];
  const Eigen::Vector4d& s1 = sigma.derivatives[1];
  const Eigen::Vector4d& s2 = sigma.derivatives[2];
  const Eigen::Vector4d& s3 = sigma.derivatives[3];
  const Eigen::Vector4d& s4 = sigma.derivatives[4];
  const double psi_flat = s0(3), dpsi_flat = s1(3), ddpsi_flat = s2(3);

  const Vector3d alpha = s2.head<3>() + Vector3d(0.0, 0.0, p.g);
  const Vector3d& beta = alpha;  // no rotor drag
  const Vector3d xc(std::cos(psi_flat), std::sin(psi_flat), 0.0);
  const Vector3d yc(-std::sin(psi_flat), std::cos(psi_flat), 0.0);

  const Vector3d yc_x_alpha = yc.cross(alpha);
  if (yc_x_alpha.norm() < 1e-9)
    throw std::domain_error("flatness map singular: thrust direction parallel to y_C");
  const Vector3d xb = yc_x_alpha.normalized();
  const Vector3d yb = beta.cross(xb).normalized();
  const Vector3d zb = xb.cross(yb);

  Eigen::Matrix3d R;
  R.col(0) = xb;
  R.col(1) = yb;
  R.col(2) = zb;
  const double phi = std::atan2(R(2, 1), R(2, 2));
  const double theta = std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2)));
  const double psi = std::atan2(R(1, 0), R(0, 0));

  const double c = zb.dot(alpha);
  if (std::abs(c) < 1e-9) throw std::domain_error("flatness map singular: thrust -> 0");
  const Vector3d jerk = s3.head<3>();
  const Vector3d snap = s4.head<3>();
  const double yc_x_zb = yc.cross(zb).norm();

  const double q = xb.dot(jerk) / c;
  const double pr = -yb.dot(jerk) / c;
  const double r = (dpsi_flat * xc.dot(xb) + q * yc.dot(zb)) / yc_x_zb;

  const double cphi = std::cos(phi), sphi = std::sin(phi);
  const double cth = std::cos(theta), tth = std::tan(theta);
  Eigen::Matrix3d Winv;
  Winv << 1.0, sphi * tth, cphi * tth, 0.0, cphi, -sphi, 0.0, sphi / cth, cphi / cth;
  const Vector3d nu(pr, q, r);
  const Vector3d deta = Winv * nu;

  const double cdot = zb.dot(jerk);
  const double dq = (xb.dot(snap) - 2.0 * cdot * q - c * pr * r) / c;
  const double dp = (-yb.dot(snap) - 2.0 * cdot * pr + c * q * r) / c;
  const double dr = (dq * yc.dot(zb) + ddpsi_flat * xc.dot(xb) + 2.0 * dpsi_flat * r * xc.dot(yb) -
                     2.0 * dpsi_flat * q * xc.dot(zb) - pr * q * yc.dot(yb) - pr * r * yc.dot(zb)) /
                    yc_x_zb;
  const Vector3d dnu(dp, dq, dr);
  const Vector3d inertia(p.Ixx, p.Iyy, p.Izz);
  const Vector3d tau = inertia.cwiseProduct(dnu) + nu.cross(inertia.cwiseProduct(nu));

  // u = S^-1 [T, tau_x, tau_y, tau_z] in closed form (spec 1.4).
  const double thrust = p.m * c;
  Eigen::Matrix<double, 16, 1> out;
  out << s0.head<3>(), phi, theta, psi, s1.head<3>(), deta,
      thrust / (4 * p.k) - tau(1) / (2 * p.k * p.l) - tau(2) / (4 * p.b),
      thrust / (4 * p.k) - tau(0) / (2 * p.k * p.l) + tau(2) / (4 * p.b),
      thrust / (4 * p.k) + tau(1) / (2 * p.k * p.l) - tau(2) / (4 * p.b),
      thrust / (4 * p.k) + tau(0) / (2 * p.k * p.l) + tau(2) / (4 * p.b);
  return out;
}

}  // namespace nmpc
