#pragma once
// A continuous-time plant  xdot = f(x, u, t)  with exact derivatives.
//
// The interface works on dynamic-size Eigen vectors so that transcriptions,
// controllers and the simulator are compiled once for every plant. Concrete
// plants are written once as a template on the scalar type (see
// autodiff_plant.h) and get their Jacobians and Hessians from automatic
// differentiation; no plant carries hand-derived derivatives.
//
// Model and data (Crocoddyl's split). A Plant is immutable once built and
// may be shared by any number of threads. Everything an evaluation writes
// -- AD tapes and adjoints, lane counters, an equation program's registers,
// scratch vectors -- is in a PlantWorkspace, made by the plant
// (MakeWorkspace), owned by the consumer that evaluates (a transcription's
// thread slot, the SQP solver's, the simulator, the EKF's predictor, an LQR
// linearisation) and passed to every evaluation. A workspace is used by one
// thread at a time; results never depend on what it held before, so any
// workspace of the plant gives bit-for-bit the same results. Nothing is
// kept per thread or per process. MakeWorkspace sizes the workspace, so
// that evaluations with it do not allocate (when their outputs are
// pre-sized).

#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/common/checks.h"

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

class Plant;

/// The evaluation storage ("data") of one plant: see the top of this file.
/// Plants derive their own (e.g. AutoDiffPlant<Model>::Workspace); a
/// consumer holds it as a PlantWorkspace and passes it back to the plant
/// that made it (or a copy of that plant). Passing another plant's is a
/// std::logic_error (NMPC_DEMAND).
class PlantWorkspace {
 public:
  virtual ~PlantWorkspace() = default;
  PlantWorkspace(const PlantWorkspace&) = delete;
  PlantWorkspace& operator=(const PlantWorkspace&) = delete;

 protected:
  PlantWorkspace() = default;

 private:
  friend class Plant;
  std::shared_ptr<const int> maker_;  // the making plant's key (kept alive: never reused)
  int nx_ = 0, nu_ = 0;
};

/// The plant interface. The evaluations are non-virtual: they check the
/// workspace (made by this plant) and the sizes (x: nx, u: nu, mu: nx), in
/// every build type, and call the protected Do* a plant implements.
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

  /// A workspace for this plant's evaluations, sized so that they do not
  /// allocate. The caller owns it.
  std::unique_ptr<PlantWorkspace> MakeWorkspace() const {
    std::unique_ptr<PlantWorkspace> ws = DoMakeWorkspace();
    NMPC_DEMAND(ws != nullptr);
    ws->maker_ = key_;
    ws->nx_ = num_states();
    ws->nu_ = num_controls();
    return ws;
  }

  /// xdot = f(x, u, t).
  void Dynamics(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                Eigen::VectorXd* xdot) const {
    CheckCall(ws, x, u);
    DoDynamics(ws, x, u, t, xdot);
  }

  /// f and its Jacobians fx = df/dx (nx x nx), fu = df/du (nx x nu).
  void Linearize(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t,
                 Eigen::VectorXd* f, Eigen::MatrixXd* fx, Eigen::MatrixXd* fu) const {
    CheckCall(ws, x, u);
    DoLinearize(ws, x, u, t, f, fx, fu);
  }

  /// f, its Jacobian J = [fx fu] (nx x (nx+nu)), and the Hessian of the
  /// weighted sum mu' f with respect to v = [x; u] ((nx+nu) x (nx+nu)).
  /// This is the one second-order kernel every transcription builds on.
  void WeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                       double t, const Eigen::VectorXd& mu, Eigen::VectorXd* f,
                       Eigen::MatrixXd* jacobian, Eigen::MatrixXd* hessian) const {
    CheckCall(ws, x, u, &mu);
    DoWeightedHessian(ws, x, u, t, mu, f, jacobian, hessian);
  }

  /// The Hessian of mu' f alone, for callers that have f and J already (the
  /// RK4 stages).
  void WeightedHessianOnly(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                           double t, const Eigen::VectorXd& mu, Eigen::MatrixXd* hessian) const {
    CheckCall(ws, x, u, &mu);
    DoWeightedHessianOnly(ws, x, u, t, mu, hessian);
  }

  /// Where the plant's equations are singular (models/plant_singularity.h):
  /// a smooth function of the state that vanishes on the singular set and
  /// is of order 1 away from it; 1 for a plant without one (the default).
  virtual double SingularityMargin(const Eigen::VectorXd& /*x*/) const { return 1.0; }
  /// What SingularityMargin measures, for messages ("" without one).
  virtual std::string SingularityDescription() const { return ""; }

 protected:
  Plant() = default;
  Plant(const Plant&) = default;  // a copy accepts the original's workspaces
  Plant& operator=(const Plant&) = default;

  /// The plant's own workspace type (the default: one with nothing in it,
  /// for a plant whose evaluations need no storage).
  virtual std::unique_ptr<PlantWorkspace> DoMakeWorkspace() const;
  /// The evaluations, called with a checked workspace and checked sizes.
  virtual void DoDynamics(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                          double t, Eigen::VectorXd* xdot) const = 0;
  virtual void DoLinearize(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                           double t, Eigen::VectorXd* f, Eigen::MatrixXd* fx,
                           Eigen::MatrixXd* fu) const = 0;
  virtual void DoWeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x,
                                 const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                                 Eigen::VectorXd* f, Eigen::MatrixXd* jacobian,
                                 Eigen::MatrixXd* hessian) const = 0;
  /// The default calls DoWeightedHessian on scratch it allocates;
  /// AutoDiffPlant and EquationsPlant override it with a cheaper pass.
  virtual void DoWeightedHessianOnly(PlantWorkspace& ws, const Eigen::VectorXd& x,
                                     const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                                     Eigen::MatrixXd* hessian) const {
    Eigen::VectorXd f;
    Eigen::MatrixXd jacobian;
    DoWeightedHessian(ws, x, u, t, mu, &f, &jacobian, hessian);
  }

  /// ws as this plant's workspace type W, after checking that this plant
  /// made it (for evaluations outside the interface above, e.g.
  /// PlantHessianStructure's; the Do* get a checked one and may
  /// static_cast).
  template <typename W>
  W& CheckedWorkspace(PlantWorkspace& ws) const {
    NMPC_DEMAND(ws.maker_ == key_);
    return static_cast<W&>(ws);
  }
  template <typename W>
  const W& CheckedWorkspace(const PlantWorkspace& ws) const {
    NMPC_DEMAND(ws.maker_ == key_);
    return static_cast<const W&>(ws);
  }

 private:
  void CheckCall(const PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                 const Eigen::VectorXd* mu = nullptr) const {
    NMPC_DEMAND(ws.maker_ == key_);
    NMPC_DEMAND(x.size() == ws.nx_ && u.size() == ws.nu_ && (!mu || mu->size() == ws.nx_));
  }

  // Identifies this plant's workspaces (shared by its copies).
  std::shared_ptr<const int> key_ = std::make_shared<const int>(0);
};

/// The workspace of a plant that needs no storage.
class EmptyPlantWorkspace final : public PlantWorkspace {};

inline std::unique_ptr<PlantWorkspace> Plant::DoMakeWorkspace() const {
  return std::make_unique<EmptyPlantWorkspace>();
}

}  // namespace nmpc
