#pragma once
// SqpSolver: sequential quadratic programming for the direct-transcription
// NLP (direct_transcription.h), each QP solved by the stagewise
// interior-point method with its Riccati recursion (stagewise_qp.h).
// For a HermiteSimpson transcription it delegates to CollocationSqp
// (collocation_sqp.h: the same iteration, statuses and RTI on that NLP,
// brought into stagewise form); what follows states the DT case.
//
// The NLP is exactly the one DirectTranscription gives Ipopt (same cost,
// same RK4 map Phi with nh substeps, same bounds), with z in the same layout
// [u_0..u_{N-1}, x_0..x_N] and multipliers in Ipopt's layout, so the
// controller shifts and stores them the same way:
//
//   min  J(z) = sum_{k<N} w (x_k-xr_k)'Q(x_k-xr_k) + (x_N-xr_N)'QN(x_N-xr_N)
//             + sum_{k<N} w (u_k-ur_k)'R(u_k-ur_k)         (w = dt if dt_weighted, else 1)
//   s.t. x_0 = x0,  x_{k+1} = Phi(x_k, u_k, t0 + k dt),  [x_N = xr_N],
//        x_lower <= x_k <= x_upper (k = 1..N), u_lower <= u_k <= u_upper.
//
// initial_state constraint (equality rows) and bounds (x_0 fixed by its
// bounds) are the same NLP: both fix x_0 = x0, and the x_0 bounds are then
// no constraint of the QP (x0 outside them is an infeasible QP, as it is an
// infeasible NLP for Ipopt). A terminal state constraint is the QP bound
// x_N = xr_N (lx_N = ux_N, intersected with the state bounds).
//
// Iteration (Nocedal & Wright, Numerical Optimization, 2nd ed., 2006,
// ch. 18): at the iterate (z, multipliers), linearise every interval map,
// Phi(x_k + dx, u_k + du) ~ Phi_k + A_k dx + B_k du (Rk4Step), and solve
//
//   min  1/2 d'H d + grad J(z)'d
//   s.t. dx_0 = x0 - x_0,  dx_{k+1} = A_k dx_k + B_k du_k + (Phi_k - x_{k+1}),
//        l - z <= d <= u - z                                  (QP in the step d)
//
// whose multipliers are the new NLP multiplier estimates (pi_k of interval
// k's dynamics, with the sign convention of stagewise_qp.h: the Lagrangian
// is J + sum pi_k'(Phi_k - x_{k+1}) - bound terms; Ipopt's multiplier of the
// defect row x_{k+1} - Phi_k is -pi_k).
//
// Hessian H (block-diagonal over stages [x_k; u_k], plus x_N):
//   gauss_newton: the cost Hessian only, 2 w Q, 2 w R, 2 QN (Bock & Plitt
//     1984; natural for the least-squares tracking cost; PSD, R > 0 makes
//     the QP's reduced Hessian PD).
//   exact: plus sum_k Hess_{(x_k,u_k)}(pi_k' Phi_k) (Rk4Step::WeightedHessian),
//     each stage block then projected onto the PD cone: eigenvalues below
//     hessian_floor raised to it (the "projection" regularisation of
//     Verschueren et al., "acados", Math. Prog. Comp. 14, 2022; its
//     regularize_method PROJECT). That only changes the step, never the
//     KKT point; it can cost the quadratic local rate where the true
//     Hessian is indefinite.
//
// Globalisation: the l1 merit function phi(z) = J(z) + nu ||c(z)||_1 over
// every equality (x_0 row, defects, terminal), with nu raised to
// 1.1 max|multiplier| + 1e-4 whenever it is below max|multiplier| (N & W
// 18.3, eq. 18.36), and an Armijo backtracking line search,
//   phi(z + a d) <= phi(z) + eta a D,  D = grad J'd - nu ||c||_1  (< 0),
// a halved from 1 down to min_step (then: kLineSearchFailure). A relative
// slack of 1e-12 |phi| in the test lets the step through when the decrease
// is below rounding (at convergence). Bounds hold for every a in [0, 1]
// (the box is convex and z starts inside it: z0 is projected into the
// bounds, as Ipopt does). Multipliers move by the same a.
//
// Inexact QP steps. An active state bound whose multiplier is large (a
// hard terminal state x_N = xr_N, lx_N = ux_N, linearised far from the
// solution: the acrobot swing-up's first QP has lam = 2.9e4 on q1(N) with
// slack 4e-14) gives the IPM a barrier weight Sigma = lam/s ~ 1e18 in P_N.
// The reduced Hessians of the Riccati recursion are PD in exact arithmetic
// (the Gauss-Newton H is PSD with R > 0; the exact one is projected), but
// P_k = Hbar_xx - Hbar_xu Rbar^-1 Hbar_ux then cancels terms of that size
// and Rbar turns numerically indefinite a few stages back: a Cholesky
// failure after the QP is nearly solved (its KKT residual 3.7e-5 against
// the NLP's 2.2e2). No Hessian regularisation removes that (the Hessian is
// not the cause). Such a QP (kNumericalFailure or kMaxIterations) still
// gives its last iterate as the step when that iterate's KKT residual is at
// most kInexactQpFactor = 1e-3 times the NLP's: an inexact Newton step with
// forcing term 1e-3 (Dembo, Eisenstat & Steihaug, "Inexact Newton
// methods", SIAM J. Numer. Anal. 19, 1982; for SQP, Byrd, Curtis & Nocedal,
// "An inexact SQP method for equality constrained optimization", SIAM J.
// Optim. 19, 2008), still validated by the merit line search. Convergence
// is still decided by the NLP's own KKT residual, so an inexact step never
// lets an unconverged iterate pass. RTI steps take no inexact QP.
//
// Convergence: the NLP's KKT residual at the iterate, all absolute inf-norms
// with the current multipliers, at or below tol: the Lagrangian gradient
// (u_k, and x_k for k >= 1; x_0's row is satisfied by the free multiplier
// of x_0 = x0), the equalities, the bound violations and the bound
// complementarity max(lam_l (z - l), lam_u (u - z)) with negative bound
// multipliers counted as violations.
//
// RTI (real-time iterations, Diehl, Bock & Schloeder, "A real-time iteration
// scheme for nonlinear optimization in optimal feedback control", SIAM J.
// Control Optim. 43, 2005): Prepare() linearises and builds the QP at the
// given (shifted) guess without reading the measured state; Feedback() then
// sets dx_0 = x0 - x_0 and solves that one QP, taking the full step (status
// kRtiStep). Solve() without rti runs Prepare + Feedback + line search
// until converged.
//
// Statuses never throw: converged, iteration limit, wall-time limit, RTI
// step, QP infeasible, QP failure (the IPM's iteration limit or numerical
// failure), line-search failure, invalid input (a non-finite guess, or a
// non-finite model value or derivative). std::invalid_argument only for a
// programming error (wrong sizes, a transcription without the sqp
// capability (direct shooting), bad options).
//
// Everything is allocated in the constructor; an iteration allocates
// nothing (the QP solver neither), except with the exact Hessian for a
// stage size nx + nu other than the shipped plants' 3, 5, 8, 16 (the
// eigen-decomposition of a dynamic-size block allocates its workspace). Interval linearisations and
// merit evaluations run on `num_threads` IntervalWorkers (bit-identical results for any count).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "nmpc_sim/ocp/interval_workers.h"
#include "nmpc_sim/ocp/rk4_step.h"
#include "nmpc_sim/ocp/transcription.h"
#include "nmpc_sim/solvers/ipopt_solver.h"
#include "nmpc_sim/solvers/stagewise_qp.h"

namespace nmpc {

class CollocationSqp;

class SqpSolver {
 public:
  enum class Hessian { kExact, kGaussNewton };

  struct Options {
    /// Hessian approximation (see above).
    Hessian hessian = Hessian::kGaussNewton;
    /// SQP iterations (QP solves) per Solve.
    int max_iter = 50;
    /// Converged when the NLP KKT residual (absolute inf-norm) is at or below.
    double tol = 1e-8;
    /// Real-time iterations: one QP per sample, full step (NmpcController).
    bool rti = false;
    /// The stagewise QP's tolerance and iteration limit.
    double qp_tol = 1e-10;
    int qp_max_iter = 100;
    /// Wall-clock limit of each Solve, s, checked between iterations; 0 = none.
    double max_wall_time = 0.0;
    /// Armijo constant eta and the smallest step length tried.
    double armijo = 1e-4;
    double min_step = 1e-8;
    /// exact: smallest eigenvalue of each regularised stage block.
    double hessian_floor = 1e-8;
    /// Threads sharing the interval linearisations (1..IntervalWorkers::kMaxThreads).
    int num_threads = 1;
    bool IsValid(std::string* error) const;
  };

  enum class Status {
    kNotSolved,
    kConverged,
    kMaxIterations,
    kMaxWallTime,
    kRtiStep,
    kQpInfeasible,
    kQpFailure,
    kLineSearchFailure,
    kInvalidInput
  };

  struct Summary {
    Status status = Status::kNotSolved;
    bool success = false;               ///< kConverged or kRtiStep
    int iterations = 0;                 ///< SQP iterations (QP solves)
    int qp_iterations = 0;              ///< IPM iterations, summed over the QPs
    double objective = 0.0;             ///< J at the returned iterate
    double constraint_violation = 0.0;  ///< max |equality| at the returned iterate
    double bound_violation = 0.0;       ///< max bound violation at the returned iterate
    double kkt_residual = 0.0;          ///< at the last check (NaN for an RTI step: not evaluated)
    bool has_iterate = false;           ///< solution() is an iterate (finite)
    double solve_wall_s = 0.0;          ///< whole Solve (or Prepare + Feedback)
    double eval_wall_s = 0.0;           ///< in the model: linearisations and merit evaluations
    double prepare_wall_s = 0.0;        ///< RTI: Prepare
    double feedback_wall_s = 0.0;       ///< RTI: Feedback
    std::string message;                ///< failures: what happened
  };

  /// `transcription` must be a DirectTranscription or a HermiteSimpson, is
  /// not owned and must outlive the solver; its problem data (t0, x0, the
  /// references) are read at every solve. Throws std::invalid_argument.
  SqpSolver(Transcription* transcription, const Options& options);
  ~SqpSolver();
  SqpSolver(const SqpSolver&) = delete;
  SqpSolver& operator=(const SqpSolver&) = delete;

  /// Full SQP from z0 (projected into the bounds) with optional multipliers.
  Summary Solve(const Eigen::VectorXd& z0, const IpoptSolver::Multipliers* warm = nullptr);

  /// RTI preparation: linearise and build the QP at z0 (projected into the
  /// bounds except x_0) with optional multipliers; reads the transcription's
  /// t0 and references, not x0. Then Feedback() (after SetProblemData's x0).
  void Prepare(const Eigen::VectorXd& z0, const IpoptSolver::Multipliers* warm = nullptr);
  /// RTI feedback: one QP with dx_0 = x0 - x_0, full step.
  Summary Feedback();

  const Eigen::VectorXd& solution() const;
  const IpoptSolver::Multipliers& multipliers() const;
  const Options& options() const { return options_; }

 private:
  void Load(const Eigen::VectorXd& z0, const IpoptSolver::Multipliers* warm, bool pin_x0);
  bool Linearize();      // at z_, with pi_ for the exact Hessian
  bool BuildQp();        // from the linearisation; false if non-finite
  double KktResidual();  // at z_ with the current multipliers
  double Merit(const Eigen::VectorXd& z, double nu, double* objective, double* l1);
  void Measure(const Eigen::VectorXd& z, double* equality, double* bounds);
  void StoreMultipliers();  // stagewise -> Ipopt layout
  Summary Finish(Summary s, Status status, const char* message);

  Transcription* tr_;
  Options options_;
  std::unique_ptr<CollocationSqp> collocation_;  // hermite_simpson (collocation_sqp.h)
  int nx_, nu_, N_;
  bool terminal_ = false;
  int defect_row0_ = 0, terminal_row_ = -1;
  double w_ = 1.0;
  Eigen::MatrixXd Q_, QN_, R_;         // symmetric parts
  Eigen::VectorXd xl_, xu_, ul_, uu_;  // +-inf where absent
  std::unique_ptr<IntervalWorkers> workers_;
  std::vector<std::unique_ptr<PlantWorkspace>> workspaces_;  // one per workers_ slot
  std::vector<std::unique_ptr<Rk4Step>> steps_;

  // Per interval workspace.
  struct Interval {
    Eigen::VectorXd x, u, x_next, lambda, trial_next;
    Eigen::MatrixXd A, B, H;  // H: Hess of pi' Phi over [x; u]
    Eigen::MatrixXd block, tmp;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
    bool finite = true;
  };
  std::vector<Interval> work_;

  StagewiseQpDims dims_;
  StagewiseQp qp_;
  StagewiseQpSolution qp_sol_;
  std::unique_ptr<StagewiseQpSolver> qp_solver_;

  // Iterate and stagewise multipliers.
  Eigen::VectorXd z_, z_trial_, d_, zl_, zu_;
  Eigen::VectorXd ex_, eu_, gx_, gu_;  // scratch (nx / nu)
  Eigen::VectorXd xN_lo_, xN_hi_;      // x_N's bounds (terminal constraint intersected)
  bool prepared_ = false;
  Status prepare_status_ = Status::kNotSolved;
  double prepare_s_ = 0.0;
  std::vector<Eigen::VectorXd> pi_, lam_lx_, lam_ux_, lam_lu_, lam_uu_;
  Eigen::VectorXd lambda_x0_;
  IpoptSolver::Multipliers multipliers_;
  double nu_merit_ = 0.0;
  double eval_s_ = 0.0;
};

/// The inexact-QP rule above: a QP that ended with kNumericalFailure or
/// kMaxIterations still gives the SQP its step when its last iterate's KKT
/// residual is at most kInexactQpFactor times the NLP's (`nlp_kkt`).
constexpr double kInexactQpFactor = 1e-3;
bool InexactQpStepUsable(StagewiseQpSolution::Status status, const StagewiseQpSolution& qp,
                         double nlp_kkt);

const char* ToString(SqpSolver::Status status);
/// "exact" / "gauss_newton".
const char* HessianName(SqpSolver::Hessian hessian);
[[nodiscard]] bool ParseHessian(const std::string& name, SqpSolver::Hessian* hessian);

}  // namespace nmpc
