#pragma once
// Which variables of v = [x; u] enter a plant's f at all (per output: the
// sparsity of the Jacobian [fx fu]) and which enter it nonlinearly.
//
// Only those rows and columns of Plant::WeightedHessian (the Hessian of
// mu' f over v) can be nonzero, for every mu and every point; the other
// variables enter f affinely. Transcriptions use this to skip structural
// zeros in their chain-rule products. AutoDiffPlant determines the set
// exactly from the model's Rhs (ad::SparsityScalar); for any other Plant
// every variable is reported.

#include <numeric>
#include <vector>

#include "nmpc_sim/models/plant.h"

namespace nmpc {

/// Implemented by plants that know their Hessian structure.
class PlantHessianStructure {
 public:
  virtual ~PlantHessianStructure() = default;
  /// Sorted indices into v = [x; u] of the variables f is nonlinear in.
  virtual const std::vector<int>& nonlinear_variables() const = 0;
  /// For each output f_i, the sorted indices into v that f_i depends on
  /// (the structurally nonzero entries of row i of [fx fu]).
  virtual const std::vector<std::vector<int>>& jacobian_structure() const = 0;
  /// Plant::WeightedHessianOnly restricted to the nonlinear variables S (its
  /// only nonzero rows and columns), at several points sharing the control
  /// u (the stages of one RK4 interval): column l of X and Mu and time t[l]
  /// give block l of `hessians`, the m x m matrix over S in the order of
  /// nonlinear_variables() (m = |S|; columns l m .. (l+1) m - 1 of an
  /// m x count m matrix, count = X.cols()). `ws` is the plant's own
  /// (Plant::MakeWorkspace; checked).
  virtual void NonlinearWeightedHessians(PlantWorkspace& ws, const Eigen::MatrixXd& X,
                                         const Eigen::VectorXd& u, const double* t,
                                         const Eigen::MatrixXd& Mu,
                                         Eigen::MatrixXd* hessians) const = 0;
};

/// The plant's Jacobian structure (every row dense if it does not say).
inline std::vector<std::vector<int>> JacobianStructure(const Plant& plant) {
  if (const auto* s = dynamic_cast<const PlantHessianStructure*>(&plant))
    return s->jacobian_structure();
  std::vector<int> all(plant.num_variables());
  std::iota(all.begin(), all.end(), 0);
  return std::vector<std::vector<int>>(plant.num_states(), all);
}

/// The plant's nonlinear variables (all of 0..nx+nu-1 if it does not say).
inline std::vector<int> NonlinearVariables(const Plant& plant) {
  if (const auto* s = dynamic_cast<const PlantHessianStructure*>(&plant))
    return s->nonlinear_variables();
  std::vector<int> all(plant.num_variables());
  std::iota(all.begin(), all.end(), 0);
  return all;
}

}  // namespace nmpc
