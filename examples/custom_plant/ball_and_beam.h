#pragma once
// Ball and beam (a compiled plant written once as a scalar template; its
// Jacobians and Hessians come from nmpc-sim's AD kernels).
//
//   state   x = [r, dr, a, da]   ball position on the beam [m], its rate,
//                                beam angle [rad], its rate
//   control u = [tau]            torque on the beam [N m]
//
//   (Jb/R^2 + m) r'' = m r a'^2 - m g sin a        (rolling ball, no slip)
//   (J + m r^2) a''  = tau - 2 m r r' a' - m g r cos a
//
// Hauser, Sastry & Kokotovic, "Nonlinear control via approximate
// input-output linearization: the ball and beam example", IEEE TAC 37(3),
// 1992.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"

struct BallAndBeamParameters {
  double m = 0.05;   ///< kg, ball mass
  double R = 0.01;   ///< m, ball radius
  double Jb = 2e-6;  ///< kg m^2, ball inertia (2/5 m R^2)
  double J = 0.02;   ///< kg m^2, beam inertia
  double g = 9.81;   ///< m/s^2
};

struct BallAndBeamModel {
  static constexpr int kNumStates = 4;
  static constexpr int kNumControls = 1;
  static constexpr bool kTimeInvariant = true;  // checked by nmpc-sim
  using Parameters = BallAndBeamParameters;
  static const char* TypeName() { return "ball_and_beam"; }
  static std::vector<std::string> StateNames() { return {"r", "dr", "a", "da"}; }
  static std::vector<std::string> ControlNames() { return {"tau"}; }
  static std::vector<std::string> StateUnits() { return {"m", "m/s", "rad", "rad/s"}; }
  static std::vector<std::string> ControlUnits() { return {"N m"}; }
  static std::vector<nmpc::ParameterInfo> Describe(const Parameters& p) {
    return {nmpc::PositiveRange({"m", p.m, "kg", "ball mass"}),
            nmpc::PositiveRange({"R", p.R, "m", "ball radius"}),
            nmpc::NonNegativeRange({"Jb", p.Jb, "kg m^2", "ball inertia"}),
            nmpc::PositiveRange({"J", p.J, "kg m^2", "beam inertia"}),
            nmpc::NonNegativeRange({"g", p.g, "m/s^2", "gravitational acceleration"})};
  }
  static bool Assign(const std::string& name, double v, Parameters* p) {
    if (name == "m") p->m = v;
    else if (name == "R") p->R = v;
    else if (name == "Jb") p->Jb = v;
    else if (name == "J") p->J = v;
    else if (name == "g") p->g = v;
    else return false;
    return true;
  }
  template <typename T>
  static void Rhs(const Parameters& p, const Eigen::Matrix<T, 4, 1>& x,
                  const Eigen::Matrix<T, 1, 1>& u, double /*t*/, Eigen::Matrix<T, 4, 1>* xdot) {
    using std::cos;
    using std::sin;
    const T& r = x(0);
    const T& dr = x(1);
    const T& a = x(2);
    const T& da = x(3);
    (*xdot)(0) = dr;
    (*xdot)(1) = (p.m * r * da * da - p.m * p.g * sin(a)) / (p.Jb / (p.R * p.R) + p.m);
    (*xdot)(2) = da;
    (*xdot)(3) = (u(0) - 2.0 * p.m * r * dr * da - p.m * p.g * r * cos(a)) / (p.J + p.m * r * r);
  }
};
