#pragma once
// SampledLoop: a sampled controller as it runs on hardware — it sees a
// measurement, not the state; it may use a state estimate; its control may
// arrive one sample late; its actuators may move at a bounded rate.
//
// SampledLoop wraps the controller (a decorator: the simulator drives it
// like any sampled controller and sees only the applied control). At every
// sample t_k (k = 0 .. K, t_K = t_end; the simulator's sample times):
//
//  1. Measurement (when k is a multiple of measurement_every, k = 0 always):
//       y_k = x(t_k)[measured] + v_k,   v_k,i ~ N(0, noise_std_i^2),
//     drawn from RandomStream(seed, "measurement"), one normal per measured
//     state in order (also for a zero std, so that the stream's position
//     never depends on the std values).
//  2. Estimate x^_k, what the controller is given:
//       EKF (estimation/ekf.h): the prediction made at the end of sample
//       k-1 (model over [t_k-1, t_k] with the applied control u_k-1), then
//       the update with y_k when there is one; at k = 0 the update of the
//       initial estimate (x0_estimate, P0).
//       No estimator: every state is measured; x^_k = y_k, or between
//       measurements (a slower rate) the latest measurement, held (and a
//       delay's prediction then starts from that held measurement).
//  3. Command c_k:
//       delay 0: c_k = controller(t_k, x^_k);
//       delay 1: c_k = the command computed at sample k-1 from the
//       predicted state x^_k|k-1 = Phi(x^_k-1, u_k-1) (the model over one
//       sample with the control applied meanwhile): controller(t_k,
//       x^_k|k-1), so the prediction starts where the plant will be when
//       the command takes effect. The first command (k = 0) has no earlier
//       sample: it is computed at t0 from x^_0 and applied at once.
//  4. Applied control (actuator rate limit, per control, units/s):
//       u_k = clip(c_k, u_k-1 - r (t_k - t_k-1), u_k-1 + r (t_k - t_k-1)),
//     unlimited at k = 0; a sample is "rate limited" when any component was
//     clipped by more than 1e-12 (1 + |c|).
//  5. delay 1, k < K: the predicted state x^_k+1|k = Phi(x^_k, u_k, t_k)
//     and the command controller(t_k+1, x^_k+1|k) for the next sample (the
//     EKF's own prediction is this same Phi; a delay without an EKF uses a
//     SamplePredictor of its own). At k = K nothing more is computed: no
//     command could take effect.
//
// The plant receives u_k over [t_k, t_k+1) (zero-order hold). Every sample
// is recorded (SampledLoopRecord) for trajectory.csv's meas_/est_ columns
// and the summary. Reset() restarts the noise stream, the filter and the
// wrapped controller, so a second run is identical to the first.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/estimation/ekf.h"
#include "nmpc_sim/estimation/sample_predictor.h"
#include "nmpc_sim/simulation/random_stream.h"

namespace nmpc {

struct SampledLoopOptions {
  /// The simulator's sample times come from RowTimes(t0, t_end, dt,
  /// output_dt): the same arguments here give the same times.
  double t0 = 0.0, t_end = 1.0, output_dt = 0.0;
  std::vector<int> measured;    ///< indices of the measured states, in order (all: 0..nx-1)
  Eigen::VectorXd noise_std;    ///< per measured state (size of measured)
  int measurement_every = 1;    ///< samples per measurement (>= 1)
  std::uint64_t seed = 0;       ///< simulation.seed
  bool ekf = false;             ///< estimate with the EKF
  Eigen::VectorXd process_std;  ///< EKF: per state
  Eigen::VectorXd x0_estimate;  ///< EKF: initial estimate (per state)
  Eigen::VectorXd P0_std;       ///< EKF: P0 = diag(P0_std^2)
  int delay = 0;                ///< 0 | 1 sample
  Eigen::VectorXd u_rate_max;   ///< per control, units/s (+inf: none); empty: none
  int rk4_steps = 10;           ///< substeps of every one-sample model prediction
};

/// One controller sample, as the loop saw it.
struct LoopSample {
  double t = 0.0;
  bool measured = false;     ///< a measurement was taken at t
  Eigen::VectorXd y;         ///< the measurement (measured states), if taken
  Eigen::VectorXd estimate;  ///< x^_k given to / used by the controller at t
  Eigen::VectorXd command;   ///< c_k
  Eigen::VectorXd applied;   ///< u_k
  bool rate_limited = false;
  std::vector<bool> rate_limited_controls;
  /// The controller call that produced c_k: its time and state (for the
  /// clipped laws' saturation count, ComputeUnclipped).
  double command_t = 0.0;
  Eigen::VectorXd command_x;
};

class SampledLoop : public Controller {
 public:
  /// `model` (the controller's model) must outlive the loop; `controller`
  /// must be sampled (sample_period() > 0). Throws std::invalid_argument on
  /// inconsistent options.
  SampledLoop(std::unique_ptr<Controller> controller, const Plant& model,
              SampledLoopOptions options);

  const std::string& type_name() const override { return inner_->type_name(); }
  int num_controls() const override { return inner_->num_controls(); }
  double sample_period() const override { return inner_->sample_period(); }
  void Reset() override;
  void Compute(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override;
  const ControlBounds* control_bounds() const override { return inner_->control_bounds(); }
  /// The wrapped law before its clip, for the command applied at sample time
  /// t: re-evaluated at the (time, state) it was computed from.
  void ComputeUnclipped(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override;
  const std::vector<SolveRecord>* solve_records() const override { return inner_->solve_records(); }
  const std::vector<PlanRecord>* plan_records() const override { return inner_->plan_records(); }

  const SampledLoopOptions& options() const { return options_; }
  const std::vector<LoopSample>& samples() const { return samples_; }
  const Controller& inner() const { return *inner_; }

 private:
  void Predict(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t, double h,
               Eigen::VectorXd* x_next);

  std::unique_ptr<Controller> inner_;
  const Plant& model_;
  SampledLoopOptions options_;
  std::vector<double> sample_times_;
  SamplePredictor predictor_;
  std::optional<ExtendedKalmanFilter> ekf_;
  std::optional<RandomStream> noise_;
  std::vector<LoopSample> samples_;
  Eigen::VectorXd held_estimate_, pending_command_, pending_x_;
  double pending_t_ = 0.0;
  bool has_pending_ = false;
};

}  // namespace nmpc
