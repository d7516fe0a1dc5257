#include "nmpc_sim/lqr/riccati.h"

#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <unsupported/Eigen/MatrixFunctions>

namespace nmpc {
namespace {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;

constexpr double kEps = std::numeric_limits<double>::epsilon();

MatrixXd Symmetrized(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

// Sizes, symmetry and finiteness of the data; returns N (zeros if empty).
MatrixXd CheckRiccatiData(const char* which, const MatrixXd& A, const MatrixXd& B,
                          const MatrixXd& Q, const MatrixXd& R, const MatrixXd& N,
                          const RiccatiOptions& options) {
  std::string error;
  if (!options.IsValid(&error))
    throw std::invalid_argument(fmt::format("{}: invalid RiccatiOptions: {}", which, error));
  const Eigen::Index n = A.rows(), m = B.cols();
  if (A.cols() != n || n == 0)
    throw std::invalid_argument(
        fmt::format("{}: A must be square and non-empty, got {}x{}", which, A.rows(), A.cols()));
  if (B.rows() != n)
    throw std::invalid_argument(fmt::format("{}: B must have {} rows, got {}", which, n, B.rows()));
  if (Q.rows() != n || Q.cols() != n)
    throw std::invalid_argument(
        fmt::format("{}: Q must be {}x{}, got {}x{}", which, n, n, Q.rows(), Q.cols()));
  if (R.rows() != m || R.cols() != m)
    throw std::invalid_argument(
        fmt::format("{}: R must be {}x{}, got {}x{}", which, m, m, R.rows(), R.cols()));
  MatrixXd N_full = N.size() == 0 ? MatrixXd::Zero(n, m) : N;
  if (N_full.rows() != n || N_full.cols() != m)
    throw std::invalid_argument(
        fmt::format("{}: N must be {}x{} (or empty), got {}x{}", which, n, m, N.rows(), N.cols()));
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite() || !N_full.allFinite())
    throw std::invalid_argument(fmt::format("{}: A, B, Q, R and N must be finite", which));
  auto check_symmetric = [&](const MatrixXd& M, const char* name) {
    const double scale = std::max(1.0, M.cwiseAbs().maxCoeff());
    if ((M - M.transpose()).cwiseAbs().maxCoeff() > 1e-10 * scale)
      throw std::invalid_argument(fmt::format("{}: {} must be symmetric", which, name));
  };
  check_symmetric(Q, "Q");
  check_symmetric(R, "R");
  if (m > 0) {
    Eigen::LLT<MatrixXd> llt(Symmetrized(R));
    if (llt.info() != Eigen::Success)
      throw std::runtime_error(fmt::format("{}: R is not positive definite", which));
  }
  return N_full;
}

// Solves the continuous Lyapunov equation  F' X + X F = -C  (C symmetric)
// by complex-Schur Bartels-Stewart: F = U T U*, Y = U* X U solves
// T* Y + Y T = -U* C U column by column (lower-triangular solves with
// T* + T_jj I). Requires lambda_i(F)-bar + lambda_j(F) != 0 (F Hurwitz).
bool SolveContinuousLyapunov(const MatrixXd& F, const MatrixXd& C, MatrixXd* X) {
  const Eigen::Index n = F.rows();
  Eigen::ComplexSchur<MatrixXd> schur(F);
  if (schur.info() != Eigen::Success) return false;
  const MatrixXcd& T = schur.matrixT();
  const MatrixXcd& U = schur.matrixU();
  const MatrixXcd rhs = -(U.adjoint() * C.cast<std::complex<double>>() * U);
  const MatrixXcd Tstar = T.adjoint();
  MatrixXcd Y(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXcd b = rhs.col(j);
    if (j > 0) b -= Y.leftCols(j) * T.col(j).head(j);
    MatrixXcd L = Tstar;
    L.diagonal().array() += T(j, j);
    if ((L.diagonal().array().abs() == 0.0).any()) return false;
    Y.col(j) = L.triangularView<Eigen::Lower>().solve(b);
  }
  *X = Symmetrized((U * Y * U.adjoint()).real());
  return X->allFinite();
}

// Solves the Stein (discrete Lyapunov) equation  F' X F - X = -C by
// complex-Schur Bartels-Stewart: T* Y T - Y = -U* C U, column j from
// (T_jj T* - I) Y_j = rhs_j - T* sum_{k<j} Y_k T_kj. Requires
// conj(lambda_i) lambda_j != 1 (F Schur stable).
bool SolveDiscreteLyapunov(const MatrixXd& F, const MatrixXd& C, MatrixXd* X) {
  const Eigen::Index n = F.rows();
  Eigen::ComplexSchur<MatrixXd> schur(F);
  if (schur.info() != Eigen::Success) return false;
  const MatrixXcd& T = schur.matrixT();
  const MatrixXcd& U = schur.matrixU();
  const MatrixXcd rhs = -(U.adjoint() * C.cast<std::complex<double>>() * U);
  const MatrixXcd Tstar = T.adjoint();
  MatrixXcd Y(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXcd b = rhs.col(j);
    if (j > 0) b -= Tstar * (Y.leftCols(j) * T.col(j).head(j));
    MatrixXcd L = T(j, j) * Tstar;
    L.diagonal().array() -= 1.0;
    if ((L.diagonal().array().abs() == 0.0).any()) return false;
    Y.col(j) = L.triangularView<Eigen::Lower>().solve(b);
  }
  *X = Symmetrized((U * Y * U.adjoint()).real());
  return X->allFinite();
}

MatrixXd ContinuousGain(const MatrixXd& B, const MatrixXd& R, const MatrixXd& N,
                        const MatrixXd& S) {
  return Symmetrized(R).llt().solve(B.transpose() * S + N.transpose());
}

MatrixXd DiscreteGain(const MatrixXd& A, const MatrixXd& B, const MatrixXd& R, const MatrixXd& N,
                      const MatrixXd& S) {
  const MatrixXd M = Symmetrized(R + B.transpose() * S * B);
  return M.ldlt().solve(B.transpose() * S * A + N.transpose());
}

MatrixXd ContinuousResidualMatrix(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                                  const MatrixXd& R, const MatrixXd& N, const MatrixXd& S,
                                  double* denominator) {
  const MatrixXd K = ContinuousGain(B, R, N, S);
  const MatrixXd AtS = A.transpose() * S;
  const MatrixXd KtRK = K.transpose() * R * K;  // = (SB + N) R^-1 (B'S + N')
  if (denominator) *denominator = Q.norm() + 2.0 * AtS.norm() + KtRK.norm();
  return Symmetrized(AtS + AtS.transpose() - KtRK + Q);
}

MatrixXd DiscreteResidualMatrix(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                                const MatrixXd& R, const MatrixXd& N, const MatrixXd& S,
                                double* denominator) {
  const MatrixXd M = Symmetrized(R + B.transpose() * S * B);
  const MatrixXd L = A.transpose() * S * B + N;  // A'SB + N
  const MatrixXd correction = L * M.ldlt().solve(L.transpose());
  const MatrixXd AtSA = A.transpose() * S * A;
  if (denominator) *denominator = Q.norm() + S.norm() + AtSA.norm() + correction.norm();
  return Symmetrized(AtSA - S - correction + Q);
}

double RelativeNorm(const MatrixXd& residual, double denominator) {
  return residual.norm() / (denominator > 0.0 ? denominator : 1.0);
}

void CheckSolution(const char* which, const RiccatiSolution& solution, const MatrixXd& A,
                   const MatrixXd& B, bool discrete, const RiccatiOptions& options) {
  if (!solution.S.allFinite() || !solution.K.allFinite())
    throw std::runtime_error(
        fmt::format("{}: no stabilizing solution (non-finite result; is (A, B) stabilizable and "
                    "(Q, A) detectable?)",
                    which));
  const Eigen::VectorXcd eig = (A - B * solution.K).eigenvalues();
  if (discrete) {
    const double radius = eig.cwiseAbs().maxCoeff();
    if (!(radius < 1.0))
      throw std::runtime_error(fmt::format(
          "{}: no stabilizing solution: the closed loop A - BK has spectral radius {:.6g} "
          ">= 1 (is (A, B) stabilizable and (Q, A) detectable?)",
          which, radius));
  } else {
    const double abscissa = eig.real().maxCoeff();
    if (!(abscissa < 0.0))
      throw std::runtime_error(fmt::format(
          "{}: no stabilizing solution: the closed loop A - BK has an eigenvalue with real "
          "part {:.6g} >= 0 (is (A, B) stabilizable and (Q, A) detectable?)",
          which, abscissa));
  }
  if (!(solution.residual <= options.max_residual))
    throw std::runtime_error(
        fmt::format("{}: the solution's relative residual {:.3g} exceeds max_residual {:.3g} "
                    "(ill-conditioned problem?)",
                    which, solution.residual, options.max_residual));
}

}  // namespace

bool RiccatiOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(tolerance > 0.0 && tolerance < 1.0)) return fail("tolerance must be in (0, 1)");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (max_refinement_steps < 0) return fail("max_refinement_steps must be >= 0");
  if (!(max_residual > 0.0)) return fail("max_residual must be > 0");
  return true;
}

double ContinuousRiccatiResidual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                                 const MatrixXd& R, const MatrixXd& N, const MatrixXd& S) {
  const MatrixXd N_full = N.size() == 0 ? MatrixXd::Zero(A.rows(), B.cols()) : N;
  double denominator = 0.0;
  const MatrixXd residual = ContinuousResidualMatrix(A, B, Q, R, N_full, S, &denominator);
  return RelativeNorm(residual, denominator);
}

double DiscreteRiccatiResidual(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                               const MatrixXd& R, const MatrixXd& N, const MatrixXd& S) {
  const MatrixXd N_full = N.size() == 0 ? MatrixXd::Zero(A.rows(), B.cols()) : N;
  double denominator = 0.0;
  const MatrixXd residual = DiscreteResidualMatrix(A, B, Q, R, N_full, S, &denominator);
  return RelativeNorm(residual, denominator);
}

RiccatiSolution SolveContinuousAlgebraicRiccatiEquation(const MatrixXd& A, const MatrixXd& B,
                                                        const MatrixXd& Q, const MatrixXd& R,
                                                        const MatrixXd& N,
                                                        const RiccatiOptions& options) {
  static const char* kWhich = "CARE";
  const MatrixXd N_full = CheckRiccatiData(kWhich, A, B, Q, R, N, options);
  const Eigen::Index n = A.rows(), m = B.cols();
  const MatrixXd Rs = Symmetrized(R);
  const Eigen::LLT<MatrixXd> R_llt(Rs);
  // Remove the cross term: A~ = A - B R^-1 N', Q~ = Q - N R^-1 N', G = B R^-1 B'.
  MatrixXd At = A, Qt = Symmetrized(Q), G = MatrixXd::Zero(n, n);
  if (m > 0) {
    At -= B * R_llt.solve(N_full.transpose());
    Qt = Symmetrized(Qt - N_full * R_llt.solve(N_full.transpose()));
    G = Symmetrized(B * R_llt.solve(B.transpose()));
  }
  MatrixXd Z(2 * n, 2 * n);
  Z << At, -G, -Qt, -At.transpose();

  RiccatiSolution solution;
  bool converged = false;
  bool scaling = true;
  double previous_change = std::numeric_limits<double>::infinity();
  const double dimension = static_cast<double>(2 * n);
  for (int k = 0; k < options.max_iterations && !converged; ++k) {
    Eigen::PartialPivLU<MatrixXd> lu(Z);
    const double rcond = lu.rcond();
    if (!(rcond > 10.0 * kEps))
      throw std::runtime_error(fmt::format(
          "CARE: no stabilizing solution: the Hamiltonian matrix has eigenvalues on (or "
          "numerically at) the imaginary axis (reciprocal condition {:.3g} in the sign "
          "iteration); (A, B) must be stabilizable and (Q~, A~) detectable, with no "
          "uncontrollable or unobservable modes on the imaginary axis",
          rcond));
    const MatrixXd Zinv = lu.inverse();
    double c = 1.0;
    if (scaling) {
      // |det Z|^(-1/2n) from the LU factors, in logarithms to avoid overflow.
      const double log_det = lu.matrixLU().diagonal().array().abs().log().sum();
      c = std::exp(-log_det / dimension);
    }
    const MatrixXd Znext = 0.5 * (c * Z + Zinv / c);
    const double change = (Znext - Z).cwiseAbs().colwise().sum().maxCoeff();
    const double norm_next = Znext.cwiseAbs().colwise().sum().maxCoeff();
    const double norm_inv = Zinv.cwiseAbs().colwise().sum().maxCoeff();
    Z = Znext;
    solution.iterations = k + 1;
    if (!Z.allFinite()) break;
    // Scaling only helps far from convergence; switch it off once the
    // relative change is small so that the quadratic phase is pure Newton.
    if (change <= 1e-2 * norm_next) scaling = false;
    if (!scaling && change <= std::sqrt(options.tolerance * norm_next / norm_inv)) converged = true;
    // Stagnation in the unscaled (Newton) phase means rounding errors
    // dominate: Z is as accurate as it gets (the Newton refinement below and
    // the residual check take it from there).
    if (!scaling && change >= 0.5 * previous_change && change <= 1e-6 * norm_next) converged = true;
    previous_change = scaling ? std::numeric_limits<double>::infinity() : change;
  }
  if (!converged)
    throw std::runtime_error(fmt::format(
        "CARE: the matrix sign iteration did not converge in {} iterations (no stabilizing "
        "solution, or an ill-conditioned Hamiltonian)",
        options.max_iterations));

  // ker(W + I) = range [I; S]:  [W12; W22 + I] S = -[W11 + I; W21].
  MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + MatrixXd::Identity(n, n);
  rhs << Z.topLeftCorner(n, n) + MatrixXd::Identity(n, n), Z.bottomLeftCorner(n, n);
  Eigen::ColPivHouseholderQR<MatrixXd> qr(lhs);
  qr.setThreshold(1e3 * kEps * static_cast<double>(n));
  if (qr.rank() < n)
    throw std::runtime_error(
        "CARE: no stabilizing solution: the stable invariant subspace of the Hamiltonian is "
        "not a graph over the state (is (A, B) stabilizable?)");
  solution.S = Symmetrized(qr.solve(-rhs));
  solution.K = ContinuousGain(B, Rs, N_full, solution.S);

  // Kleinman-Newton refinement in correction form.
  double denominator = 0.0;
  MatrixXd residual = ContinuousResidualMatrix(A, B, Q, Rs, N_full, solution.S, &denominator);
  solution.residual = RelativeNorm(residual, denominator);
  for (int k = 0; k < options.max_refinement_steps && solution.residual > 0.0; ++k) {
    MatrixXd delta;
    if (!SolveContinuousLyapunov(A - B * solution.K, residual, &delta)) break;
    const MatrixXd S_new = Symmetrized(solution.S + delta);
    double denominator_new = 0.0;
    const MatrixXd residual_new =
        ContinuousResidualMatrix(A, B, Q, Rs, N_full, S_new, &denominator_new);
    const double relative_new = RelativeNorm(residual_new, denominator_new);
    if (!(relative_new < solution.residual)) break;
    solution.S = S_new;
    solution.K = ContinuousGain(B, Rs, N_full, S_new);
    residual = residual_new;
    solution.residual = relative_new;
    ++solution.refinement_steps;
  }
  CheckSolution(kWhich, solution, A, B, /*discrete=*/false, options);
  return solution;
}

RiccatiSolution SolveDiscreteAlgebraicRiccatiEquation(const MatrixXd& A, const MatrixXd& B,
                                                      const MatrixXd& Q, const MatrixXd& R,
                                                      const MatrixXd& N,
                                                      const RiccatiOptions& options) {
  static const char* kWhich = "DARE";
  const MatrixXd N_full = CheckRiccatiData(kWhich, A, B, Q, R, N, options);
  const Eigen::Index n = A.rows(), m = B.cols();
  const MatrixXd Rs = Symmetrized(R);
  const Eigen::LLT<MatrixXd> R_llt(Rs);
  MatrixXd Ak = A, Hk = Symmetrized(Q), Gk = MatrixXd::Zero(n, n);
  if (m > 0) {
    Ak -= B * R_llt.solve(N_full.transpose());
    Hk = Symmetrized(Hk - N_full * R_llt.solve(N_full.transpose()));
    Gk = Symmetrized(B * R_llt.solve(B.transpose()));
  }
  const MatrixXd I = MatrixXd::Identity(n, n);
  RiccatiSolution solution;
  bool converged = false;
  for (int k = 0; k < options.max_iterations && !converged; ++k) {
    Eigen::PartialPivLU<MatrixXd> lu(I + Gk * Hk);
    const double rcond = lu.rcond();
    if (!(rcond > 10.0 * kEps))
      throw std::runtime_error(fmt::format(
          "DARE: no stabilizing solution: I + G_k H_k became singular in the doubling "
          "iteration (reciprocal condition {:.3g}); (A, B) must be stabilizable and (Q~, A~) "
          "detectable, with no uncontrollable or unobservable modes on the unit circle",
          rcond));
    const MatrixXd WinvA = lu.solve(Ak);  // W^-1 A_k
    const MatrixXd WinvG = lu.solve(Gk);  // W^-1 G_k
    const MatrixXd H_next = Symmetrized(Hk + Ak.transpose() * Hk * WinvA);
    const MatrixXd G_next = Symmetrized(Gk + Ak * WinvG * Ak.transpose());
    const MatrixXd A_next = Ak * WinvA;
    const double change = (H_next - Hk).cwiseAbs().colwise().sum().maxCoeff();
    const double norm_next = H_next.cwiseAbs().colwise().sum().maxCoeff();
    Hk = H_next;
    Gk = G_next;
    Ak = A_next;
    solution.iterations = k + 1;
    if (!Hk.allFinite() || !Gk.allFinite() || !Ak.allFinite()) break;
    if (change <= options.tolerance * norm_next) converged = true;
  }
  if (!converged)
    throw std::runtime_error(fmt::format(
        "DARE: the doubling iteration did not converge in {} iterations (no stabilizing "
        "solution: is (A, B) stabilizable and (Q, A) detectable?)",
        options.max_iterations));
  solution.S = Hk;
  solution.K = DiscreteGain(A, B, Rs, N_full, solution.S);

  // Hewer-Newton refinement in correction form.
  double denominator = 0.0;
  MatrixXd residual = DiscreteResidualMatrix(A, B, Q, Rs, N_full, solution.S, &denominator);
  solution.residual = RelativeNorm(residual, denominator);
  for (int k = 0; k < options.max_refinement_steps && solution.residual > 0.0; ++k) {
    MatrixXd delta;
    if (!SolveDiscreteLyapunov(A - B * solution.K, residual, &delta)) break;
    const MatrixXd S_new = Symmetrized(solution.S + delta);
    double denominator_new = 0.0;
    const MatrixXd residual_new =
        DiscreteResidualMatrix(A, B, Q, Rs, N_full, S_new, &denominator_new);
    const double relative_new = RelativeNorm(residual_new, denominator_new);
    if (!(relative_new < solution.residual)) break;
    solution.S = S_new;
    solution.K = DiscreteGain(A, B, Rs, N_full, S_new);
    residual = residual_new;
    solution.residual = relative_new;
    ++solution.refinement_steps;
  }
  CheckSolution(kWhich, solution, A, B, /*discrete=*/true, options);
  return solution;
}

void DiscretizeZeroOrderHold(const MatrixXd& A, const MatrixXd& B, double dt, MatrixXd* Ad,
                             MatrixXd* Bd) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (A.cols() != n || B.rows() != n)
    throw std::invalid_argument(fmt::format(
        "DiscretizeZeroOrderHold: A must be square and B have as many rows; got A {}x{}, "
        "B {}x{}",
        A.rows(), A.cols(), B.rows(), B.cols()));
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument(
        fmt::format("DiscretizeZeroOrderHold: dt must be finite and > 0, got {}", dt));
  MatrixXd M = MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * dt;
  M.topRightCorner(n, m) = B * dt;
  const MatrixXd E = M.exp();
  *Ad = E.topLeftCorner(n, n);
  *Bd = E.topRightCorner(n, m);
}

}  // namespace nmpc
