#pragma once
// SamplePredictor: the controller's model advanced over one sample with the
// control held, and the exact Jacobian of that map.
//
//   x_next = Phi_h(x, u, t),   A = dPhi_h/dx (nx x nx),   B = dPhi_h/du,
//
// where Phi_h is nh classic RK4 substeps of size h / nh of xdot = f(x, u, t)
// with u constant (ocp/rk4_step.h: the same discretisation the NMPC's
// transcriptions use, with its exact forward-propagated Jacobian). The plant
// sees the control through a zero-order hold, so this is the model's
// prediction of exactly what happens over the sample, up to the RK4 error
// O(h^5 / nh^4) per sample.
//
// The sample length h is normally the controller's period dt; a shorter last
// interval (t_end not on the grid) gets an Rk4Step of its own. Lengths within
// 1e-9 dt of dt (round-off of decimal grid differences) use dt. The
// predictor owns the model's evaluation workspace its steps use.

#include <memory>

#include <Eigen/Core>

#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/ocp/rk4_step.h"

namespace nmpc {

class SamplePredictor {
 public:
  /// `model` must outlive the predictor. dt > 0, num_substeps >= 1.
  SamplePredictor(const Plant& model, double dt, int num_substeps);

  const Plant& model() const { return model_; }
  double dt() const { return dt_; }
  int num_substeps() const { return nh_; }

  /// x_next = Phi_h(x, u, t).
  void Predict(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t, double h,
               Eigen::VectorXd* x_next);
  /// x_next and A = dPhi_h/dx at (x, u, t).
  void Linearize(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t, double h,
                 Eigen::VectorXd* x_next, Eigen::MatrixXd* A);

 private:
  Rk4Step& StepFor(double h);

  const Plant& model_;
  double dt_;
  int nh_;
  std::unique_ptr<PlantWorkspace> workspace_;  ///< the model's, for both steps
  Rk4Step nominal_;
  std::unique_ptr<Rk4Step> other_;  ///< the last odd-length interval's step
  Eigen::MatrixXd B_;
};

}  // namespace nmpc
