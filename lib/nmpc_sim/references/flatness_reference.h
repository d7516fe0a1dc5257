#pragma once
// The quadcopter flatness reference: x_ref(t), u_ref(t) from a flat-output
// trajectory through QuadcopterFlatnessMap, evaluated directly at t (the
// notebooks interpolate a 10000-point table instead; the difference is below
// 1e-7, spec section 6).

#include <memory>

#include "nmpc_sim/models/quadcopter.h"
#include "nmpc_sim/references/flat_output_trajectory.h"
#include "nmpc_sim/references/reference.h"

namespace nmpc {

class FlatnessReference final : public Reference {
 public:
  FlatnessReference(std::unique_ptr<FlatOutputTrajectory> trajectory,
                    const QuadcopterParameters& parameters)
      : trajectory_(std::move(trajectory)), parameters_(parameters) {}
  int num_states() const override { return 12; }
  int num_controls() const override { return 4; }
  bool has_state() const override { return true; }
  bool has_control() const override { return true; }
  void State(double t, Eigen::VectorXd* x) const override;
  void Control(double t, Eigen::VectorXd* u) const override;

 private:
  std::unique_ptr<FlatOutputTrajectory> trajectory_;
  QuadcopterParameters parameters_;
};

}  // namespace nmpc
