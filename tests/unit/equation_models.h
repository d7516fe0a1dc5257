#pragma once
// The shipped plants written as equations (EquationsSpec), for the tests:
// each mirrors the operations of its C++ Rhs (models/*.h) in the same
// order, so that values agree to rounding. Plus the Van der Pol.

#include <string>
#include <utility>
#include <vector>

#include "nmpc_sim/models/equations_plant.h"

namespace equation_models {

inline nmpc::EquationsSpec VanDerPol(double mu = 1.5) {
  nmpc::EquationsSpec s;
  s.states = {"p", "v"};
  s.controls = {"u"};
  s.params = {{"mu", mu}};
  s.defines = {{"damp", "mu*(1 - p^2)"}};
  s.equations = {{"p", "v"}, {"v", "damp*v - p + u"}};
  return s;
}

inline nmpc::EquationsSpec Pendulum(double m = 1.0, double g = 9.81, double L = 1.0,
                                    double b = 0.0) {
  nmpc::EquationsSpec s;
  s.states = {"theta", "omega"};
  s.controls = {"tau"};
  s.params = {{"m", m}, {"g", g}, {"L", L}, {"b", b}};
  s.defines = {{"mL2", "m * L * L"}};
  s.equations = {{"theta", "omega"},
                 {"omega", "-(g / L) * sin(theta) - (b / mL2) * omega + tau / mL2"}};
  return s;
}

inline nmpc::EquationsSpec PlanarQuadrotor() {
  nmpc::EquationsSpec s;
  s.states = {"x", "y", "theta", "dx", "dy", "dtheta"};
  s.controls = {"u1", "u2"};
  s.params = {{"m", 1.0}, {"I_B", 1.0}, {"r", 0.5}, {"g", 9.81}};
  s.defines = {{"thrust", "u1 + u2"}};
  s.equations = {{"x", "dx"},
                 {"y", "dy"},
                 {"theta", "dtheta"},
                 {"dx", "-thrust * sin(theta) / m"},
                 {"dy", "thrust * cos(theta) / m - g"},
                 {"dtheta", "r * (u1 - u2) / I_B"}};
  return s;
}

inline nmpc::EquationsSpec Acrobot() {
  nmpc::EquationsSpec s;
  s.states = {"q1", "q2", "dq1", "dq2"};
  s.controls = {"tau"};
  s.params = {{"m1", 1.0},  {"m2", 1.0},   {"l1", 1.0},  {"lc1", 0.5},
              {"lc2", 1.0}, {"I1", 0.333}, {"I2", 1.33}, {"g", 9.81}};
  s.defines = {
      {"c2", "cos(q2)"},
      {"s2", "sin(q2)"},
      {"s1", "sin(q1)"},
      {"s12", "sin(q1 + q2)"},
      {"a", "m2 * l1 * lc2"},
      {"m11", "I1 + I2 + m2 * l1 * l1 + 2 * a * c2"},
      {"m12", "I2 + a * c2"},
      {"m22", "I2"},
      {"h1",
       "-m1 * g * lc1 * s1 - m2 * g * (l1 * s1 + lc2 * s12) - "
       "(-2 * a * s2 * dq2 * dq1 - a * s2 * dq2 * dq2)"},
      {"h2", "-m2 * g * lc2 * s12 + tau - a * s2 * dq1 * dq1"},
      {"det", "m11 * m22 - m12 * m12"},
  };
  s.equations = {{"q1", "dq1"},
                 {"q2", "dq2"},
                 {"dq1", "(m22 * h1 - m12 * h2) / det"},
                 {"dq2", "(-m12 * h1 + m11 * h2) / det"}};
  return s;
}

inline nmpc::EquationsSpec Quadcopter() {
  nmpc::EquationsSpec s;
  s.states = {"x", "y", "z", "phi", "theta", "psi", "dx", "dy", "dz", "dphi", "dtheta", "dpsi"};
  s.controls = {"u1", "u2", "u3", "u4"};
  s.params = {{"Ixx", 1.0}, {"Iyy", 1.0},   {"Izz", 2.0}, {"k", 1.0},
              {"b", 0.5},   {"l", 1.0 / 3}, {"m", 2.0},   {"g", 9.81}};
  s.defines = {
      {"cphi", "cos(phi)"},
      {"sphi", "sin(phi)"},
      {"cth", "cos(theta)"},
      {"sth", "sin(theta)"},
      {"cpsi", "cos(psi)"},
      {"spsi", "sin(psi)"},
      {"tth", "sth / cth"},
      {"thrust", "k * (u1 + u2 + u3 + u4)"},
      {"r02", "cpsi * sth * cphi + spsi * sphi"},
      {"r12", "spsi * sth * cphi - cpsi * sphi"},
      {"r22", "cth * cphi"},
      {"nu_p", "dphi - sth * dpsi"},
      {"nu_q", "cphi * dtheta + cth * sphi * dpsi"},
      {"nu_r", "-sphi * dtheta + cth * cphi * dpsi"},
      {"tau_x", "l * k * (u4 - u2)"},
      {"tau_y", "l * k * (u3 - u1)"},
      {"tau_z", "b * (-u1 + u2 - u3 + u4)"},
      {"Inu_x", "Ixx * nu_p"},
      {"Inu_y", "Iyy * nu_q"},
      {"Inu_z", "Izz * nu_r"},
      {"dnu_p", "(tau_x - (nu_q * Inu_z - nu_r * Inu_y)) / Ixx"},
      {"dnu_q", "(tau_y - (nu_r * Inu_x - nu_p * Inu_z)) / Iyy"},
      {"dnu_r", "(tau_z - (nu_p * Inu_y - nu_q * Inu_x)) / Izz"},
      {"wi01", "sphi * tth"},
      {"wi02", "cphi * tth"},
      {"wi21", "sphi / cth"},
      {"wi22", "cphi / cth"},
      {"c2", "cth * cth"},
      {"dwi01", "dphi * cphi * tth + dtheta * sphi / c2"},
      {"dwi02", "-dphi * sphi * tth + dtheta * cphi / c2"},
      {"dwi11", "-dphi * sphi"},
      {"dwi12", "-dphi * cphi"},
      {"dwi21", "dphi * cphi / cth + dtheta * sphi * tth / cth"},
      {"dwi22", "-dphi * sphi / cth + dtheta * cphi * tth / cth"},
  };
  s.equations = {
      {"x", "dx"},
      {"y", "dy"},
      {"z", "dz"},
      {"phi", "dphi"},
      {"theta", "dtheta"},
      {"psi", "dpsi"},
      {"dx", "r02 * thrust / m"},
      {"dy", "r12 * thrust / m"},
      {"dz", "r22 * thrust / m - g"},
      {"dphi", "dwi01 * nu_q + dwi02 * nu_r + dnu_p + wi01 * dnu_q + wi02 * dnu_r"},
      {"dtheta", "dwi11 * nu_q + dwi12 * nu_r + cphi * dnu_q - sphi * dnu_r"},
      {"dpsi", "dwi21 * nu_q + dwi22 * nu_r + wi21 * dnu_q + wi22 * dnu_r"},
  };
  return s;
}

}  // namespace equation_models
