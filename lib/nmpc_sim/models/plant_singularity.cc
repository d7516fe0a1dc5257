#include "nmpc_sim/models/plant_singularity.h"

#include "nmpc_sim/models/acrobot.h"
#include "nmpc_sim/models/autodiff_plant.h"
#include "nmpc_sim/models/plant_wrapper.h"
#include "nmpc_sim/models/quadcopter.h"

namespace nmpc {
namespace {

template <typename Model>
const AutoDiffPlant<Model>* As(const Plant& plant) {
  return dynamic_cast<const AutoDiffPlant<Model>*>(&UnwrappedPlant(plant));
}

}  // namespace

double SingularityMargin(const Plant& plant, const Eigen::VectorXd& x) {
  if (x.size() != plant.num_states()) return 1.0;
  if (const auto* q = As<QuadcopterModel>(plant))
    return QuadcopterModel::SingularityMargin(q->model_parameters(), x);
  if (const auto* a = As<AcrobotModel>(plant))
    return AcrobotModel::SingularityMargin(a->model_parameters(), x);
  return 1.0;
}

std::string SingularityDescription(const Plant& plant) {
  if (As<QuadcopterModel>(plant)) return QuadcopterModel::SingularityDescription();
  if (As<AcrobotModel>(plant)) return AcrobotModel::SingularityDescription();
  return "";
}

}  // namespace nmpc
