// The short forms of a scenario's vectors and matrices (scenario.h) expanded
// to full size: a scalar broadcast or s I, a list by position or diag(d).
#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

Eigen::VectorXd VectorSpec::Resolve(int n, double default_value) const {
  if (!is_set) return Eigen::VectorXd::Constant(n, default_value);
  if (values.size() == 1) return Eigen::VectorXd::Constant(n, values(0));
  return values;
}

Eigen::MatrixXd MatrixSpec::Resolve(int n) const {
  switch (form) {
    case Form::kScalar:
      return values.size() ? Eigen::MatrixXd(values(0, 0) * Eigen::MatrixXd::Identity(n, n))
                           : Eigen::MatrixXd::Zero(n, n);
    case Form::kDiagonal:
      return Eigen::MatrixXd(values.col(0).asDiagonal());
    case Form::kFull:
      return values;
  }
  return values;
}

}  // namespace nmpc
