#pragma once
// Differential flatness of the quadcopter (Faessler, Franchi, Scaramuzza,
// "Differential flatness of quadrotor dynamics subject to rotor drag",
// IEEE RA-L 2017, without drag): flat outputs [x, y, z, psi] and their
// derivatives up to order 4 give the 12 states and the 4 squared rotor speeds.
//
//   alpha = xi'' + g e3,  x_C = [c psi, s psi, 0],  y_C = [-s psi, c psi, 0]
//   x_B = (y_C x alpha)/|.|,  y_B = (alpha x x_B)/|.|,  z_B = x_B x y_B
//   c = z_B . alpha;  q = x_B . j / c,  p = -y_B . j / c,  r = (...)   (spec 1.6)
//   eta' = W^-1 [p, q, r];  tau = I nu' + nu x I nu;  u = S^-1 [m c, tau]
//
// Singular when the collective thrust c -> 0 or y_C is parallel to alpha;
// FlatnessMap throws std::domain_error there.

#include <Eigen/Core>

#include <string>

#include "nmpc_sim/models/quadcopter.h"
#include "nmpc_sim/references/flat_output_trajectory.h"

namespace nmpc {

/// The 12 states (first) and 4 controls (last) of the flat map.
/// The plant type the flatness reference is for (the built-in quadcopter).
inline const char* FlatnessPlantType() { return QuadcopterModel::TypeName(); }
inline bool FlatnessReferenceSupports(const std::string& plant_type) {
  return plant_type == FlatnessPlantType();
}

Eigen::Matrix<double, 16, 1> QuadcopterFlatnessMap(const FlatOutputs& sigma,
                                                   const QuadcopterParameters& p);

}  // namespace nmpc
