#pragma once
// Algebraic Riccati equations and zero-order-hold discretization.
//
// Continuous ARE (CARE), with cross term N (cost x'Qx + u'Ru + 2x'Nu):
//   A'S + SA - (SB + N) R^-1 (B'S + N') + Q = 0,   K = R^-1 (B'S + N'),
// whose stabilizing solution makes A - BK Hurwitz. With A~ = A - B R^-1 N',
// Q~ = Q - N R^-1 N' and G = B R^-1 B' it is A~'S + SA~ - SGS + Q~ = 0, whose
// Hamiltonian H = [A~ -G; -Q~ -A~'] has the stable invariant subspace
// range [I; S]. We compute W = sign(H) by the scaled Newton iteration
//   Z_0 = H,  Z_{k+1} = (c_k Z_k + (c_k Z_k)^-1) / 2,  c_k = |det Z_k|^(-1/2n)
// (determinant scaling; Byers 1987, Kenney & Laub 1995, after Roberts 1971 and
// Laub 1979's Hamiltonian formulation), stop with Higham's test for the
// quadratically convergent phase (Higham, Functions of Matrices, 2008,
// sec. 5.8): ||Z_{k+1} - Z_k||_1 <= (eta ||Z_{k+1}||_1 / ||Z_k^-1||_1)^(1/2),
// which bounds the relative error of Z_{k+1} by about eta because
// Z_{k+1} - W = Z_k^-1 (Z_k - W)^2 / 2. Then ker(W + I) = range [I; S] gives
// the overdetermined, consistent system [W12; W22 + I] S = -[W11 + I; W21]
// (Gardiner & Laub 1986), solved by column-pivoted QR; it is rank deficient
// exactly when no stabilizing solution exists.
//
// Discrete ARE (DARE), cost sum x'Qx + u'Ru + 2x'Nu, x+ = Ax + Bu:
//   A'SA - S - (A'SB + N)(R + B'SB)^-1 (B'SA + N') + Q = 0,
//   K = (R + B'SB)^-1 (B'SA + N'),
// i.e. S = A~' S (I + G S)^-1 A~ + Q~. Solved by the structure-preserving
// doubling algorithm SDA (Chu, Fan, Lin & Wang, Int. J. Control 77, 2004;
// Chu, Fan & Lin, Linear Algebra Appl. 396, 2005):
//   W_k = I + G_k H_k,  A_{k+1} = A_k W_k^-1 A_k,
//   G_{k+1} = G_k + A_k W_k^-1 G_k A_k',  H_{k+1} = H_k + A_k' H_k W_k^-1 A_k,
// from (A~, G, Q~); H_k -> S quadratically (error O(rho^(2^k)), rho the
// spectral radius of the closed loop), stop when
// ||H_{k+1} - H_k||_1 <= eta ||H_{k+1}||_1 (the next error is then O(eta^2)).
//
// Both solvers finish with Newton steps in correction form on the original
// equation (Kleinman 1968 for CARE: (A-BK)'D + D(A-BK) = -Res(S); Hewer 1971
// for DARE: Ac' D Ac - D = -Res(S)), each solved by complex-Schur
// Bartels-Stewart, kept only while the residual decreases, so the residual
// ends at rounding level. Every solution is checked: R must be positive
// definite (Cholesky), the closed loop must be stable (Hurwitz / Schur), and
// the relative residual below RiccatiOptions::max_residual; otherwise
// std::runtime_error with a message says which.
//
// Zero-order hold: with M = [A B; 0 0] dt, exp(M) = [Ad Bd; 0 I], i.e.
// Ad = e^{A dt}, Bd = int_0^dt e^{A s} ds B (Van Loan 1978), computed with
// Eigen's (unsupported) matrix exponential (scaling and squaring, Pade).

#include <string>

#include <Eigen/Core>

namespace nmpc {

struct RiccatiOptions {
  /// eta: relative accuracy asked of the sign-function / doubling iteration
  /// (see the stopping tests above).
  double tolerance = 1e-13;
  /// Iteration limit of the sign-function / doubling iteration (both
  /// converge quadratically; typical counts are 5-20).
  int max_iterations = 100;
  /// Newton refinement steps in correction form after the iteration
  /// (stopping early once the residual stops decreasing); 0 disables.
  int max_refinement_steps = 3;
  /// A solution whose relative residual (see *RiccatiResidual) exceeds this
  /// is reported as a failure (std::runtime_error).
  double max_residual = 1e-6;

  bool IsValid(std::string* error) const;
};

struct RiccatiSolution {
  Eigen::MatrixXd S;         ///< the stabilizing solution, symmetric n x n
  Eigen::MatrixXd K;         ///< the optimal gain, u = -K x, m x n
  double residual = 0.0;     ///< relative residual, see *RiccatiResidual
  int iterations = 0;        ///< sign-function / doubling iterations
  int refinement_steps = 0;  ///< accepted Newton refinement steps
};

/// Solves the CARE above. N may be empty (= 0). Throws std::invalid_argument
/// for inconsistent sizes or invalid options, std::runtime_error if R is not
/// positive definite or no stabilizing solution exists (e.g. (A, B) not
/// stabilizable, or Hamiltonian eigenvalues on the imaginary axis).
RiccatiSolution SolveContinuousAlgebraicRiccatiEquation(
    const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
    const Eigen::MatrixXd& R, const Eigen::MatrixXd& N = Eigen::MatrixXd(),
    const RiccatiOptions& options = RiccatiOptions());

/// Solves the DARE above; same conventions and errors as the CARE solver.
RiccatiSolution SolveDiscreteAlgebraicRiccatiEquation(
    const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
    const Eigen::MatrixXd& R, const Eigen::MatrixXd& N = Eigen::MatrixXd(),
    const RiccatiOptions& options = RiccatiOptions());

/// Relative CARE residual ||Res||_F / (||Q||_F + 2 ||A'S||_F + ||K'RK||_F)
/// with Res = A'S + SA - (SB + N) R^-1 (B'S + N') + Q (the denominator is the
/// sum of the terms' norms; 1 is used if it is 0). N may be empty.
double ContinuousRiccatiResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                 const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                 const Eigen::MatrixXd& N, const Eigen::MatrixXd& S);

/// Relative DARE residual ||Res||_F / (||Q||_F + ||S||_F + ||A'SA||_F +
/// ||(A'SB + N)(R + B'SB)^-1 (B'SA + N')||_F), Res as in the DARE above.
double DiscreteRiccatiResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                               const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                               const Eigen::MatrixXd& N, const Eigen::MatrixXd& S);

/// Zero-order-hold discretization of xdot = Ax + Bu with sample period dt > 0:
/// x_{k+1} = Ad x_k + Bd u_k (exact for u held constant over each period).
void DiscretizeZeroOrderHold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double dt,
                             Eigen::MatrixXd* Ad, Eigen::MatrixXd* Bd);

}  // namespace nmpc
