#include "nmpc_sim/models/plant_singularity.h"

namespace nmpc {

double SingularityMargin(const Plant& plant, const Eigen::VectorXd& x) {
  if (x.size() != plant.num_states()) return 1.0;
  return plant.SingularityMargin(x);
}

std::string SingularityDescription(const Plant& plant) { return plant.SingularityDescription(); }

}  // namespace nmpc
