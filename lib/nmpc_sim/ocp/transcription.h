#pragma once
// Transcription: an OptimalControlProblem turned into a finite nonlinear
// program  min_z J(z)  s.t.  c_lower <= c(z) <= c_upper, z_lower <= z <= z_upper
// with exact, sparse first and second derivatives (Betts, Practical Methods
// for Optimal Control Using Nonlinear Programming, 2nd ed., 2010, ch. 4).
//
// A transcription is built once per controller (immutable problem, fixed
// sparsity structures, all workspace preallocated, Crocoddyl-style) and is
// then re-targeted at every sample with SetProblemData(t0, x0, X_ref, U_ref).
// The evaluation callbacks (Objective ... HessianValues) do not allocate.
// The plant's evaluation storage is the transcription's: one PlantWorkspace
// per thread slot of its IntervalWorkers (slot 0 the calling thread's),
// made on the calling thread when the slots are (SetNumThreads), so a
// worker never sizes anything on its first call.
//
// Decision-variable layout (controls first, spec 3.2-3.4):
//   z = [u_0, ..., u_{K_u - 1}, x_0, ..., x_{K_x - 1}, s_0, ..., s_{S-1}]
// with K_u = num_control_knots() (N for DT/DS, N+1 for HS), K_x =
// num_state_knots() (N+1 for DT/HS, 0 for DS) and S = num_slacks() the
// soft path constraints' slacks (path_rows.h). The method's own
// constraints are equalities c(z) = 0; the path-constraint rows follow
// them, with the bounds lower <= g + slack terms <= upper.
//
// The control-rate term of R_du (optimal_control_problem.h) and the slack
// cost are added by the base class to every method's objective (RateCost,
// slack cost), gradient and Hessian.
//
// The Lagrangian is  L = sigma_f J(z) + lambda' c(z)  (Ipopt's convention);
// HessianValues returns its lower triangle on HessianStructure().

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/ocp/interval_workers.h"
#include "nmpc_sim/ocp/optimal_control_problem.h"
#include "nmpc_sim/ocp/path_rows.h"
#include "nmpc_sim/ocp/sparsity_pattern.h"

namespace nmpc {

class Transcription {
 public:
  using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
  using VectorRef = Eigen::Ref<Eigen::VectorXd>;

  virtual ~Transcription() = default;
  Transcription(const Transcription&) = delete;
  Transcription& operator=(const Transcription&) = delete;

  /// The registered name (transcription_registry.h).
  virtual const char* method_name() const = 0;

  const OptimalControlProblem& problem() const { return problem_; }
  int num_states() const { return nx_; }
  int num_controls() const { return nu_; }
  int horizon() const { return N_; }
  double dt() const { return dt_; }

  int num_variables() const { return num_variables_; }
  int num_constraints() const { return num_constraints_; }
  int num_control_knots() const { return num_control_knots_; }
  int num_state_knots() const { return num_state_knots_; }
  /// Rows of U_ref SetProblemData expects (= num_control_knots()).
  int num_control_reference_rows() const { return num_control_knots_; }
  /// Offset of u_k / x_k in z (x offsets only when num_state_knots() > 0).
  int control_offset(int k) const { return k * nu_; }
  int state_offset(int k) const { return num_control_knots_ * nu_ + k * nx_; }

  /// Variable bounds with infinities mapped to +-infinity (the solver maps
  /// them to +-1e20). They may depend on SetProblemData (direct
  /// transcription with x_0 fixed by bounds), so read them after it.
  virtual void VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const;
  /// The method's rows are equalities (lower = upper = 0); the path rows
  /// have their constraints' bounds (+-infinity where not given).
  void ConstraintBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const;

  /// Path-constraint rows and slacks (0 without path constraints).
  int num_path_rows() const { return path_ ? path_->num_rows() : 0; }
  int path_row_offset() const { return path_row0_; }
  int num_slacks() const { return path_ ? path_->num_slacks() : 0; }
  int slack_offset() const { return num_control_knots_ * nu_ + num_state_knots_ * nx_; }
  /// The path rows' layout (null without path constraints).
  const PathRows* path_rows() const { return path_.get(); }

  /// The control applied last (nu entries), for the R_du term on u_0;
  /// an empty vector: unknown (the term is left out).
  void SetPreviousControl(const Eigen::VectorXd& u_previous);

  /// Sets the sample time, the measured state and the reference rows
  /// (X_ref: (N+1) x nx; U_ref: num_control_reference_rows() x nu; row k is
  /// the reference at t0 + k dt). Throws std::invalid_argument on bad sizes.
  void SetProblemData(double t0, const Eigen::VectorXd& x0, const Eigen::MatrixXd& X_ref,
                      const Eigen::MatrixXd& U_ref);
  double t0() const { return t0_; }
  const Eigen::VectorXd& x0() const { return x0_; }
  /// The reference rows of the last SetProblemData (for solvers other than Ipopt).
  const Eigen::MatrixXd& X_ref() const { return X_ref_; }
  const Eigen::MatrixXd& U_ref() const { return U_ref_; }

  /// Threads that share the per-interval derivative work (the RK4 step
  /// Jacobians and Hessians of direct transcription and direct shooting;
  /// Hermite-Simpson, whose intervals share knots, evaluates on the calling
  /// thread); 1 (the default) evaluates on the calling thread only. Every
  /// result is bit-for-bit the same for any count (interval_workers.h).
  /// Starts the worker threads and makes a plant workspace for each (on the
  /// calling thread): call it once, after construction. Throws
  /// std::invalid_argument outside 1..IntervalWorkers::kMaxThreads.
  void SetNumThreads(int num_threads);
  int num_threads() const { return workers_->num_threads(); }

  // --- NLP functions (z has num_variables() entries) ---
  virtual double Objective(const ConstVectorRef& z) = 0;
  virtual void Gradient(const ConstVectorRef& z, VectorRef gradient) = 0;
  virtual void Constraints(const ConstVectorRef& z, VectorRef constraints) = 0;

  /// Fixed (row, col) pattern of dc/dz; values follow in the same order.
  const std::vector<int>& jacobian_rows() const { return jacobian_.rows(); }
  const std::vector<int>& jacobian_cols() const { return jacobian_.cols(); }
  int num_jacobian_nonzeros() const { return jacobian_.num_nonzeros(); }
  virtual void JacobianValues(const ConstVectorRef& z, VectorRef values) = 0;

  /// Fixed lower-triangle (row >= col) pattern of the Lagrangian Hessian.
  const std::vector<int>& hessian_rows() const { return hessian_.rows(); }
  const std::vector<int>& hessian_cols() const { return hessian_.cols(); }
  int num_hessian_nonzeros() const { return hessian_.num_nonzeros(); }
  virtual void HessianValues(const ConstVectorRef& z, double sigma_f, const ConstVectorRef& lambda,
                             VectorRef values) = 0;

  // --- helpers ---
  /// z from a state trajectory X ((N+1) x nx; ignored by DS) and controls U
  /// (num_control_knots() x nu). Throws std::invalid_argument on bad sizes.
  Eigen::VectorXd MakeGuess(const Eigen::MatrixXd& X, const Eigen::MatrixXd& U) const;
  /// X ((N+1) x nx; rolled out from x0 for DS) and U (num_control_knots() x nu).
  virtual void Extract(const Eigen::VectorXd& z, Eigen::MatrixXd* X, Eigen::MatrixXd* U);
  /// u_0.
  Eigen::VectorXd FirstControl(const Eigen::VectorXd& z) const { return z.head(nu_); }
  /// Warm start one sample ahead: drop the first knot of every block and
  /// repeat the last. Also valid for the bound multipliers (same layout).
  Eigen::VectorXd Shift(const Eigen::VectorXd& z) const;
  /// The constraint multipliers shifted one sample ahead (see each method).
  virtual Eigen::VectorXd ShiftConstraintMultipliers(const Eigen::VectorXd& lambda) const = 0;

 protected:
  /// Validates `problem` (throws std::invalid_argument).
  /// midpoint_rows: the path rows include the constraints' midpoint
  /// entries (Hermite-Simpson evaluates them itself).
  Transcription(const OptimalControlProblem& problem, int num_control_knots, int num_state_knots,
                bool midpoint_rows = false);
  /// Derived constructors call this after registering their blocks.
  void FinalizeStructures(int num_constraints);

  // --- path constraints, slacks and the rate term (shared by all methods) ---
  /// Registers the slack columns of the path rows (which start at `row0`)
  /// and the Hessian diagonal of the l2 slacks; sets path_row_offset().
  void RegisterSlackBlocks(int row0);
  /// DT and HS (knot variables): registers each knot entry's Jacobian block
  /// over (x_k, u_k) and its Hessian block (midpoint entries are the
  /// method's own); call after RegisterSlackBlocks.
  void RegisterKnotPathBlocks();
  /// The R_du Hessian blocks over (u_{k-1}, u_k) (and u_0); call before
  /// FinalizeStructures when the problem has R_du (DT, HS).
  void RegisterRateBlocks();
  /// Path rows of c at z (DT, HS: x_k, u_k from z), slack terms included.
  void KnotPathConstraints(const ConstVectorRef& z, VectorRef c);
  void KnotPathJacobian(const ConstVectorRef& z, double* values);
  void KnotPathHessian(const ConstVectorRef& z, const ConstVectorRef& lambda, double* values);
  /// c(path rows) += slack terms; the slacks' Jacobian entries.
  void SlackConstraintTerms(const ConstVectorRef& z, VectorRef c) const;
  void SlackJacobian(double* values) const;
  /// Slack cost + rate cost; their gradient (slack entries written, control
  /// entries added to); their Hessian (sparse, on the registered blocks;
  /// DS adds the rate part to its dense control block instead).
  double ExtraObjective(const ConstVectorRef& z);
  void ExtraGradient(const ConstVectorRef& z, VectorRef gradient);
  void SlackHessian(double sigma_f, double* values) const;
  void RateHessian(double sigma_f, double* values) const;
  void AddRateHessianDense(double sigma_f, Eigen::MatrixXd* H) const;
  /// out's path-row multipliers shifted one knot (ShiftConstraintMultipliers).
  void ShiftPathMultipliers(const Eigen::VectorXd& lambda, Eigen::VectorXd* out) const;
  /// Time of knot k.
  double KnotTime(int k) const { return t0_ + k * dt_; }

  // Cost pieces. Stage weights already include dt weighting.
  double StateStageWeight(int k) const { return k < N_ ? stage_weight_ : 1.0; }
  double ControlStageWeight() const { return stage_weight_; }
  const Eigen::MatrixXd& StateWeight(int k) const { return k < N_ ? Q_ : QN_; }
  /// The cost terms of state knot k and control knot k (problem 3.0):
  /// w (x - xr_k)' W_k (x - xr_k) and w (u - ur_k)' R (u - ur_k), and their
  /// gradients (written to `gradient`, nx / nu entries).
  double StateCost(int k, const ConstVectorRef& x);
  void StateCostGradient(int k, const ConstVectorRef& x, VectorRef gradient);
  double ControlCost(int k, const ConstVectorRef& u);
  void ControlCostGradient(int k, const ConstVectorRef& u, VectorRef gradient);

  OptimalControlProblem problem_;
  const Plant& plant_;
  int nx_, nu_, N_;
  double dt_;
  double stage_weight_;
  Eigen::MatrixXd Q_, QN_, R_;  // symmetric parts
  Eigen::VectorXd z_lower_, z_upper_;
  std::unique_ptr<PathRows> path_;  // null without path constraints
  int path_row0_ = 0;
  Eigen::MatrixXd R_du_;        // symmetric part; empty without
  Eigen::VectorXd u_previous_;  // empty: unknown
  SparsityPattern jacobian_{false};
  SparsityPattern hessian_{true};
  std::unique_ptr<IntervalWorkers> workers_;  // never null
  /// The plant workspace of each of workers_' slots (interval_workers.h):
  /// a ForEach body with slot s uses workspaces_[s]; code outside ForEach
  /// runs on the calling thread and uses workspaces_[0].
  std::vector<std::unique_ptr<PlantWorkspace>> workspaces_;

  double t0_ = 0.0;
  Eigen::VectorXd x0_;
  Eigen::MatrixXd X_ref_, U_ref_;

 private:
  int num_control_knots_, num_state_knots_;
  int num_variables_ = 0, num_constraints_ = 0;
  Eigen::VectorXd cost_ex_, cost_wx_, cost_eu_, cost_wu_;  // cost scratch
  // Path and rate blocks.
  std::vector<int> jac_path_, hess_path_, jac_slack_, hess_slack_, hess_rate_;
  int hess_rate0_ = -1;
  Eigen::MatrixXd rate_block_, path_J_, path_H_, path_Hl_;
  Eigen::VectorXd path_g_, path_mu_, rate_d_, knot_x_, knot_u_;
};

/// Sparsity mask of a weight matrix (its structurally nonzero entries).
Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> NonzeroMask(const Eigen::MatrixXd& m);
/// Consecutive indices [first, first + count).
std::vector<int> IndexRange(int first, int count);

}  // namespace nmpc
