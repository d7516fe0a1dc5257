#pragma once
// A plant that wraps another (simulation/disturbance.h's DisturbedPlant: the
// same model with disturbances added to its right-hand side). What depends
// on the model itself rather than on f (the singular set of
// models/plant_singularity.h, an equations plant's expression names) is
// looked up on the innermost plant.
//
// A wrapper's workspace holds the wrapped plant's (made by it, passed to it)
// and whatever scratch the wrapper needs itself (derive from
// PlantWrapper::Workspace and override DoMakeWorkspace).

#include <memory>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

class PlantWrapper : public Plant {
 public:
  /// The plant this one wraps.
  virtual const Plant& wrapped() const = 0;
  /// The singular set is the wrapped model's.
  double SingularityMargin(const Eigen::VectorXd& x) const override {
    return wrapped().SingularityMargin(x);
  }
  std::string SingularityDescription() const override { return wrapped().SingularityDescription(); }

  /// The wrapper's workspace: the wrapped plant's, and the wrapper's own
  /// scratch in derived types.
  class Workspace : public PlantWorkspace {
   public:
    explicit Workspace(std::unique_ptr<PlantWorkspace> wrapped_workspace)
        : wrapped(std::move(wrapped_workspace)) {}
    std::unique_ptr<PlantWorkspace> wrapped;  ///< for wrapped()'s evaluations
  };

 protected:
  std::unique_ptr<PlantWorkspace> DoMakeWorkspace() const override {
    return std::make_unique<Workspace>(wrapped().MakeWorkspace());
  }
};

/// The innermost plant of a chain of wrappers (`plant` itself if it wraps none).
inline const Plant& UnwrappedPlant(const Plant& plant) {
  const Plant* p = &plant;
  while (const auto* w = dynamic_cast<const PlantWrapper*>(p)) p = &w->wrapped();
  return *p;
}

}  // namespace nmpc
