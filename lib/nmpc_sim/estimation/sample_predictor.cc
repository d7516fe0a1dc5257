#include "nmpc_sim/estimation/sample_predictor.h"

#include <cmath>
#include <stdexcept>

namespace nmpc {

SamplePredictor::SamplePredictor(const Plant& model, double dt, int num_substeps)
    : model_(model),
      dt_(dt),
      nh_(num_substeps),
      workspace_(model.MakeWorkspace()),
      nominal_(model, dt, num_substeps) {
  if (!(dt > 0) || !std::isfinite(dt))
    throw std::invalid_argument("SamplePredictor: dt must be > 0");
  if (num_substeps < 1) throw std::invalid_argument("SamplePredictor: num_substeps must be >= 1");
}

Rk4Step& SamplePredictor::StepFor(double h) {
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument("SamplePredictor: the interval must be > 0");
  if (std::abs(h - dt_) <= 1e-9 * dt_) return nominal_;
  if (!other_ || std::abs(other_->dt() - h) > 1e-9 * dt_)
    other_ = std::make_unique<Rk4Step>(model_, h, nh_);
  return *other_;
}

void SamplePredictor::Predict(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                              double h, Eigen::VectorXd* x_next) {
  StepFor(h).Evaluate(*workspace_, x, u, t, x_next);
}

void SamplePredictor::Linearize(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                                double h, Eigen::VectorXd* x_next, Eigen::MatrixXd* A) {
  StepFor(h).Linearize(*workspace_, x, u, t, x_next, A, &B_);
}

}  // namespace nmpc
