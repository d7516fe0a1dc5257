#pragma once
// Damped pendulum:  theta' = omega,
//   omega' = -(g/L) sin(theta) - b/(m L^2) omega + tau/(m L^2).
// State [theta omega], control [tau]. Source: pycollimator's Pendulum
// (the NMPC tests' plant); the project's spec, section 7.1.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

struct PendulumParameters {
  double m = 1.0;   ///< kg
  double g = 9.81;  ///< m/s^2
  double L = 1.0;   ///< m
  double b = 0.0;   ///< N m s, viscous damping
};

struct PendulumModel {
  static constexpr int kNumStates = 2;
  static constexpr int kNumControls = 1;
  static constexpr bool kTimeInvariant = true;  ///< Rhs does not read t
  using Parameters = PendulumParameters;
  static const char* TypeName() { return "pendulum"; }
  static std::vector<std::string> StateNames() { return {"theta", "omega"}; }
  static std::vector<std::string> ControlNames() { return {"tau"}; }
  static std::vector<std::string> StateUnits() { return {"rad", "rad/s"}; }
  static std::vector<std::string> ControlUnits() { return {"N m"}; }
  static std::vector<ParameterInfo> Describe(const Parameters& p) {
    return {PositiveRange({"m", p.m, "kg", "bob mass"}),
            NonNegativeRange({"g", p.g, "m/s^2", "gravitational acceleration"}),
            PositiveRange({"L", p.L, "m", "rod length"}),
            NonNegativeRange({"b", p.b, "N m s", "viscous damping"})};
  }
  static bool Assign(const std::string& name, double v, Parameters* p) {
    if (name == "m") p->m = v;
    else if (name == "g") p->g = v;
    else if (name == "L") p->L = v;
    else if (name == "b") p->b = v;
    else return false;
    return true;
  }
  template <typename T>
  static void Rhs(const Parameters& p, const Eigen::Matrix<T, 2, 1>& s,
                  const Eigen::Matrix<T, 1, 1>& u, double /*t*/, Eigen::Matrix<T, 2, 1>* xdot) {
    using std::sin;
    const double mL2 = p.m * p.L * p.L;
    (*xdot)(0) = s(1);
    (*xdot)(1) = -(p.g / p.L) * sin(s(0)) - (p.b / mL2) * s(1) + u(0) / mL2;
  }
};

}  // namespace nmpc
