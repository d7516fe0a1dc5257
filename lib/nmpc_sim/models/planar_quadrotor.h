#pragma once
// Planar quadrotor:  x'' = -(u1 + u2) sin(theta) / m,
//   y'' = (u1 + u2) cos(theta) / m - g,  theta'' = r (u1 - u2) / I_B.
// State [x y theta dx dy dtheta], control [u1 u2]. Source: pycollimator's
// PlanarQuadrotor (the LQR tests' plant); the project's spec, section 7.2.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

struct PlanarQuadrotorParameters {
  double m = 1.0;    ///< kg
  double I_B = 1.0;  ///< kg m^2
  double r = 0.5;    ///< m, rotor arm
  double g = 9.81;   ///< m/s^2
};

struct PlanarQuadrotorModel {
  static constexpr int kNumStates = 6;
  static constexpr int kNumControls = 2;
  static constexpr bool kTimeInvariant = true;  ///< Rhs does not read t
  using Parameters = PlanarQuadrotorParameters;
  static const char* TypeName() { return "planar_quadrotor"; }
  static std::vector<std::string> StateNames() { return {"x", "y", "theta", "dx", "dy", "dtheta"}; }
  static std::vector<std::string> ControlNames() { return {"u1", "u2"}; }
  static std::vector<std::string> StateUnits() { return {"m", "m", "rad", "m/s", "m/s", "rad/s"}; }
  static std::vector<std::string> ControlUnits() { return {"N", "N"}; }  // rotor thrusts
  static std::vector<ParameterInfo> Describe(const Parameters& p) {
    return {PositiveRange({"m", p.m, "kg", "mass"}),
            PositiveRange({"I_B", p.I_B, "kg m^2", "moment of inertia"}),
            PositiveRange({"r", p.r, "m", "rotor arm"}),
            NonNegativeRange({"g", p.g, "m/s^2", "gravitational acceleration"})};
  }
  static bool Assign(const std::string& name, double v, Parameters* p) {
    if (name == "m") p->m = v;
    else if (name == "I_B") p->I_B = v;
    else if (name == "r") p->r = v;
    else if (name == "g") p->g = v;
    else return false;
    return true;
  }
  template <typename T>
  static void Rhs(const Parameters& p, const Eigen::Matrix<T, 6, 1>& s,
                  const Eigen::Matrix<T, 2, 1>& u, double /*t*/, Eigen::Matrix<T, 6, 1>* xdot) {
    using std::cos;
    using std::sin;
    const T thrust = u(0) + u(1);
    (*xdot)(0) = s(3);
    (*xdot)(1) = s(4);
    (*xdot)(2) = s(5);
    (*xdot)(3) = -thrust * sin(s(2)) / p.m;
    (*xdot)(4) = thrust * cos(s(2)) / p.m - p.g;
    (*xdot)(5) = p.r * (u(0) - u(1)) / p.I_B;
  }
};

}  // namespace nmpc
