#pragma once
// ExtendedKalmanFilter: the state estimate a sampled controller uses when it
// does not see the whole state exactly.
//
// Model (discrete time, one step per controller sample t_k -> t_k+1 with the
// applied control u_k held, as the plant receives it):
//
//   x_k+1 = Phi(x_k, u_k, t_k) + w_k,   w_k ~ N(0, Q)
//   y_k   = H x_k + v_k,                v_k ~ N(0, R)
//
// Phi is the controller's model advanced over the sample by RK4
// (sample_predictor.h), A_k = dPhi/dx its exact Jacobian (no finite
// differences); H the rows of the identity for the measured states, in the
// order they are measured; Q = diag(process_std^2), R = diag(noise_std^2).
//
// Predict (t_k -> t_k+1, control u_k):
//   x- = Phi(x, u_k, t_k),   P- = A_k P A_k' + Q
// Update (measurement y of the measured states):
//   nu = y - H x-,  S = H P- H' + R,  K = P- H' S^-1,
//   x = x- + K nu,  P = (I - K H) P- (I - K H)' + K R K'   (Joseph form:
//   symmetric and positive semidefinite whatever the rounding of K).
//
// S is factorised by Cholesky; a singular S (no noise on a state the filter
// is certain about) is a fault, thrown. The scenario validator refuses the
// settings that can produce one: every measured state needs noise_std > 0,
// or P0 and Q positive on it.
//
// With every state measured and R = 0, S = P- and K = I up to rounding, so
// the update returns the measurement itself: x = y (what the exactness test
// checks, to 1e-9).

#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/estimation/sample_predictor.h"

namespace nmpc {

struct EkfOptions {
  std::vector<int> measured;    ///< indices of the measured states, in measurement order
  Eigen::VectorXd process_std;  ///< per state, Q = diag(process_std^2)
  Eigen::VectorXd noise_std;    ///< per measured state, R = diag(noise_std^2)
};

class ExtendedKalmanFilter {
 public:
  /// `predictor` (the controller's model over one sample) must outlive the
  /// filter. Throws std::invalid_argument on inconsistent sizes.
  ExtendedKalmanFilter(SamplePredictor* predictor, EkfOptions options);

  /// Starts from the estimate x0 with covariance P0 (nx x nx, symmetric PSD).
  void Reset(const Eigen::VectorXd& x0, const Eigen::MatrixXd& P0);

  /// Advances the estimate over [t, t + h] with the held control u.
  void Predict(const Eigen::VectorXd& u, double t, double h);

  /// Corrects the estimate with y (one value per measured state). Throws
  /// std::runtime_error when S is not positive definite.
  void Update(const Eigen::VectorXd& y);

  const Eigen::VectorXd& state() const { return x_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  const EkfOptions& options() const { return options_; }

 private:
  SamplePredictor* predictor_;
  EkfOptions options_;
  Eigen::VectorXd x_, x_next_;
  Eigen::MatrixXd P_, A_, Q_, R_;
};

}  // namespace nmpc
