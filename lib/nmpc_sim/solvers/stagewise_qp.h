#pragma once
// StagewiseQpSolver: a primal-dual interior-point method for the stagewise
// (optimal-control) quadratic program, whose Newton systems are solved by a
// Riccati recursion.
//
// The problem, stages k = 0..N-1, v_k = [x_k; u_k] (nx + nu), terminal x_N:
//
//   min  sum_k  1/2 v_k' H_k v_k + h_k' v_k  +  1/2 x_N' Q_N x_N + q_N' x_N,
//        H_k = [Q_k S_k'; S_k R_k] (symmetric PSD),  h_k = [q_k; r_k],
//   s.t. x_{k+1} = A_k x_k + B_k u_k + b_k                 (multiplier pi_k)
//        x_0 = xbar                           (only with Dims::x0_fixed)
//        lx_k <= x_k <= ux_k  (k = 0..N),  lu_k <= u_k <= uu_k,
//        lg_k <= C_k x_k + D_k u_k <= ug_k   (ng rows; at k = N, ng_N rows of C_N x_N),
//
// any bound entry may be -inf / +inf (absent). With x0_fixed the bounds of
// x_0 are not constraints of the QP; xbar outside them is reported as
// infeasible. Writing every inequality of stage k as l_k <= G_k v_k <= u_k,
// G_k = [I; C_k D_k], the KKT conditions solved here are (Nocedal & Wright,
// Numerical Optimization, 2nd ed., ch. 16.6):
//
//   H_k v_k + h_k + [A_k B_k]' pi_k - [pi_{k-1}; 0] - G_k'(lam_l - lam_u) = 0,
//   G v - l - s_l = 0,  u - G v - s_u = 0,  s, lam >= 0,  s .* lam = 0,
//
// (pi_{-1} := the multiplier of x_0 = xbar, reported as `lambda_x0`; it is
// the gradient of the optimal value with respect to xbar). The iteration is
// Mehrotra's predictor-corrector (Mehrotra, "On the implementation of a
// primal-dual interior point method", SIAM J. Optim. 2, 1992): from the residuals, eliminating ds
// and dlam leaves, per IPM iteration, the equality-constrained stagewise QP
//
//   min sum 1/2 dv_k' (H_k + G_k' Sigma_k G_k + delta I) dv_k + g_k' dv_k
//   s.t. dx_{k+1} = A_k dx_k + B_k du_k + c_k     (c_k = dynamics residual),
//
// Sigma = lam_l ./ s_l + lam_u ./ s_u. It is solved by the backward Riccati
// recursion (Rao, Wright & Rawlings, "Application of interior-point methods
// to model predictive control", J. Optim. Theory Appl. 99, 1998):
//
//   P_N = Htilde_N,  Hbar_k = Htilde_k + [A B]' P_{k+1} [A B],
//   Rbar_k = Hbar_uu = L L' (Cholesky),  K_k = -Rbar^-1 Hbar_ux,
//   P_k = Hbar_xx - Hbar_xu Rbar^-1 Hbar_ux,
//
// factorised ONCE per IPM iteration and used for the two right-hand sides
// (affine predictor and corrector), each a backward vector sweep
// p_k = qbar_k + K_k' rbar_k and a forward substitution
// du_k = K_k dx_k + k_k, dx_{k+1} = A dx + B du + c, pi_k = P_{k+1} dx_{k+1} + p_{k+1}.
// [A B]' P [A B] is formed by blocks (the u-x block once); with x_0 fixed,
// stage 0 factors only Rbar (dx_0 = 0). On fixed-size blocks the products
// run column by column on register-held accumulators (no general GEMM).
// Cost O(N (nx + nu)^3) per iteration, as in HPIPM (Frison & Diehl, "HPIPM:
// a high-performance quadratic programming framework for model predictive
// control", IFAC 2020) and Fatrop (Vanroye, Sathya, De Schutter & Decre,
// "FATROP: a fast constrained optimal control problem solver for robot
// trajectory optimization and control", IROS 2023), which use the same
// recursion on their own fixed-size kernels.
//
// A singular (PSD) H_k is fine: Rbar is made PD by B'PB, by the barrier
// terms of bounded directions, and by the small primal regularisation delta
// (which changes only the step, not the solution: residuals are exact).
// Near convergence Sigma spans many orders of magnitude; if rounding makes
// a Cholesky fail, the factorisation is retried with Rbar's diagonal raised
// by a growing multiple (1e-12 .. 1e-4) of itself; only if that fails too is
// kNumericalFailure reported (never thrown). The centring target sigma mu is
// floored at tol / 10, so Sigma does not grow beyond what convergence needs.
//
// Convergence is absolute: every one of stationarity, dynamics residual,
// bound violation and max s_i lam_i at or below Options::tol.
//
// Everything is sized in the constructor (Dims); Solve allocates nothing
// (for nx = 12, nu = 4 a fixed-size kernel is used, otherwise dynamic-size
// Eigen matrices allocated once). Which bound entries exist is read from the
// data at every Solve (finite entries), so it may change between solves.
//
// Data with a NaN (anywhere) or an infinite matrix/vector/x0 entry is
// kInvalidInput, before iterating. Infeasibility: lower > upper, a lower
// bound +inf or an upper bound -inf, or xbar outside the bounds of x_0, is
// reported before iterating; otherwise a dual divergence (a multiplier
// above Options::infeasible_dual_limit while the primal residual is above
// tol) or a step length collapsing below 1e-12 with the primal residual
// above tol is reported as kInfeasible (a heuristic, as in every IPM).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace nmpc {

/// The structure of a stagewise QP: fixed at construction.
struct StagewiseQpDims {
  int nx = 0;            ///< states per stage (>= 1)
  int nu = 0;            ///< controls per stage (>= 1)
  int N = 0;             ///< intervals (>= 1): stages 0..N-1 with controls, terminal stage N
  int ng = 0;            ///< general constraint rows C_k x + D_k u at each stage 0..N-1
  int ng_N = 0;          ///< general constraint rows C_N x_N at the terminal stage
  bool x0_fixed = true;  ///< x_0 = xbar (MPC); false: x_0 is free within its bounds
  bool IsValid(std::string* error) const;
};

/// The data of one QP, sized from the dims (costs zero, bounds infinite, no
/// dynamics coupling). A caller fills it in place; nothing is resized.
struct StagewiseQp {
  StagewiseQp() = default;
  explicit StagewiseQp(const StagewiseQpDims& dims);

  std::vector<Eigen::MatrixXd> A, B;    ///< N each: nx x nx, nx x nu
  std::vector<Eigen::VectorXd> b;       ///< N: nx
  std::vector<Eigen::MatrixXd> Q;       ///< N + 1: nx x nx (Q[N] = terminal)
  std::vector<Eigen::MatrixXd> S;       ///< N: nu x nx (cross term u' S x)
  std::vector<Eigen::MatrixXd> R;       ///< N: nu x nu
  std::vector<Eigen::VectorXd> q;       ///< N + 1: nx
  std::vector<Eigen::VectorXd> r;       ///< N: nu
  std::vector<Eigen::VectorXd> lx, ux;  ///< N + 1: nx (+-inf = absent)
  std::vector<Eigen::VectorXd> lu, uu;  ///< N: nu
  std::vector<Eigen::MatrixXd> C;       ///< N + 1: ng x nx (C[N]: ng_N x nx)
  std::vector<Eigen::MatrixXd> D;       ///< N: ng x nu
  std::vector<Eigen::VectorXd> lg, ug;  ///< N + 1: ng (lg[N], ug[N]: ng_N)
  Eigen::VectorXd x0;                   ///< xbar (used with x0_fixed)

  /// True if every member has the sizes `dims` gives.
  bool HasShape(const StagewiseQpDims& dims, std::string* error) const;
};

/// Primal-dual solution (also the warm-start guess), sized from the dims.
/// Multiplier signs: every lam >= 0; the stationarity of x_k reads
/// Q x + S'u + q + A'pi_k - pi_{k-1} - lam_lx + lam_ux + C'(lam_ug - lam_lg) = 0.
struct StagewiseQpSolution {
  /// kInvalidInput: a NaN anywhere, or an infinite entry in the matrices,
  /// vectors or x0 (bounds may be +-inf); nothing was iterated.
  enum class Status {
    kNotSolved,
    kConverged,
    kMaxIterations,
    kInfeasible,
    kNumericalFailure,
    kInvalidInput
  };

  StagewiseQpSolution() = default;
  explicit StagewiseQpSolution(const StagewiseQpDims& dims);

  std::vector<Eigen::VectorXd> x;               ///< N + 1
  std::vector<Eigen::VectorXd> u;               ///< N
  std::vector<Eigen::VectorXd> pi;              ///< N: multipliers of the dynamics
  Eigen::VectorXd lambda_x0;                    ///< multiplier of x_0 = xbar (x0_fixed)
  std::vector<Eigen::VectorXd> lam_lx, lam_ux;  ///< N + 1 (stage 0 zero with x0_fixed)
  std::vector<Eigen::VectorXd> lam_lu, lam_uu;  ///< N
  std::vector<Eigen::VectorXd> lam_lg, lam_ug;  ///< N + 1

  Status status = Status::kNotSolved;
  const char* message = "";      ///< static text: why, for failures
  int iterations = 0;            ///< IPM iterations (Riccati factorisations)
  double kkt_residual = 0.0;     ///< max of the four below
  double stationarity = 0.0;     ///< inf-norm of the Lagrangian gradient
  double equality = 0.0;         ///< inf-norm of the dynamics residual
  double inequality = 0.0;       ///< inf-norm of the bound violation (max(0, l - Gv, Gv - u))
  double complementarity = 0.0;  ///< max s_i lam_i
  double objective = 0.0;
};

const char* ToString(StagewiseQpSolution::Status status);

class StagewiseQpSolver {
 public:
  struct Options {
    /// Converged when every KKT residual component (absolute, inf-norm) is below.
    double tol = 1e-9;
    /// IPM iterations per solve.
    int max_iter = 100;
    /// Cold start: slacks start at max(G v - l, sqrt(mu0)) and lam = sqrt(mu0)
    /// (so every s lam starts at mu0 or above).
    double mu0 = 1.0;
    /// Least fraction tau of the step to the boundary of s, lam >= 0
    /// (0 < tau < 1); each iteration uses max(tau, 1 - mu), mu the mean
    /// s_i lam_i (as Ipopt, Waechter & Biegler 2006), so the last steps go
    /// nearly all the way.
    double fraction_to_boundary = 0.995;
    /// Primal regularisation delta added to the Newton Hessian's diagonal.
    double regularization = 1e-10;
    /// A multiplier above this with the primal residual above tol: kInfeasible.
    double infeasible_dual_limit = 1e12;
    /// Warm start with duals: s and lam are floored at this.
    double warm_start_floor = 1e-4;
    bool IsValid(std::string* error) const;
  };

  enum class WarmStart {
    kCold,        ///< x = 0 (x_0 = xbar), u = 0, pi = 0
    kPrimal,      ///< x, u of the solution argument; duals cold
    kPrimalDual,  ///< x, u, pi and the bound multipliers of the solution argument
  };

  /// Throws std::invalid_argument if the dims or options are invalid.
  StagewiseQpSolver(const StagewiseQpDims& dims, const Options& options);
  ~StagewiseQpSolver();
  StagewiseQpSolver(const StagewiseQpSolver&) = delete;
  StagewiseQpSolver& operator=(const StagewiseQpSolver&) = delete;

  /// Solves `qp` into `*solution` (sized from the same dims; read as the
  /// guess for a warm start). Never throws for solver outcomes (they are the
  /// status); throws std::invalid_argument if qp or solution do not have the
  /// dims' shape (a programming error). Allocates nothing.
  StagewiseQpSolution::Status Solve(const StagewiseQp& qp, StagewiseQpSolution* solution,
                                    WarmStart warm = WarmStart::kCold);

  const StagewiseQpDims& dims() const { return dims_; }
  const Options& options() const { return options_; }
  /// True when the fixed-size (nx = 12, nu = 4) kernel is used.
  bool fixed_size_kernel() const;

  class Kernel;  // the IPM on one block-size type (stagewise_qp.cc)

 private:
  StagewiseQpDims dims_;
  Options options_;
  std::unique_ptr<Kernel> kernel_;
};

}  // namespace nmpc
