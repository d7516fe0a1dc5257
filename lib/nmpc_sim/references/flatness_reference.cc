#include "nmpc_sim/references/flatness_reference.h"

#include "nmpc_sim/references/quadcopter_flatness.h"

namespace nmpc {

void FlatnessReference::State(double t, Eigen::VectorXd* x) const {
  *x = QuadcopterFlatnessMap(trajectory_->Evaluate(t), parameters_).head<12>();
}

void FlatnessReference::Control(double t, Eigen::VectorXd* u) const {
  *u = QuadcopterFlatnessMap(trajectory_->Evaluate(t), parameters_).tail<4>();
}

}  // namespace nmpc
