#pragma once
// A dummy plant for the registry tests: a forced Duffing oscillator,
//   p' = v,  v' = -(k p + beta p^3 + c v) / m + f / m,
// state [p v], control [f]. It exists only to show that a new plant is one
// file plus one RegisterPlant line (test_registry_dummies.cc).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"

namespace dummies {

struct DuffingParameters {
  double m = 1.5;     ///< kg
  double k = 2.0;     ///< N/m
  double beta = 0.7;  ///< N/m^3
  double c = 0.2;     ///< N s/m
};

struct DuffingModel {
  static constexpr int kNumStates = 2;
  static constexpr int kNumControls = 1;
  static constexpr bool kTimeInvariant = true;
  using Parameters = DuffingParameters;
  static const char* TypeName() { return "dummy_duffing"; }
  static std::vector<std::string> StateNames() { return {"p", "v"}; }
  static std::vector<std::string> ControlNames() { return {"f"}; }
  static std::vector<std::string> StateUnits() { return {"m", "m/s"}; }
  static std::vector<std::string> ControlUnits() { return {"N"}; }
  static std::vector<nmpc::ParameterInfo> Describe(const Parameters& p) {
    return {nmpc::PositiveRange({"m", p.m, "kg", "mass"}),
            nmpc::NonNegativeRange({"k", p.k, "N/m", "linear stiffness"}),
            nmpc::NonNegativeRange({"beta", p.beta, "N/m^3", "cubic stiffness"}),
            nmpc::NonNegativeRange({"c", p.c, "N s/m", "viscous damping"})};
  }
  static bool Assign(const std::string& name, double v, Parameters* p) {
    if (name == "m") p->m = v;
    else if (name == "k") p->k = v;
    else if (name == "beta") p->beta = v;
    else if (name == "c") p->c = v;
    else return false;
    return true;
  }
  template <typename T>
  static void Rhs(const Parameters& p, const Eigen::Matrix<T, 2, 1>& s,
                  const Eigen::Matrix<T, 1, 1>& u, double /*t*/, Eigen::Matrix<T, 2, 1>* xdot) {
    (*xdot)(0) = s(1);
    (*xdot)(1) = (u(0) - p.k * s(0) - p.beta * s(0) * s(0) * s(0) - p.c * s(1)) / p.m;
  }
};

}  // namespace dummies
