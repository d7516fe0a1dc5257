#pragma once
// A reference: desired state and/or control as functions of time.
//
// References are read-only and pure in t; controllers sample them (NMPC at
// t + k dt over its horizon) and the result writers record ref_<state>.

#include <Eigen/Core>

namespace nmpc {

class Reference {
 public:
  virtual ~Reference() = default;
  virtual int num_states() const = 0;
  virtual int num_controls() const = 0;
  /// Whether State / Control are meaningful (a reference may give only one).
  virtual bool has_state() const = 0;
  virtual bool has_control() const = 0;
  virtual void State(double t, Eigen::VectorXd* x) const = 0;
  virtual void Control(double t, Eigen::VectorXd* u) const = 0;
};

/// Rows of a reference at t0 + k dt, k = 0..K (K + 1 rows).
void SampleStates(const Reference& ref, double t0, double dt, int K, Eigen::MatrixXd* rows);
void SampleControls(const Reference& ref, double t0, double dt, int K, Eigen::MatrixXd* rows);

}  // namespace nmpc
