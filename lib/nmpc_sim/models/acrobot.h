#pragma once
// Acrobot: two links, torque at the elbow only.
//
//   state   x = [q1 q2 dq1 dq2]  (q1 from hanging down, q2 relative to link 1)
//   control u = [tau]            (a length-1 vector; always applied)
//
//   M(q) q'' + C(q, q') q' = tau_g(q) + B tau,  B = [0, 1]'
//   M = [I1 + I2 + m2 l1^2 + 2 m2 l1 lc2 c2,  I2 + m2 l1 lc2 c2;
//        I2 + m2 l1 lc2 c2,                   I2]
//   C = [-2 m2 l1 lc2 s2 dq2,  -m2 l1 lc2 s2 dq2;  m2 l1 lc2 s2 dq1,  0]
//   tau_g = [-m1 g lc1 s1 - m2 g (l1 s1 + lc2 s12);  -m2 g lc2 s12]
//
// I1, I2 are inertias about the pivots. Defaults are the notebook's
// configuration (the reference class's own defaults are not physical).
// Source: pycollimator `models/acrobot.py`; Underactuated Robotics ch. 3;
// the project's spec, section 2.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

struct AcrobotParameters {
  double m1 = 1.0;    ///< kg
  double m2 = 1.0;    ///< kg
  double l1 = 1.0;    ///< m
  double lc1 = 0.5;   ///< m, pivot to centre of mass of link 1
  double lc2 = 1.0;   ///< m, elbow to centre of mass of link 2
  double I1 = 0.333;  ///< kg m^2, link 1 about the shoulder
  double I2 = 1.33;   ///< kg m^2, link 2 about the elbow
  double g = 9.81;    ///< m/s^2
};

struct AcrobotModel {
  static constexpr int kNumStates = 4;
  static constexpr int kNumControls = 1;
  static constexpr bool kTimeInvariant = true;  ///< Rhs does not read t
  using Parameters = AcrobotParameters;
  static const char* TypeName() { return "acrobot"; }
  static std::vector<std::string> StateNames() { return {"q1", "q2", "dq1", "dq2"}; }
  static std::vector<std::string> ControlNames() { return {"tau"}; }
  static std::vector<std::string> StateUnits() { return {"rad", "rad", "rad/s", "rad/s"}; }
  static std::vector<std::string> ControlUnits() { return {"N m"}; }  // at the elbow
  static std::vector<ParameterInfo> Describe(const Parameters& p) {
    return {PositiveRange({"m1", p.m1, "kg", "mass of link 1"}),
            PositiveRange({"m2", p.m2, "kg", "mass of link 2"}),
            PositiveRange({"l1", p.l1, "m", "length of link 1"}),
            NonNegativeRange({"lc1", p.lc1, "m", "shoulder to centre of mass of link 1"}),
            NonNegativeRange({"lc2", p.lc2, "m", "elbow to centre of mass of link 2"}),
            PositiveRange({"I1", p.I1, "kg m^2", "inertia of link 1 about the shoulder"}),
            PositiveRange({"I2", p.I2, "kg m^2", "inertia of link 2 about the elbow"}),
            NonNegativeRange({"g", p.g, "m/s^2", "gravitational acceleration"})};
  }
  static bool Assign(const std::string& name, double v, Parameters* p) {
    if (name == "m1") p->m1 = v;
    else if (name == "m2") p->m2 = v;
    else if (name == "l1") p->l1 = v;
    else if (name == "lc1") p->lc1 = v;
    else if (name == "lc2") p->lc2 = v;
    else if (name == "I1") p->I1 = v;
    else if (name == "I2") p->I2 = v;
    else if (name == "g") p->g = v;
    else return false;
    return true;
  }

  /// det M(q) over the square of M's largest entry: zero where the mass
  /// matrix is singular (only for non-physical parameters).
  static double SingularityMargin(const Parameters& p, const Eigen::Matrix<double, 4, 1>& s) {
    const double c2 = std::cos(s(1));
    const double a = p.m2 * p.l1 * p.lc2;
    const double m11 = p.I1 + p.I2 + p.m2 * p.l1 * p.l1 + 2.0 * a * c2;
    const double m12 = p.I2 + a * c2;
    const double m22 = p.I2;
    const double entry = std::max({std::abs(m11), std::abs(m12), std::abs(m22)});
    return entry > 0 ? (m11 * m22 - m12 * m12) / (entry * entry) : 0.0;
  }
  static const char* SingularityDescription() {
    return "the mass matrix M(q) is singular (det M = 0)";
  }

  template <typename T>
  static void Rhs(const Parameters& p, const Eigen::Matrix<T, 4, 1>& s,
                  const Eigen::Matrix<T, 1, 1>& u, double /*t*/, Eigen::Matrix<T, 4, 1>* xdot) {
    using std::cos;
    using std::sin;
    const T& q1 = s(0);
    const T& q2 = s(1);
    const T& dq1 = s(2);
    const T& dq2 = s(3);
    const T c2 = cos(q2), s2 = sin(q2), s1 = sin(q1), s12 = sin(q1 + q2);
    const double a = p.m2 * p.l1 * p.lc2;
    const T m11 = p.I1 + p.I2 + p.m2 * p.l1 * p.l1 + 2.0 * a * c2;
    const T m12 = p.I2 + a * c2;
    const double m22 = p.I2;
    // rhs = tau_g + B tau - C q'
    const T h1 = -p.m1 * p.g * p.lc1 * s1 - p.m2 * p.g * (p.l1 * s1 + p.lc2 * s12) -
                 (-2.0 * a * s2 * dq2 * dq1 - a * s2 * dq2 * dq2);
    const T h2 = -p.m2 * p.g * p.lc2 * s12 + u(0) - a * s2 * dq1 * dq1;
    const T det = m11 * m22 - m12 * m12;
    Eigen::Matrix<T, 4, 1>& d = *xdot;
    d(0) = dq1;
    d(1) = dq2;
    d(2) = (m22 * h1 - m12 * h2) / det;
    d(3) = (-m12 * h1 + m11 * h2) / det;
  }
};

}  // namespace nmpc
