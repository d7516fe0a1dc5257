#pragma once
// u(t) = u_const: the simplest controller (free swing, hover thrust, ...).

#include <string>

#include "nmpc_sim/controllers/controller.h"

namespace nmpc {

class ConstantController final : public Controller {
 public:
  /// controller.type of a scenario (runner/controllers/constant_entry.cc).
  static constexpr const char kTypeName[] = "constant";
  explicit ConstantController(Eigen::VectorXd u) : u_(std::move(u)) {}
  const std::string& type_name() const override {
    static const std::string name = kTypeName;
    return name;
  }
  int num_controls() const override { return static_cast<int>(u_.size()); }
  double sample_period() const override { return 0.0; }
  void Compute(double, const Eigen::VectorXd&, Eigen::VectorXd* u) override { *u = u_; }

 private:
  Eigen::VectorXd u_;
};

}  // namespace nmpc
