#pragma once
// A constant reference: x_ref(t) = x, u_ref(t) = u (either part optional).

#include <optional>

#include "nmpc_sim/references/reference.h"

namespace nmpc {

class ConstantReference final : public Reference {
 public:
  ConstantReference(int nx, int nu, std::optional<Eigen::VectorXd> state,
                    std::optional<Eigen::VectorXd> control)
      : nx_(nx), nu_(nu), state_(std::move(state)), control_(std::move(control)) {}
  int num_states() const override { return nx_; }
  int num_controls() const override { return nu_; }
  bool has_state() const override { return state_.has_value(); }
  bool has_control() const override { return control_.has_value(); }
  void State(double, Eigen::VectorXd* x) const override {
    *x = state_ ? *state_ : Eigen::VectorXd::Zero(nx_);
  }
  void Control(double, Eigen::VectorXd* u) const override {
    *u = control_ ? *control_ : Eigen::VectorXd::Zero(nu_);
  }

 private:
  int nx_, nu_;
  std::optional<Eigen::VectorXd> state_;
  std::optional<Eigen::VectorXd> control_;
};

}  // namespace nmpc
