#pragma once
// A continuous-time plant  xdot = f(x, u, t)  with exact derivatives.
//
// The interface works on dynamic-size Eigen vectors so that transcriptions,
// controllers and the simulator are compiled once for every plant. Concrete
// plants are written once as a template on the scalar type (see
// autodiff_plant.h) and get their Jacobians and Hessians from automatic
// differentiation; no plant carries hand-derived derivatives.

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace nmpc {

/// The largest magnitude a compiled plant's physical parameter may take
/// (beyond it the dynamics overflow long before they mean anything).
inline constexpr double kParameterMagnitudeLimit = 1e6;

/// A named, documented plant parameter (used by scenario parsing and docs),
/// with the range it must lie in: finite, in [lower, upper] (or (lower,
/// upper] when lower_exclusive: a mass, length or inertia is > 0).
struct ParameterInfo {
  std::string name;
  double value = 0.0;
  std::string unit;
  std::string description;
  double lower = -kParameterMagnitudeLimit;
  bool lower_exclusive = false;
  double upper = kParameterMagnitudeLimit;

  bool Admits(double v) const {
    return std::isfinite(v) && (lower_exclusive ? v > lower : v >= lower) && v <= upper;
  }
  /// E.g. "> 0 and <= 1e+06".
  std::string RangeText() const {
    const auto num = [](double x) {
      std::ostringstream os;
      os << x;
      return os.str();
    };
    return (lower_exclusive ? "> " : ">= ") + num(lower) + " and <= " + num(upper);
  }
};

/// Range shorthands for Describe() tables.
inline ParameterInfo PositiveRange(ParameterInfo p) {
  p.lower = 0.0;
  p.lower_exclusive = true;
  return p;
}
inline ParameterInfo NonNegativeRange(ParameterInfo p) {
  p.lower = 0.0;
  return p;
}

class Plant {
 public:
  virtual ~Plant() = default;

  /// The plant's type name as written in scenarios ("quadcopter", ...).
  virtual const std::string& type_name() const = 0;
  virtual int num_states() const = 0;
  virtual int num_controls() const = 0;
  int num_variables() const { return num_states() + num_controls(); }
  virtual const std::vector<std::string>& state_names() const = 0;
  virtual const std::vector<std::string>& control_names() const = 0;
  /// Units of the states and controls, in the order of the names ("m", "rad/s", ...).
  virtual const std::vector<std::string>& state_units() const = 0;
  virtual const std::vector<std::string>& control_units() const = 0;
  /// Parameters with the values this instance uses, in declaration order.
  virtual std::vector<ParameterInfo> parameters() const = 0;

  /// xdot = f(x, u, t).
  virtual void Dynamics(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                        double t, Eigen::VectorXd* xdot) const = 0;

  /// f and its Jacobians fx = df/dx (nx x nx), fu = df/du (nx x nu).
  virtual void Linearize(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                         double t, Eigen::VectorXd* f, Eigen::MatrixXd* fx,
                         Eigen::MatrixXd* fu) const = 0;

  /// f, its Jacobian J = [fx fu] (nx x (nx+nu)), and the Hessian of the
  /// weighted sum mu' f with respect to v = [x; u] ((nx+nu) x (nx+nu)).
  /// This is the one second-order kernel every transcription builds on.
  virtual void WeightedHessian(const Eigen::VectorXd& x,
                               const Eigen::VectorXd& u, double t,
                               const Eigen::VectorXd& mu, Eigen::VectorXd* f,
                               Eigen::MatrixXd* jacobian,
                               Eigen::MatrixXd* hessian) const = 0;

  /// The Hessian of mu' f alone, for callers that have f and J already (the
  /// RK4 stages). The default calls WeightedHessian on scratch it allocates;
  /// AutoDiffPlant overrides it with a cheaper pass.
  virtual void WeightedHessianOnly(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                                   const Eigen::VectorXd& mu, Eigen::MatrixXd* hessian) const {
    Eigen::VectorXd f;
    Eigen::MatrixXd jacobian;
    WeightedHessian(x, u, t, mu, &f, &jacobian, hessian);
  }

  /// Where the plant's equations are singular (models/plant_singularity.h):
  /// a smooth function of the state that vanishes on the singular set and
  /// is of order 1 away from it; 1 for a plant without one (the default).
  virtual double SingularityMargin(const Eigen::VectorXd& /*x*/) const { return 1.0; }
  /// What SingularityMargin measures, for messages ("" without one).
  virtual std::string SingularityDescription() const { return ""; }

  /// Sizes the calling thread's evaluation workspace (AutoDiffPlant: its AD
  /// tapes, which are per thread) so that this thread's later derivative
  /// calls neither allocate nor first touch fresh memory. The constructing
  /// thread is prepared already; IntervalWorkers' threads call this when
  /// they start. Results never depend on it. The default does nothing.
  virtual void PrepareThread() const {}
};

}  // namespace nmpc
