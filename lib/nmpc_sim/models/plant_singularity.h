#pragma once
// Where a plant's model is singular -- its equations, not the physics: the
// quadcopter's Euler-angle rates at pitch theta = +-pi/2 (W^-1 has 1/cos
// theta), the acrobot's mass matrix M(q) for parameters that make it
// singular. The simulator treats reaching (or crossing) such a configuration
// as a fault that ends the run (simulation/simulator.h).

#include <string>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

/// A smooth function of the state that vanishes on the plant's singular set
/// and is of order 1 away from it (quadcopter: cos theta; acrobot: det M
/// over the square of M's largest entry); 1 for a plant without one. The
/// simulator stops when it falls below 1e-9 in magnitude, is not a number,
/// or changes sign over a step.
double SingularityMargin(const Plant& plant, const Eigen::VectorXd& x);

/// What SingularityMargin measures, for messages ("" without one).
std::string SingularityDescription(const Plant& plant);

}  // namespace nmpc
