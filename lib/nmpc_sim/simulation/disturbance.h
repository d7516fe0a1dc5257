#pragma once
// Disturbances acting on the simulated plant (the scenario's `disturbances`
// list), and DisturbedPlant, the plant with them added to its right-hand
// side:
//
//   xdot = f(x, u + d_u(t), t) + d_x(t),
//
// d_x(t) the sum of the disturbances declared on each state, d_u(t) of those
// on each control. A disturbance on a state is in that state's units per
// second: on a velocity state [m/s] it is an acceleration [m/s^2], i.e. a
// force divided by the vehicle's mass (a 1 N gust on the 2 kg quadcopter is
// 0.5 m/s^2 on vx); on an angle [rad] it is an angular rate [rad/s]. A
// disturbance on a control is in the control's units and adds to the control
// the plant receives (after the controller's own clipping). The controller's
// model never sees them: only the simulator integrates DisturbedPlant.
//
// Each disturbance is a deterministic function of t, so the adaptive
// integrator sees a smooth right-hand side between breaks:
//   constant   d(t) = value
//   step       d(t) = value for t >= at, 0 before (a break of the plant: the
//              simulator lands a step on `at` and restarts there,
//              simulator.h, so the jump is exact)
//   sinusoid   d(t) = amplitude sin(2 pi frequency t + phase)
//   random     band-limited, zero-mean, standard deviation std: a sum of
//              M = 64 sinusoids,
//                d(t) = std sqrt(2/M) sum_k sin(2 pi f_k t + phi_k),
//              f_k = bandwidth (k + a_k) / M (k = 0..M-1, one frequency in
//              each of M equal bands of (0, bandwidth]), a_k and phi_k / 2pi
//              uniform on [0, 1), drawn from RandomStream(seed,
//              "disturbances[i]") (simulation/random_stream.h), i the
//              disturbance's place in the list. The spectrum is flat up to
//              `bandwidth` [Hz] and empty above it; the time-average of d^2
//              over a long window tends to std^2. Same seed, same signal.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/models/plant_wrapper.h"

namespace nmpc {

class RandomStream;

struct Disturbance {
  enum class Target { kState, kControl };
  enum class Kind { kConstant, kStep, kSinusoid, kRandom };
  Target target = Target::kState;
  int index = 0;  ///< of the state or control
  Kind kind = Kind::kConstant;
  double value = 0.0;      ///< constant, step
  double at = 0.0;         ///< step: s
  double amplitude = 0.0;  ///< sinusoid
  double frequency = 0.0;  ///< sinusoid: Hz
  double phase = 0.0;      ///< sinusoid: rad
  double std = 0.0;        ///< random
  double bandwidth = 0.0;  ///< random: Hz
  /// random: the drawn components (MakeRandomComponents).
  std::vector<double> frequencies, phases;

  /// Draws the random disturbance's components from `stream`.
  void MakeRandomComponents(RandomStream* stream);
  /// d(t).
  double Value(double t) const;
};

/// Sets d->target and d->index from `on`: a state name, else a control name,
/// else a state's index written as digits ("3"). False if it is none of these.
bool FindDisturbanceTarget(const std::string& on, const std::vector<std::string>& states,
                           const std::vector<std::string>& controls, Disturbance* d);

/// The number of sinusoids of a random disturbance.
inline constexpr int kRandomDisturbanceComponents = 64;

/// A plant with disturbances added (see the top of this file). `plant` is
/// kept alive by the wrapper; the names, units, sizes and parameters are its.
class DisturbedPlant : public PlantWrapper {
 public:
  DisturbedPlant(std::shared_ptr<const Plant> plant, std::vector<Disturbance> disturbances);

  const Plant& wrapped() const override { return *plant_; }
  const std::vector<Disturbance>& disturbances() const { return disturbances_; }
  /// d_x(t) (num_states) and d_u(t) (num_controls).
  void Offsets(double t, Eigen::VectorXd* dx, Eigen::VectorXd* du) const;
  /// The step times, increasing, without repeats: where f jumps.
  std::vector<double> BreakTimes() const;

  const std::string& type_name() const override { return plant_->type_name(); }
  int num_states() const override { return plant_->num_states(); }
  int num_controls() const override { return plant_->num_controls(); }
  const std::vector<std::string>& state_names() const override { return plant_->state_names(); }
  const std::vector<std::string>& control_names() const override { return plant_->control_names(); }
  const std::vector<std::string>& state_units() const override { return plant_->state_units(); }
  const std::vector<std::string>& control_units() const override { return plant_->control_units(); }
  std::vector<ParameterInfo> parameters() const override { return plant_->parameters(); }

 protected:
  /// The wrapped plant's workspace, and the offsets d_x, d_u and the
  /// disturbed control (so that an evaluation does not allocate).
  std::unique_ptr<PlantWorkspace> DoMakeWorkspace() const override;
  void DoDynamics(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                  Eigen::VectorXd* xdot) const override;
  void DoLinearize(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                   Eigen::VectorXd* f, Eigen::MatrixXd* fx, Eigen::MatrixXd* fu) const override;
  void DoWeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                         double t, const Eigen::VectorXd& mu, Eigen::VectorXd* f,
                         Eigen::MatrixXd* jacobian, Eigen::MatrixXd* hessian) const override;

 private:
  struct Workspace;
  std::shared_ptr<const Plant> plant_;
  std::vector<Disturbance> disturbances_;
  bool has_control_disturbance_ = false;
};

}  // namespace nmpc
