#pragma once
// The typed scenario: plain structs with documented in-class defaults.
//
// One templated Serialize() per struct (scenario_serialize.h) is used for
// reading YAML (with every error located), writing the resolved scenario back,
// and listing the format in docs/scenarios.md, so the three cannot drift.
// Sizes that depend on the plant (x0, weights, bounds) are checked by
// ValidateScenario() after reading, in the same error list.

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/ocp/transcription_defaults.h"
#include "nmpc_sim/scenario/any_spec.h"

namespace nmpc {

/// One entry of a vector written by name, {state or control name: value},
/// as read (scenario_names.h turns the map into positions).
struct NamedValue {
  std::string name;
  double value = 0.0;
};

/// A vector given as a scalar (broadcast to the needed size), as a list (by
/// position), or as a map {name: value} by the plant's state or control
/// names; a name left out takes the key's default (scenario_names.h).
struct VectorSpec {
  bool is_set = false;
  Eigen::VectorXd values;           ///< size 1 means "broadcast"
  std::vector<NamedValue> by_name;  ///< the map form, until resolved into values
  Eigen::VectorXd Resolve(int n, double default_value) const;
};

/// A weight matrix: a scalar s (s I), a list d (diag(d)), a map {name: d_i}
/// (diag, unnamed entries 0) or a list of rows.
struct MatrixSpec {
  bool is_set = false;
  enum class Form { kScalar, kDiagonal, kFull } form = Form::kScalar;
  Eigen::MatrixXd values;           ///< 1x1, n x 1 or n x n
  std::vector<NamedValue> by_name;  ///< the map form (kDiagonal), until resolved
  Eigen::MatrixXd Resolve(int n) const;
};

/// plant.x0: a vector (a list, or a map naming every state), or the word
/// "reference" (x_ref at t0).
struct InitialStateSpec {
  bool from_reference = false;
  Eigen::VectorXd values;
  std::vector<NamedValue> by_name;  ///< the map form, until resolved into values
};

/// One named expression of an equations plant (plant.define / plant.equations
/// entry), in the order written, with where its text starts in the file.
struct NamedExpression {
  std::string name;
  std::string text;
  int line = 0, column = 0;  ///< 1-based; 0 if unknown
};

struct PlantSpec {
  std::string type;  ///< required
  std::map<std::string, double>
      params;           ///< overrides of the plant's defaults (equations: the values)
  InitialStateSpec x0;  ///< required
  // type: equations (models/equations_plant.h)
  std::vector<std::string> states;  ///< required
  std::vector<std::string> controls;
  std::vector<NamedExpression> define;       ///< intermediates, in order
  std::vector<NamedExpression> equations;    ///< state: d/dt of it; required
  std::map<std::string, std::string> units;  ///< state or control name: unit (default "1")
};

struct FlatTrajectorySpec {
  std::string type = "lemniscate";  ///< lemniscate | circle | hover
  double tfac = 1.2;                ///< lemniscate time scale
  double amplitude = 2.0;           ///< m, lemniscate half-width
  double radius = 1.0;              ///< m, circle
  double omega = 1.0;               ///< rad/s, circle
  double altitude = 0.0;            ///< m (lemniscate, circle)
  VectorSpec point;                 ///< hover: [x, y, z, psi]
};

struct ReferenceSpec {
  std::string type = "none";      ///< none | flatness | constant | table
  FlatTrajectorySpec trajectory;  ///< flatness
  VectorSpec state;               ///< constant
  VectorSpec control;             ///< constant
  std::string file;               ///< table: CSV with t and named columns
};

struct IpoptSpec {
  double tol = 1e-7;
  std::string mu_strategy = "adaptive";
  int print_level = 0;
  int max_iter = 3000;
  double max_cpu_time = 1e6;  ///< s per solve
  std::string linear_solver = "mumps";
  std::map<std::string, std::string> options;  ///< any other Ipopt option by name
};

/// controller.sqp / trajopt.sqp (solver: sqp); defaults = SqpSolver::Options's.
struct SqpSpec {
  std::string hessian = "gauss_newton";  ///< gauss_newton | exact
  int max_iter = 50;                     ///< SQP iterations per solve
  double tol = 1e-8;                     ///< NLP KKT residual (absolute)
  bool rti = false;                      ///< real-time iterations
  double qp_tol = 1e-10;                 ///< stagewise QP tolerance
  int qp_max_iter = 100;                 ///< interior-point iterations per QP
};

/// soft: {weight, penalty} of a path constraint or of the state bounds.
struct SoftSpec {
  double weight = 0.0;         ///< required, > 0
  std::string penalty = "l1";  ///< l1 | l2
};

/// One entry of controller.constraints / trajopt.constraints
/// (ocp/path_constraints.h).
struct ConstraintSpec {
  std::string expr;                    ///< required
  std::optional<double> lower, upper;  ///< at least one
  std::optional<SoftSpec> soft;
  std::string at = "knots";  ///< knots | knots_and_midpoints (hermite_simpson)
};

struct FiniteHorizonLqrSpec {
  MatrixSpec Q, R, Qf;                          ///< Qf defaults to Q
  double t0 = 0.0, tf = 0.0;                    ///< s; tf <= t0 means the simulation's t_end
  std::string nominal_interpolation = "cubic";  ///< linear | cubic
  double rtol = 1e-5, atol = 1e-5;              ///< Riccati integration
  /// Cross weight of 2 (x - xd)' N (u - ud): nx rows of nu numbers (default 0).
  std::vector<Eigen::VectorXd> N;
  /// controller only: CSV (t, then every state and/or every control) of the
  /// desired xd(t), ud(t) (default: the nominal, i.e. the reference).
  std::string desired_file;
  /// controller only: CSV (t, then Q_<state> and/or R_<control> columns) of
  /// time-varying diagonal entries of Q(t), R(t), linear between rows and
  /// held beyond them; entries without a column keep Q's or R's.
  std::string weights_file;
  /// controller.type finite_horizon_lqr: the law is clipped to these
  /// (default none); a trajopt replay uses trajopt.u_lower / u_upper.
  VectorSpec u_lower, u_upper;
};

/// controller: the type, the keys every controller shares (delay,
/// u_rate_max, model: which ones a type reads, its registration says), and
/// the selected type's own keys, a spec of the type its registration names
/// (scenario/controller_registry.h; e.g. NmpcSpec in
/// runner/controllers/nmpc_entry.h).
struct ControllerSpec {
  std::string type;  ///< a registered controller type; required
  AnySpec params;    ///< the type's own keys
  /// Sampled controllers (simulation/sampled_loop.h):
  /// the command computed at t_k is applied at t_k+delay (0 | 1), and the
  /// applied control moves by at most u_rate_max (per control, units/s) per
  /// second (default unlimited).
  int delay = 0;
  VectorSpec u_rate_max;
  /// The controller's internal model (types with an internal model);
  /// absent: the plant itself. Without a type, the plant's with these
  /// parameter overrides; with a type, a plant of its own (x0 unused).
  std::optional<PlantSpec> model;

  /// The own keys as a T, or nullptr when they are another type's.
  template <class T>
  const T* Find() const {
    return params.get_if<T>();
  }
  template <class T>
  T* Find() {
    return params.get_if<T>();
  }
  /// The own keys as a T (default ones emplaced when there are none yet);
  /// throws std::logic_error when they are another type's.
  template <class T>
  T& As() {
    if (!params.has_value()) return params.emplace<T>();
    if (T* p = params.get_if<T>()) return *p;
    throw std::logic_error("controller '" + type + "': its keys are not of the type asked for");
  }
  template <class T>
  const T& As() const {
    if (const T* p = params.get_if<T>()) return *p;
    throw std::logic_error("controller '" + type + "': its keys are not of the type asked for");
  }
};

/// What a sampled controller sees (simulation/sampled_loop.h): the measured
/// states with seeded Gaussian noise, every 1/rate seconds.
struct MeasurementSpec {
  std::vector<std::string> states;  ///< measured states, in order; empty = every state
  VectorSpec noise_std;             ///< scalar or per measured state (default 0)
  double rate = 0.0;                ///< Hz; 0 = the controller's sample rate
};

/// The state estimate the controller uses (estimation/ekf.h).
struct EstimatorSpec {
  std::string type = "auto";  ///< auto (ekf when a state is unmeasured) | ekf | none
  VectorSpec process_std;     ///< EKF: per state, std of the model error per sample
  VectorSpec P0_std;          ///< EKF: std of the initial estimate's error (default 0)
  VectorSpec x0;              ///< EKF: initial estimate (default the plant's x0)
  int rk4_steps = 10;         ///< RK4 substeps of each one-sample prediction
};

struct SimulationSpec {
  double t0 = 0.0;
  double t_end = 0.0;  ///< required, > t0
  double rtol = 1e-6;
  double atol = 1e-8;
  double max_step = 0.0;          ///< 0 = unlimited
  double wall_time_budget = 0.0;  ///< s, 0 = unlimited
  /// Drives every random source of the run (simulation/random_stream.h);
  /// the same seed gives byte-identical results.
  int seed = 0;
};

/// One entry of `disturbances` (simulation/disturbance.h): acts on the
/// plant only, in the plant's units (a state's: per second).
struct DisturbanceSpec {
  std::string on;          ///< state or control name, or a state index; required
  std::string kind;        ///< constant | step | sinusoid | random; required
  double value = 0.0;      ///< constant, step
  double at = 0.0;         ///< step: s
  double amplitude = 0.0;  ///< sinusoid
  double frequency = 0.0;  ///< sinusoid: Hz
  double phase = 0.0;      ///< sinusoid: rad
  double std = 0.0;        ///< random
  double bandwidth = 0.0;  ///< random: Hz
};

struct OutputSpec {
  double dt = 0.0;     ///< s, extra uniform grid (0 = samples only)
  bool plans = false;  ///< write plans.csv
};

/// Trajectory optimisation (nmpc-sim trajopt).
struct GuessSpec {
  std::string type = "none";            ///< none | line | waypoints | table
  std::vector<double> times;            ///< waypoints
  std::vector<Eigen::VectorXd> values;  ///< waypoints
  VectorSpec value;                     ///< line: goal; constant control
  std::string file;                     ///< table
};

struct TrajoptSpec {
  std::string method = DefaultTrajoptMethod();
  int N = 20;
  double tf = 1.0;  ///< s, plan over [t0, t0 + tf]
  int nh = 2;
  MatrixSpec Q, QN, R;
  MatrixSpec R_du;  ///< control-rate weight (k >= 1 terms)
  VectorSpec x_lower, x_upper, u_lower, u_upper;
  std::optional<SoftSpec> x_bounds_soft;
  std::vector<ConstraintSpec> constraints;
  VectorSpec x_goal, u_goal;  ///< reference at the last knot (and terminal constraints)
  bool terminal_state_constraint = false;
  bool terminal_control_constraint = false;
  bool dt_weighted = false;
  std::string control_hold = "linear";
  GuessSpec state_guess, control_guess;
  std::string solver = "ipopt";  ///< ipopt | sqp (methods with the sqp capability)
  SqpSpec sqp;                   ///< solver: sqp (rti not applicable)
  IpoptSpec ipopt;
};

struct ReplaySpec {
  bool open_loop = true;
  bool stabilized = true;
  double t_end = 0.0;  ///< s; 0 means the plan's end
  FiniteHorizonLqrSpec lqr;
};

struct Scenario {
  std::string name;  ///< required
  std::string description;
  PlantSpec plant;
  ReferenceSpec reference;
  std::optional<ControllerSpec> controller;    ///< run
  std::optional<MeasurementSpec> measurement;  ///< run: absent = the exact full state
  std::optional<EstimatorSpec> estimator;      ///< run: absent = type auto
  std::optional<TrajoptSpec> trajopt;          ///< trajopt
  ReplaySpec replay;                           ///< trajopt
  std::vector<DisturbanceSpec> disturbances;   ///< run: on the plant (default none)
  SimulationSpec simulation;
  OutputSpec output;
  std::string source_file;  ///< not serialized
};

}  // namespace nmpc
