#include "nmpc_sim/references/reference.h"

namespace nmpc {

void SampleStates(const Reference& ref, double t0, double dt, int K, Eigen::MatrixXd* rows) {
  rows->resize(K + 1, ref.num_states());
  Eigen::VectorXd x(ref.num_states());
  for (int k = 0; k <= K; ++k) {
    ref.State(t0 + k * dt, &x);
    rows->row(k) = x.transpose();
  }
}

void SampleControls(const Reference& ref, double t0, double dt, int K, Eigen::MatrixXd* rows) {
  rows->resize(K + 1, ref.num_controls());
  Eigen::VectorXd u(ref.num_controls());
  for (int k = 0; k <= K; ++k) {
    ref.Control(t0 + k * dt, &u);
    rows->row(k) = u.transpose();
  }
}

}  // namespace nmpc
