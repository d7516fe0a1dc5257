#include "nmpc_sim/estimation/ekf.h"

#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Cholesky>

namespace nmpc {

ExtendedKalmanFilter::ExtendedKalmanFilter(SamplePredictor* predictor, EkfOptions options)
    : predictor_(predictor), options_(std::move(options)) {
  if (!predictor_) throw std::invalid_argument("ExtendedKalmanFilter: no predictor");
  const int nx = predictor_->model().num_states();
  const int m = static_cast<int>(options_.measured.size());
  if (options_.process_std.size() != nx)
    throw std::invalid_argument("ExtendedKalmanFilter: process_std needs one value per state");
  if (options_.noise_std.size() != m)
    throw std::invalid_argument(
        "ExtendedKalmanFilter: noise_std needs one value per measured state");
  for (int i : options_.measured)
    if (i < 0 || i >= nx)
      throw std::invalid_argument("ExtendedKalmanFilter: measured state out of range");
  Q_ = options_.process_std.array().square().matrix().asDiagonal();
  R_ = options_.noise_std.array().square().matrix().asDiagonal();
  x_.setZero(nx);
  P_.setZero(nx, nx);
}

void ExtendedKalmanFilter::Reset(const Eigen::VectorXd& x0, const Eigen::MatrixXd& P0) {
  const int nx = predictor_->model().num_states();
  if (x0.size() != nx || P0.rows() != nx || P0.cols() != nx)
    throw std::invalid_argument("ExtendedKalmanFilter::Reset: wrong sizes");
  x_ = x0;
  P_ = P0;
}

void ExtendedKalmanFilter::Predict(const Eigen::VectorXd& u, double t, double h) {
  predictor_->Linearize(x_, u, t, h, &x_next_, &A_);
  x_ = x_next_;
  P_ = A_ * P_ * A_.transpose() + Q_;
  P_ = 0.5 * (P_ + P_.transpose());  // exactly symmetric
}

void ExtendedKalmanFilter::Update(const Eigen::VectorXd& y) {
  const int nx = static_cast<int>(x_.size());
  const int m = static_cast<int>(options_.measured.size());
  if (y.size() != m) throw std::invalid_argument("ExtendedKalmanFilter::Update: wrong size of y");
  if (m == 0) return;
  Eigen::VectorXd innovation(m);
  Eigen::MatrixXd PHt(nx, m), S(m, m);  // P H', H P H'
  for (int j = 0; j < m; ++j) {
    const int c = options_.measured[j];
    innovation(j) = y(j) - x_(c);
    PHt.col(j) = P_.col(c);
  }
  for (int i = 0; i < m; ++i) S.row(i) = PHt.row(options_.measured[i]);
  S += R_;
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success || !(llt.matrixLLT().diagonal().array() > 0).all())
    throw std::runtime_error(
        "EKF: the innovation covariance H P H' + R is not positive definite (a measured state "
        "with no measurement noise and no uncertainty left)");
  // K = P H' S^-1  <=>  S K' = H P  (S symmetric).
  const Eigen::MatrixXd K = llt.solve(PHt.transpose()).transpose();
  x_ += K * innovation;
  Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(nx, nx);
  for (int j = 0; j < m; ++j) IKH.col(options_.measured[j]) -= K.col(j);
  P_ = IKH * P_ * IKH.transpose() + K * R_ * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

}  // namespace nmpc
