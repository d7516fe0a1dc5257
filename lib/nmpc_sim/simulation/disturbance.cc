#include "nmpc_sim/simulation/disturbance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "nmpc_sim/simulation/random_stream.h"

namespace nmpc {
namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
}  // namespace

bool FindDisturbanceTarget(const std::string& on, const std::vector<std::string>& states,
                           const std::vector<std::string>& controls, Disturbance* d) {
  for (size_t i = 0; i < states.size(); ++i)
    if (states[i] == on) {
      d->target = Disturbance::Target::kState;
      d->index = static_cast<int>(i);
      return true;
    }
  for (size_t j = 0; j < controls.size(); ++j)
    if (controls[j] == on) {
      d->target = Disturbance::Target::kControl;
      d->index = static_cast<int>(j);
      return true;
    }
  if (on.empty() || on.size() > 9 ||
      !std::all_of(on.begin(), on.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  const long index = std::stol(on);
  if (index >= static_cast<long>(states.size())) return false;
  d->target = Disturbance::Target::kState;
  d->index = static_cast<int>(index);
  return true;
}

void Disturbance::MakeRandomComponents(RandomStream* stream) {
  const int M = kRandomDisturbanceComponents;
  frequencies.resize(M);
  phases.resize(M);
  for (int k = 0; k < M; ++k) {
    frequencies[k] = bandwidth * (k + stream->Uniform()) / M;
    phases[k] = kTwoPi * stream->Uniform();
  }
}

double Disturbance::Value(double t) const {
  switch (kind) {
    case Kind::kConstant:
      return value;
    case Kind::kStep:
      return t >= at ? value : 0.0;
    case Kind::kSinusoid:
      return amplitude * std::sin(kTwoPi * frequency * t + phase);
    case Kind::kRandom: {
      double sum = 0.0;
      for (size_t k = 0; k < frequencies.size(); ++k)
        sum += std::sin(kTwoPi * frequencies[k] * t + phases[k]);
      return frequencies.empty() ? 0.0 : std * std::sqrt(2.0 / frequencies.size()) * sum;
    }
  }
  return 0.0;
}

DisturbedPlant::DisturbedPlant(std::shared_ptr<const Plant> plant,
                               std::vector<Disturbance> disturbances)
    : plant_(std::move(plant)), disturbances_(std::move(disturbances)) {
  if (!plant_) throw std::invalid_argument("DisturbedPlant: no plant");
  for (const Disturbance& d : disturbances_) {
    const int n =
        d.target == Disturbance::Target::kState ? plant_->num_states() : plant_->num_controls();
    if (d.index < 0 || d.index >= n)
      throw std::invalid_argument("DisturbedPlant: a disturbance's index is out of range");
    if (d.kind == Disturbance::Kind::kRandom && d.frequencies.empty())
      throw std::invalid_argument("DisturbedPlant: a random disturbance without components");
    if (d.target == Disturbance::Target::kControl) has_control_disturbance_ = true;
  }
}

void DisturbedPlant::Offsets(double t, Eigen::VectorXd* dx, Eigen::VectorXd* du) const {
  dx->setZero(plant_->num_states());
  du->setZero(plant_->num_controls());
  for (const Disturbance& d : disturbances_)
    (d.target == Disturbance::Target::kState ? *dx : *du)(d.index) += d.Value(t);
}

std::vector<double> DisturbedPlant::BreakTimes() const {
  std::vector<double> times;
  for (const Disturbance& d : disturbances_)
    if (d.kind == Disturbance::Kind::kStep) times.push_back(d.at);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

struct DisturbedPlant::Workspace final : PlantWrapper::Workspace {
  using PlantWrapper::Workspace::Workspace;
  Eigen::VectorXd dx, du, u;  // d_x(t), d_u(t), u + d_u(t)
};

std::unique_ptr<PlantWorkspace> DisturbedPlant::DoMakeWorkspace() const {
  auto ws = std::make_unique<Workspace>(plant_->MakeWorkspace());
  ws->dx.setZero(plant_->num_states());
  ws->du.setZero(plant_->num_controls());
  ws->u.setZero(plant_->num_controls());
  return ws;
}

void DisturbedPlant::DoDynamics(PlantWorkspace& ws, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& u, double t, Eigen::VectorXd* xdot) const {
  Workspace& w = static_cast<Workspace&>(ws);
  Offsets(t, &w.dx, &w.du);
  if (has_control_disturbance_) {
    w.u = u + w.du;
    plant_->Dynamics(*w.wrapped, x, w.u, t, xdot);
  } else {
    plant_->Dynamics(*w.wrapped, x, u, t, xdot);
  }
  *xdot += w.dx;
}

void DisturbedPlant::DoLinearize(PlantWorkspace& ws, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& u, double t, Eigen::VectorXd* f,
                                 Eigen::MatrixXd* fx, Eigen::MatrixXd* fu) const {
  Workspace& w = static_cast<Workspace&>(ws);
  Offsets(t, &w.dx, &w.du);
  w.u = u + w.du;
  plant_->Linearize(*w.wrapped, x, w.u, t, f, fx, fu);
  *f += w.dx;
}

void DisturbedPlant::DoWeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x,
                                       const Eigen::VectorXd& u, double t,
                                       const Eigen::VectorXd& mu, Eigen::VectorXd* f,
                                       Eigen::MatrixXd* jacobian, Eigen::MatrixXd* hessian) const {
  Workspace& w = static_cast<Workspace&>(ws);
  Offsets(t, &w.dx, &w.du);
  w.u = u + w.du;
  plant_->WeightedHessian(*w.wrapped, x, w.u, t, mu, f, jacobian, hessian);
  *f += w.dx;
}

}  // namespace nmpc
