#pragma once
// Quadcopter with Euler angles (ZYX), squared rotor speeds as controls.
//
//   state   x = [x y z phi theta psi dx dy dz dphi dtheta dpsi]
//   control u = [u1 u2 u3 u4],  u_i = omega_i^2 (no clipping, no sign limit)
//
//   xi'' = (1/m) ([0, 0, -m g] + R(phi, theta, psi) [0, 0, k sum u])
//   nu   = W(phi, theta) eta',  nu' = I^-1 (tau_B - nu x (I nu))
//   eta'' = (d/dt W^-1) nu + W^-1 nu'
//   tau_B = [l k (u4 - u2), l k (u3 - u1), b (-u1 + u2 - u3 + u4)]
//
// R = Rz(psi) Ry(theta) Rx(phi). W^-1 is singular at theta = +-pi/2.
// Source: pycollimator `models/quadcopter/quadcopter.py`; the project's
// reference-implementation spec, section 1.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

struct QuadcopterParameters {
  double Ixx = 1.0;    ///< kg m^2
  double Iyy = 1.0;    ///< kg m^2
  double Izz = 2.0;    ///< kg m^2
  double k = 1.0;      ///< thrust coefficient, N s^2
  double b = 0.5;      ///< drag-torque coefficient, N m s^2
  double l = 1.0 / 3;  ///< arm length, m
  double m = 2.0;      ///< mass, kg
  double g = 9.81;     ///< gravity, m/s^2
};

struct QuadcopterModel {
  static constexpr int kNumStates = 12;
  static constexpr int kNumControls = 4;
  static constexpr bool kTimeInvariant = true;  ///< Rhs does not read t
  using Parameters = QuadcopterParameters;
  static const char* TypeName() { return "quadcopter"; }
  static std::vector<std::string> StateNames() {
    return {"x", "y", "z", "phi", "theta", "psi", "dx", "dy", "dz", "dphi", "dtheta", "dpsi"};
  }
  static std::vector<std::string> ControlNames() { return {"u1", "u2", "u3", "u4"}; }
  static std::vector<std::string> StateUnits() {
    return {"m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s"};
  }
  /// u_i is the squared rotor speed omega_i^2.
  static std::vector<std::string> ControlUnits() {
    return {"rad^2/s^2", "rad^2/s^2", "rad^2/s^2", "rad^2/s^2"};
  }
  static std::vector<ParameterInfo> Describe(const Parameters& p) {
    return {PositiveRange({"Ixx", p.Ixx, "kg m^2", "moment of inertia about body x"}),
            PositiveRange({"Iyy", p.Iyy, "kg m^2", "moment of inertia about body y"}),
            PositiveRange({"Izz", p.Izz, "kg m^2", "moment of inertia about body z"}),
            PositiveRange({"k", p.k, "N s^2", "thrust per squared rotor speed"}),
            NonNegativeRange({"b", p.b, "N m s^2", "yaw torque per squared rotor speed"}),
            PositiveRange({"l", p.l, "m", "arm length"}),
            PositiveRange({"m", p.m, "kg", "mass"}),
            NonNegativeRange({"g", p.g, "m/s^2", "gravitational acceleration"})};
  }
  static bool Assign(const std::string& name, double v, Parameters* p) {
    if (name == "Ixx") p->Ixx = v;
    else if (name == "Iyy") p->Iyy = v;
    else if (name == "Izz") p->Izz = v;
    else if (name == "k") p->k = v;
    else if (name == "b") p->b = v;
    else if (name == "l") p->l = v;
    else if (name == "m") p->m = v;
    else if (name == "g") p->g = v;
    else return false;
    return true;
  }

  /// W^-1 (the Euler-angle rates) is singular where cos(theta) = 0.
  static double SingularityMargin(const Parameters&, const Eigen::Matrix<double, 12, 1>& s) {
    return std::cos(s(4));
  }
  static const char* SingularityDescription() {
    return "pitch theta at +-pi/2 (cos theta = 0: the ZYX Euler-angle rates are singular)";
  }

  template <typename T>
  static void Rhs(const Parameters& p, const Eigen::Matrix<T, 12, 1>& s,
                  const Eigen::Matrix<T, 4, 1>& u, double /*t*/, Eigen::Matrix<T, 12, 1>* xdot) {
    using std::cos;
    using std::sin;
    const T& phi = s(3);
    const T& theta = s(4);
    const T& psi = s(5);
    const T cphi = cos(phi), sphi = sin(phi);
    const T cth = cos(theta), sth = sin(theta);
    const T cpsi = cos(psi), spsi = sin(psi);
    const T tth = sth / cth;

    // Translational: xi'' = R e3 T / m - g e3, with R e3 the third column of R.
    const T thrust = p.k * (u(0) + u(1) + u(2) + u(3));
    const T r02 = cpsi * sth * cphi + spsi * sphi;
    const T r12 = spsi * sth * cphi - cpsi * sphi;
    const T r22 = cth * cphi;

    // Rotational.
    const T& dphi = s(9);
    const T& dth = s(10);
    const T& dpsi = s(11);
    // nu = W eta'
    const T nu_p = dphi - sth * dpsi;
    const T nu_q = cphi * dth + cth * sphi * dpsi;
    const T nu_r = -sphi * dth + cth * cphi * dpsi;
    const T tau_x = p.l * p.k * (u(3) - u(1));
    const T tau_y = p.l * p.k * (u(2) - u(0));
    const T tau_z = p.b * (-u(0) + u(1) - u(2) + u(3));
    // nu' = I^-1 (tau - nu x (I nu))
    const T Inu_x = p.Ixx * nu_p, Inu_y = p.Iyy * nu_q, Inu_z = p.Izz * nu_r;
    const T dnu_p = (tau_x - (nu_q * Inu_z - nu_r * Inu_y)) / p.Ixx;
    const T dnu_q = (tau_y - (nu_r * Inu_x - nu_p * Inu_z)) / p.Iyy;
    const T dnu_r = (tau_z - (nu_p * Inu_y - nu_q * Inu_x)) / p.Izz;
    // W^-1 and its time derivative.
    const T wi01 = sphi * tth, wi02 = cphi * tth;
    const T wi21 = sphi / cth, wi22 = cphi / cth;
    const T c2 = cth * cth;
    const T dwi01 = dphi * cphi * tth + dth * sphi / c2;
    const T dwi02 = -dphi * sphi * tth + dth * cphi / c2;
    const T dwi11 = -dphi * sphi;
    const T dwi12 = -dphi * cphi;
    const T dwi21 = dphi * cphi / cth + dth * sphi * tth / cth;
    const T dwi22 = -dphi * sphi / cth + dth * cphi * tth / cth;

    Eigen::Matrix<T, 12, 1>& d = *xdot;
    d(0) = s(6);
    d(1) = s(7);
    d(2) = s(8);
    d(3) = dphi;
    d(4) = dth;
    d(5) = dpsi;
    d(6) = r02 * thrust / p.m;
    d(7) = r12 * thrust / p.m;
    d(8) = r22 * thrust / p.m - p.g;
    d(9) = dwi01 * nu_q + dwi02 * nu_r + dnu_p + wi01 * dnu_q + wi02 * dnu_r;
    d(10) = dwi11 * nu_q + dwi12 * nu_r + cphi * dnu_q - sphi * dnu_r;
    d(11) = dwi21 * nu_q + dwi22 * nu_r + wi21 * dnu_q + wi22 * dnu_r;
  }
};

}  // namespace nmpc
