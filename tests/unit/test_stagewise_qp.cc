// StagewiseQpSolver against independent computations: a dense KKT solve
// (Eigen LU on the full equality-constrained system) for equality-only
// problems, a brute-force enumeration of active sets on small bounded
// problems, and the KKT conditions evaluated here from the returned primal
// and dual variables (not from the solver's own residuals).
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "nmpc_sim/solvers/stagewise_qp.h"

// Counting malloc (Eigen allocates through std::malloc, not operator new):
// lets a test assert that Solve never touches the heap. It forwards to
// glibc's allocator; not under a sanitizer (ASan, TSan), which owns malloc.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define NMPC_QP_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define NMPC_QP_COUNT_MALLOC 0
#endif
#endif
#if !defined(NMPC_QP_COUNT_MALLOC) && defined(__GLIBC__)
#define NMPC_QP_COUNT_MALLOC 1
#include <atomic>
extern "C" void* __libc_malloc(std::size_t size);
// External linkage: test_sqp_solver.cc counts with it too.
std::atomic<long> g_qp_mallocs{0};
extern "C" void* malloc(std::size_t size) {
  g_qp_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

using nmpc::StagewiseQp;
using nmpc::StagewiseQpDims;
using nmpc::StagewiseQpSolution;
using nmpc::StagewiseQpSolver;
using Status = StagewiseQpSolution::Status;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::MatrixXd Random(std::mt19937& rng, int r, int c, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = scale * u(rng);
  return m;
}

// A random well-posed problem: non-expansive A, PD stage Hessians with a cross
// term, random linear terms and offsets.
StagewiseQp RandomQp(const StagewiseQpDims& d, unsigned seed) {
  std::mt19937 rng(seed);
  StagewiseQp qp(d);
  const int nv = d.nx + d.nu;
  for (int k = 0; k < d.N; ++k) {
    qp.A[k] =
        Eigen::MatrixXd::Identity(d.nx, d.nx) + Random(rng, d.nx, d.nx, 0.3 / std::sqrt(d.nx));
    const double norm = Eigen::JacobiSVD<Eigen::MatrixXd>(qp.A[k]).singularValues()[0];
    if (norm > 1.0) qp.A[k] /= norm;  // non-expansive: trajectories stay O(1)
    qp.B[k] = Random(rng, d.nx, d.nu);
    qp.b[k] = Random(rng, d.nx, 1, 0.1);
    const Eigen::MatrixXd M = Random(rng, nv, nv);
    const Eigen::MatrixXd H = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(nv, nv);
    qp.Q[k] = H.topLeftCorner(d.nx, d.nx);
    qp.S[k] = H.bottomLeftCorner(d.nu, d.nx);
    qp.R[k] = H.bottomRightCorner(d.nu, d.nu);
    qp.q[k] = Random(rng, d.nx, 1);
    qp.r[k] = Random(rng, d.nu, 1);
  }
  const Eigen::MatrixXd M = Random(rng, d.nx, d.nx);
  qp.Q[d.N] = M * M.transpose() + Eigen::MatrixXd::Identity(d.nx, d.nx);
  qp.q[d.N] = Random(rng, d.nx, 1);
  qp.x0 = Random(rng, d.nx, 1);
  return qp;
}

// Dense layout z = [x_0 .. x_N, u_0 .. u_{N-1}].
struct Dense {
  Eigen::MatrixXd H, E;
  Eigen::VectorXd h, e;
  int nx, nu, N;
  int Xi(int k) const { return k * nx; }
  int Ui(int k) const { return (N + 1) * nx + k * nu; }
};

Dense MakeDense(const StagewiseQp& qp, const StagewiseQpDims& d) {
  Dense D;
  D.nx = d.nx;
  D.nu = d.nu;
  D.N = d.N;
  const int n = (d.N + 1) * d.nx + d.N * d.nu;
  D.H = Eigen::MatrixXd::Zero(n, n);
  D.h = Eigen::VectorXd::Zero(n);
  const int neq = d.N * d.nx + (d.x0_fixed ? d.nx : 0);
  D.E = Eigen::MatrixXd::Zero(neq, n);
  D.e = Eigen::VectorXd::Zero(neq);
  for (int k = 0; k < d.N; ++k) {
    D.H.block(D.Xi(k), D.Xi(k), d.nx, d.nx) = qp.Q[k];
    D.H.block(D.Ui(k), D.Ui(k), d.nu, d.nu) = qp.R[k];
    D.H.block(D.Ui(k), D.Xi(k), d.nu, d.nx) = qp.S[k];
    D.H.block(D.Xi(k), D.Ui(k), d.nx, d.nu) = qp.S[k].transpose();
    D.h.segment(D.Xi(k), d.nx) = qp.q[k];
    D.h.segment(D.Ui(k), d.nu) = qp.r[k];
    // A x_k + B u_k - x_{k+1} = -b_k
    D.E.block(k * d.nx, D.Xi(k), d.nx, d.nx) = qp.A[k];
    D.E.block(k * d.nx, D.Ui(k), d.nx, d.nu) = qp.B[k];
    D.E.block(k * d.nx, D.Xi(k + 1), d.nx, d.nx) = -Eigen::MatrixXd::Identity(d.nx, d.nx);
    D.e.segment(k * d.nx, d.nx) = -qp.b[k];
  }
  D.H.block(D.Xi(d.N), D.Xi(d.N), d.nx, d.nx) = qp.Q[d.N];
  D.h.segment(D.Xi(d.N), d.nx) = qp.q[d.N];
  if (d.x0_fixed) {  // -x_0 = -xbar: its multiplier is lambda_x0
    D.E.block(d.N * d.nx, 0, d.nx, d.nx) = -Eigen::MatrixXd::Identity(d.nx, d.nx);
    D.e.segment(d.N * d.nx, d.nx) = -qp.x0;
  }
  return D;
}

// min 1/2 z'Hz + h'z s.t. E z = e, by an LU of the full KKT matrix; returns
// [z; y] with H z + h + E'y = 0.
Eigen::VectorXd SolveDenseKkt(const Eigen::MatrixXd& H, const Eigen::VectorXd& h,
                              const Eigen::MatrixXd& E, const Eigen::VectorXd& e) {
  const int n = H.rows(), m = E.rows();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = H;
  K.topRightCorner(n, m) = E.transpose();
  K.bottomLeftCorner(m, n) = E;
  Eigen::VectorXd rhs(n + m);
  rhs << -h, e;
  return K.fullPivLu().solve(rhs);
}

Eigen::VectorXd Stack(const StagewiseQpSolution& s, const Dense& D) {
  Eigen::VectorXd z((D.N + 1) * D.nx + D.N * D.nu);
  for (int k = 0; k <= D.N; ++k) z.segment(D.Xi(k), D.nx) = s.x[k];
  for (int k = 0; k < D.N; ++k) z.segment(D.Ui(k), D.nu) = s.u[k];
  return z;
}

double MaxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// The KKT conditions of the bounded problem (no general constraints),
// evaluated from the solution: stationarity, dynamics, bounds, sign of the
// multipliers and complementarity. Returns the largest violation.
double KktViolation(const StagewiseQp& qp, const StagewiseQpDims& d, const StagewiseQpSolution& s) {
  double worst = 0.0;
  auto upd = [&worst](double v) { worst = std::max(worst, std::abs(v)); };
  auto bounds = [&](const Eigen::VectorXd& v, const Eigen::VectorXd& lo, const Eigen::VectorXd& up,
                    const Eigen::VectorXd& ll, const Eigen::VectorXd& lu) {
    for (int i = 0; i < v.size(); ++i) {
      if (std::isfinite(lo[i])) {
        upd(std::max(0.0, lo[i] - v[i]));
        upd(std::min(0.0, ll[i]));
        upd(ll[i] * (v[i] - lo[i]));
      } else {
        upd(ll[i]);
      }
      if (std::isfinite(up[i])) {
        upd(std::max(0.0, v[i] - up[i]));
        upd(std::min(0.0, lu[i]));
        upd(lu[i] * (up[i] - v[i]));
      } else {
        upd(lu[i]);
      }
    }
  };
  for (int k = 0; k < d.N; ++k) {
    Eigen::VectorXd gx = qp.Q[k] * s.x[k] + qp.S[k].transpose() * s.u[k] + qp.q[k] +
                         qp.A[k].transpose() * s.pi[k] - s.lam_lx[k] + s.lam_ux[k];
    if (k > 0) gx -= s.pi[k - 1];
    else if (d.x0_fixed) gx -= s.lambda_x0;
    const Eigen::VectorXd gu = qp.S[k] * s.x[k] + qp.R[k] * s.u[k] + qp.r[k] +
                               qp.B[k].transpose() * s.pi[k] - s.lam_lu[k] + s.lam_uu[k];
    upd(MaxAbs(gx));
    upd(MaxAbs(gu));
    upd(MaxAbs(qp.A[k] * s.x[k] + qp.B[k] * s.u[k] + qp.b[k] - s.x[k + 1]));
    if (k > 0 || !d.x0_fixed) bounds(s.x[k], qp.lx[k], qp.ux[k], s.lam_lx[k], s.lam_ux[k]);
    bounds(s.u[k], qp.lu[k], qp.uu[k], s.lam_lu[k], s.lam_uu[k]);
  }
  upd(MaxAbs(qp.Q[d.N] * s.x[d.N] + qp.q[d.N] - s.pi[d.N - 1] - s.lam_lx[d.N] + s.lam_ux[d.N]));
  bounds(s.x[d.N], qp.lx[d.N], qp.ux[d.N], s.lam_lx[d.N], s.lam_ux[d.N]);
  if (d.x0_fixed) upd(MaxAbs(s.x[0] - qp.x0));
  return worst;
}

double Objective(const Dense& D, const Eigen::VectorXd& z) {
  return 0.5 * z.dot(D.H * z) + D.h.dot(z);
}

// Brute force over active sets of the control bounds (each u entry free, at
// its lower or at its upper bound): for a strictly convex QP the optimum is
// the feasible candidate of least objective.
Eigen::VectorXd BruteForce(const StagewiseQp& qp, const StagewiseQpDims& d, double* best_obj) {
  const Dense D = MakeDense(qp, d);
  const int nuu = d.N * d.nu;
  int combos = 1;
  for (int i = 0; i < nuu; ++i) combos *= 3;
  Eigen::VectorXd best;
  *best_obj = kInf;
  for (int c = 0; c < combos; ++c) {
    std::vector<int> which(nuu);
    int rest = c, nfix = 0;
    for (int i = 0; i < nuu; ++i) {
      which[i] = rest % 3;
      rest /= 3;
      nfix += which[i] != 0;
    }
    Eigen::MatrixXd E(D.E.rows() + nfix, D.E.cols());
    Eigen::VectorXd e(D.E.rows() + nfix);
    E.topRows(D.E.rows()) = D.E;
    e.head(D.E.rows()) = D.e;
    E.bottomRows(nfix).setZero();
    int row = D.E.rows();
    for (int i = 0; i < nuu; ++i) {
      if (!which[i]) continue;
      const int k = i / d.nu, j = i % d.nu;
      E(row, D.Ui(k) + j) = 1.0;
      e[row] = which[i] == 1 ? qp.lu[k][j] : qp.uu[k][j];
      ++row;
    }
    const Eigen::VectorXd z = SolveDenseKkt(D.H, D.h, E, e).head(D.H.rows());
    bool feasible = true;
    for (int k = 0; k < d.N; ++k)
      for (int j = 0; j < d.nu; ++j) {
        const double u = z[D.Ui(k) + j];
        feasible = feasible && u >= qp.lu[k][j] - 1e-9 && u <= qp.uu[k][j] + 1e-9;
      }
    if (!feasible) continue;
    const double obj = Objective(D, z);
    if (obj < *best_obj) {
      *best_obj = obj;
      best = z;
    }
  }
  return best;
}

}  // namespace

TEST_CASE("stagewise QP without bounds matches a dense KKT solve", "[qp]") {
  struct Size {
    int nx, nu, N;
  };
  for (const Size sz :
       {Size{1, 1, 1}, Size{2, 1, 3}, Size{3, 2, 8}, Size{5, 3, 15}, Size{12, 4, 10}}) {
    for (const bool fixed : {true, false}) {
      StagewiseQpDims d;
      d.nx = sz.nx;
      d.nu = sz.nu;
      d.N = sz.N;
      d.x0_fixed = fixed;
      const StagewiseQp qp = RandomQp(d, 17u * sz.nx + sz.N + (fixed ? 0 : 1000));
      StagewiseQpSolver::Options o;
      o.tol = 1e-12;  // one more Newton step removes the regularisation's trace
      StagewiseQpSolver solver(d, o);
      StagewiseQpSolution sol(d);
      INFO("nx " << d.nx << " nu " << d.nu << " N " << d.N << " x0_fixed " << fixed);
      REQUIRE(solver.Solve(qp, &sol) == Status::kConverged);
      CHECK(solver.fixed_size_kernel() == (d.nx == 12 && d.nu == 4));
      const Dense D = MakeDense(qp, d);
      const Eigen::VectorXd zy = SolveDenseKkt(D.H, D.h, D.E, D.e);
      const Eigen::VectorXd z = zy.head(D.H.rows());
      const double scale = std::max(1.0, MaxAbs(z));
      CHECK(MaxAbs(Stack(sol, D) - z) <= 1e-10 * scale);
      for (int k = 0; k < d.N; ++k)
        CHECK(MaxAbs(sol.pi[k] - zy.segment(D.H.rows() + k * d.nx, d.nx)) <=
              1e-9 * std::max(1.0, MaxAbs(zy)));
      if (fixed)
        CHECK(MaxAbs(sol.lambda_x0 - zy.segment(D.H.rows() + d.N * d.nx, d.nx)) <=
              1e-9 * std::max(1.0, MaxAbs(zy)));
      CHECK(std::abs(sol.objective - Objective(D, z)) <=
            1e-9 * std::max(1.0, std::abs(sol.objective)));
      CHECK(sol.iterations <= 3);  // a Newton step on an equality QP is exact
    }
  }
}

TEST_CASE("stagewise QP with a singular Hessian block matches a dense KKT solve", "[qp]") {
  StagewiseQpDims d;
  d.nx = 3;
  d.nu = 2;
  d.N = 6;
  StagewiseQp qp = RandomQp(d, 5);
  for (int k = 0; k < d.N; ++k) {  // no state cost on the path: Q = 0, S = 0
    qp.Q[k].setZero();
    qp.S[k].setZero();
  }
  StagewiseQpSolver solver(d, {});
  StagewiseQpSolution sol(d);
  REQUIRE(solver.Solve(qp, &sol) == Status::kConverged);
  const Dense D = MakeDense(qp, d);
  const Eigen::VectorXd z = SolveDenseKkt(D.H, D.h, D.E, D.e).head(D.H.rows());
  CHECK(MaxAbs(Stack(sol, D) - z) <= 1e-9 * std::max(1.0, MaxAbs(z)));
}

TEST_CASE("stagewise QP with active control bounds matches a brute-force active-set search",
          "[qp]") {
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    StagewiseQpDims d;
    d.nx = 2;
    d.nu = 1;
    d.N = 5;
    StagewiseQp qp = RandomQp(d, seed);
    for (int k = 0; k < d.N; ++k) {
      qp.r[k] *= 20.0;  // push the unconstrained optimum against the bounds
      qp.lu[k].setConstant(-0.3);
      qp.uu[k].setConstant(0.4);
    }
    StagewiseQpSolver solver(d, {});
    StagewiseQpSolution sol(d);
    INFO("seed " << seed);
    REQUIRE(solver.Solve(qp, &sol) == Status::kConverged);
    double best = 0.0;
    const Eigen::VectorXd z = BruteForce(qp, d, &best);
    REQUIRE(z.size() > 0);
    const Dense D = MakeDense(qp, d);
    CHECK(MaxAbs(Stack(sol, D) - z) <= 1e-6);
    CHECK(std::abs(sol.objective - best) <= 1e-7 * std::max(1.0, std::abs(best)));
    CHECK(KktViolation(qp, d, sol) <= 1e-7);
    int active = 0;
    for (int k = 0; k < d.N; ++k)
      active +=
          std::abs(z[D.Ui(k)] - qp.lu[k][0]) < 1e-9 || std::abs(z[D.Ui(k)] - qp.uu[k][0]) < 1e-9;
    if (seed == 1u) CHECK(active > 0);  // the test exercises active bounds
  }
}

TEST_CASE("stagewise QP with state and control bounds satisfies the KKT conditions", "[qp]") {
  struct Size {
    int nx, nu, N;
  };
  for (const Size sz : {Size{2, 1, 4}, Size{4, 2, 10}, Size{12, 4, 20}, Size{6, 3, 40}}) {
    for (const bool fixed : {true, false}) {
      StagewiseQpDims d;
      d.nx = sz.nx;
      d.nu = sz.nu;
      d.N = sz.N;
      d.x0_fixed = fixed;
      StagewiseQp qp = RandomQp(d, 31u * sz.N + sz.nx + fixed);
      // Bounds around the trajectory of u = 0 (so the problem is feasible
      // with an interior), tight enough to be active.
      Eigen::VectorXd x = qp.x0;
      for (int k = 0; k <= d.N; ++k) {
        qp.lx[k] = x.array() - 0.3;
        qp.ux[k] = x.array() + 0.3;
        if (k < d.N) x = qp.A[k] * x + qp.b[k];
        qp.q[k] *= 10.0;
        if (k < d.N) {
          qp.lu[k].setConstant(-0.5);
          qp.uu[k].setConstant(0.5);
          qp.r[k] *= 10.0;
        }
      }
      qp.ux[d.N][0] = kInf;  // one-sided and absent bounds too
      qp.lu[0][0] = -kInf;
      StagewiseQpSolver solver(d, {});
      StagewiseQpSolution sol(d);
      INFO("nx " << d.nx << " nu " << d.nu << " N " << d.N << " x0_fixed " << fixed);
      const Status st = solver.Solve(qp, &sol);
      INFO(nmpc::ToString(st) << ": " << sol.message << " after " << sol.iterations << " kkt "
                              << sol.kkt_residual);
      REQUIRE(st == Status::kConverged);
      CHECK(sol.iterations < 50);
      CHECK(KktViolation(qp, d, sol) <= 1e-7);
      // Infeasible start: a primal guess far outside the bounds converges
      // to the same point.
      StagewiseQpSolution warm(d);
      for (auto& x : warm.x) x.setConstant(50.0);
      for (auto& u : warm.u) u.setConstant(-50.0);
      REQUIRE(solver.Solve(qp, &warm, StagewiseQpSolver::WarmStart::kPrimal) == Status::kConverged);
      CHECK(KktViolation(qp, d, warm) <= 1e-7);
      double diff = 0.0;
      for (int k = 0; k <= d.N; ++k) diff = std::max(diff, MaxAbs(warm.x[k] - sol.x[k]));
      CHECK(diff <= 1e-6);
      // Primal-dual warm start from the solution: converges at once.
      REQUIRE(solver.Solve(qp, &sol, StagewiseQpSolver::WarmStart::kPrimalDual) ==
              Status::kConverged);
      CHECK(KktViolation(qp, d, sol) <= 1e-7);
    }
  }
}

TEST_CASE("stagewise QP reports infeasible problems without throwing or hanging", "[qp]") {
  StagewiseQpDims d;
  d.nx = 1;
  d.nu = 1;
  d.N = 3;
  StagewiseQp qp(d);
  for (int k = 0; k < d.N; ++k) {
    qp.A[k].setIdentity();
    qp.B[k].setIdentity();
    qp.R[k].setIdentity();
    qp.lu[k].setConstant(-1.0);
    qp.uu[k].setConstant(1.0);
  }
  qp.Q[d.N].setIdentity();
  qp.x0.setZero();
  qp.lx[d.N].setConstant(10.0);  // x_3 = u_0 + u_1 + u_2 <= 3 cannot reach 10
  StagewiseQpSolver::Options o;
  o.max_iter = 200;
  StagewiseQpSolver solver(d, o);
  StagewiseQpSolution sol(d);
  const Status st = solver.Solve(qp, &sol);
  INFO(nmpc::ToString(st) << ": " << sol.message << " after " << sol.iterations);
  CHECK((st == Status::kInfeasible || st == Status::kMaxIterations));
  CHECK(st == Status::kInfeasible);
  CHECK(sol.iterations <= o.max_iter);
  CHECK(std::string(sol.message).size() > 0);

  // The iteration limit is honoured.
  o.max_iter = 3;
  StagewiseQpSolver limited(d, o);
  const Status st3 = limited.Solve(qp, &sol);
  CHECK(st3 != Status::kConverged);
  CHECK(sol.iterations <= 3);

  // Crossed bounds and x0 outside its bounds: reported before iterating.
  StagewiseQp crossed = qp;
  crossed.lx[d.N].setConstant(-kInf);
  crossed.lu[1].setConstant(2.0);
  CHECK(solver.Solve(crossed, &sol) == Status::kInfeasible);
  CHECK(sol.iterations == 0);
  CHECK(std::string(sol.message).find("lower bound exceeds") != std::string::npos);
  StagewiseQp outside = qp;
  outside.lx[d.N].setConstant(-kInf);
  outside.lx[0].setConstant(1.0);
  CHECK(solver.Solve(outside, &sol) == Status::kInfeasible);
  CHECK(std::string(sol.message).find("initial state") != std::string::npos);
  // The same data with bounds that admit a solution converges (the
  // statuses above are about the data, not the solver's state).
  StagewiseQp fine = qp;
  fine.lx[d.N].setConstant(2.0);
  CHECK(solver.Solve(fine, &sol) == Status::kConverged);
  CHECK(sol.x[d.N][0] == Approx(2.0).margin(1e-8));
}

TEST_CASE("stagewise QP rejects non-finite data with a clear status", "[qp]") {
  StagewiseQpDims d;
  d.nx = 2;
  d.nu = 1;
  d.N = 4;
  const StagewiseQp good = RandomQp(d, 9);
  StagewiseQpSolver solver(d, {});
  StagewiseQpSolution sol(d);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  StagewiseQp a = good;
  a.A[2](1, 0) = nan;
  CHECK(solver.Solve(a, &sol) == Status::kInvalidInput);
  CHECK(std::string(sol.message).find("NaN or infinite") != std::string::npos);
  StagewiseQp q = good;
  q.q[d.N][1] = kInf;
  CHECK(solver.Solve(q, &sol) == Status::kInvalidInput);
  StagewiseQp x0 = good;
  x0.x0[0] = nan;
  CHECK(solver.Solve(x0, &sol) == Status::kInvalidInput);
  StagewiseQp bound = good;
  bound.uu[1][0] = nan;
  CHECK(solver.Solve(bound, &sol) == Status::kInvalidInput);
  CHECK(std::string(sol.message).find("NaN") != std::string::npos);
  CHECK(solver.Solve(good, &sol) == Status::kConverged);

  // Wrong shapes and invalid dims/options are programming errors: thrown.
  StagewiseQp shape = good;
  shape.B[1].resize(2, 2);
  CHECK_THROWS_WITH(solver.Solve(shape, &sol), Catch::Contains("member B"));
  StagewiseQpDims bad = d;
  bad.N = 0;
  CHECK_THROWS_WITH(StagewiseQpSolver(bad, {}), Catch::Contains("N must be >= 1"));
  StagewiseQpSolver::Options o;
  o.tol = nan;
  CHECK_THROWS_WITH(StagewiseQpSolver(d, o), Catch::Contains("tol must be > 0"));
}

#if NMPC_QP_COUNT_MALLOC
TEST_CASE("stagewise QP Solve allocates nothing after construction", "[qp]") {
  for (const int nx : {12, 5}) {  // the fixed-size kernel and the dynamic one
    StagewiseQpDims d;
    d.nx = nx;
    d.nu = nx == 12 ? 4 : 2;
    d.N = 15;
    d.ng = 0;
    StagewiseQp qp = RandomQp(d, 77);
    for (int k = 0; k < d.N; ++k) {
      qp.lu[k].setConstant(-0.5);
      qp.uu[k].setConstant(0.5);
      qp.r[k] *= 10.0;
    }
    StagewiseQpSolver solver(d, {});
    StagewiseQpSolution sol(d);
    REQUIRE(solver.Solve(qp, &sol) == Status::kConverged);  // warm-up
    // The counter sees this very allocation: it is live.
    const long probe = g_qp_mallocs.load();
    void* p = std::malloc(8);
    CHECK(g_qp_mallocs.load() == probe + 1);
    std::free(p);
    const long before = g_qp_mallocs.load();
    const Status cold = solver.Solve(qp, &sol);
    const Status warm = solver.Solve(qp, &sol, StagewiseQpSolver::WarmStart::kPrimalDual);
    const long after = g_qp_mallocs.load();
    INFO("nx " << nx << " mallocs " << (after - before));
    CHECK(cold == Status::kConverged);
    CHECK(warm == Status::kConverged);
    CHECK(after == before);
  }
}
#endif

TEST_CASE("stagewise QP general constraints give the solution of the same bounds as boxes",
          "[qp]") {
  // The bounds of u_k and x_N written once as boxes and once as general rows
  // (D = I, C_N = I): the same QP, so the same solution and multipliers.
  StagewiseQpDims box;
  box.nx = 3;
  box.nu = 2;
  box.N = 8;
  StagewiseQpDims gen = box;
  gen.ng = box.nu;
  gen.ng_N = box.nx;
  const StagewiseQp base = RandomQp(box, 123);
  StagewiseQp qb = base;
  StagewiseQp qg(gen);
  qg.A = base.A;
  qg.B = base.B;
  qg.b = base.b;
  qg.Q = base.Q;
  qg.S = base.S;
  qg.R = base.R;
  qg.q = base.q;
  qg.r = base.r;
  qg.x0 = base.x0;
  for (int k = 0; k < box.N; ++k) {
    qb.r[k] *= 10.0;
    qg.r[k] = qb.r[k];
    qb.lu[k].setConstant(-0.2);
    qb.uu[k].setConstant(0.3);
    qg.D[k].setIdentity();
    qg.lg[k] = qb.lu[k];
    qg.ug[k] = qb.uu[k];
  }
  qb.q[box.N] *= 10.0;
  qg.q[box.N] = qb.q[box.N];
  qb.lx[box.N].setConstant(-0.1);
  qb.ux[box.N].setConstant(0.1);
  qg.C[box.N].setIdentity();
  qg.lg[box.N] = qb.lx[box.N];
  qg.ug[box.N] = qb.ux[box.N];
  StagewiseQpSolver sb(box, {}), sg(gen, {});
  StagewiseQpSolution xb(box), xg(gen);
  REQUIRE(sb.Solve(qb, &xb) == Status::kConverged);
  REQUIRE(sg.Solve(qg, &xg) == Status::kConverged);
  REQUIRE(KktViolation(qb, box, xb) <= 1e-7);
  int active = 0;
  for (int k = 0; k < box.N; ++k) {
    CHECK(MaxAbs(xb.u[k] - xg.u[k]) <= 1e-6);
    CHECK(MaxAbs(xb.lam_lu[k] - xg.lam_lg[k]) <= 1e-6);
    CHECK(MaxAbs(xb.lam_uu[k] - xg.lam_ug[k]) <= 1e-6);
    CHECK(MaxAbs(xb.pi[k] - xg.pi[k]) <= 1e-6);
    active += (xb.lam_lu[k].array() > 1e-3).count() + (xb.lam_uu[k].array() > 1e-3).count();
  }
  CHECK(active > 0);
  CHECK(MaxAbs(xb.x[box.N] - xg.x[box.N]) <= 1e-6);
  CHECK(MaxAbs(xb.lam_lx[box.N] - xg.lam_lg[box.N]) <= 1e-6);
  CHECK(MaxAbs(xb.lam_ux[box.N] - xg.lam_ug[box.N]) <= 1e-6);
  CHECK(xg.objective == Approx(xb.objective).epsilon(1e-8));
}

namespace {

// The dense KKT solve of a bounded QP on a given active set: each bound the
// solution's multipliers mark active (lam > threshold) is imposed as an
// equality. For a solution with strict complementarity this is the QP's
// solution, computed independently of the interior-point iterates.
Eigen::VectorXd ActiveSetKkt(const StagewiseQp& qp, const StagewiseQpDims& d,
                             const StagewiseQpSolution& s, int* num_active) {
  const Dense D = MakeDense(qp, d);
  std::vector<std::pair<int, double>> fixed;  // (dense index, value)
  auto mark = [&](int at, const Eigen::VectorXd& lo, const Eigen::VectorXd& up,
                  const Eigen::VectorXd& ll, const Eigen::VectorXd& lu) {
    for (int i = 0; i < lo.size(); ++i) {
      if (ll[i] > 1e-6) fixed.emplace_back(at + i, lo[i]);
      else if (lu[i] > 1e-6) fixed.emplace_back(at + i, up[i]);
    }
  };
  for (int k = 0; k <= d.N; ++k) {
    if (k > 0 || !d.x0_fixed) mark(D.Xi(k), qp.lx[k], qp.ux[k], s.lam_lx[k], s.lam_ux[k]);
    if (k < d.N) mark(D.Ui(k), qp.lu[k], qp.uu[k], s.lam_lu[k], s.lam_uu[k]);
  }
  *num_active = static_cast<int>(fixed.size());
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(D.E.rows() + fixed.size(), D.E.cols());
  Eigen::VectorXd e(E.rows());
  E.topRows(D.E.rows()) = D.E;
  e.head(D.E.rows()) = D.e;
  for (size_t i = 0; i < fixed.size(); ++i) {
    E(D.E.rows() + i, fixed[i].first) = 1.0;
    e[D.E.rows() + i] = fixed[i].second;
  }
  return SolveDenseKkt(D.H, D.h, E, e).head(D.H.rows());
}

// Bounds around the u = 0 trajectory (feasible with an interior), tight
// enough that many are active at the solution.
void AddBounds(StagewiseQp* qp, const StagewiseQpDims& d) {
  Eigen::VectorXd x = qp->x0;
  for (int k = 0; k <= d.N; ++k) {
    qp->lx[k] = x.array() - 0.3;
    qp->ux[k] = x.array() + 0.3;
    qp->q[k] *= 10.0;
    if (k < d.N) {
      x = qp->A[k] * x + qp->b[k];
      qp->lu[k].setConstant(-0.5);
      qp->uu[k].setConstant(0.5);
      qp->r[k] *= 10.0;
    }
  }
}

}  // namespace

TEST_CASE("random stagewise QPs with active bounds match a dense KKT solve on their active set",
          "[qp]") {
  struct Size {
    int nx, nu, N;
  };
  int tried = 0;
  for (const Size sz : {Size{2, 1, 6}, Size{4, 2, 10}, Size{12, 4, 10}, Size{5, 3, 20}}) {
    for (const unsigned seed : {1u, 2u, 3u}) {
      StagewiseQpDims d;
      d.nx = sz.nx;
      d.nu = sz.nu;
      d.N = sz.N;
      d.x0_fixed = seed != 2u;
      StagewiseQp qp = RandomQp(d, 1000u * seed + 7u * sz.nx + sz.N);
      AddBounds(&qp, d);
      StagewiseQpSolver::Options o;
      o.tol = 1e-12;
      StagewiseQpSolver solver(d, o);
      StagewiseQpSolution sol(d);
      INFO("nx " << d.nx << " nu " << d.nu << " N " << d.N << " seed " << seed);
      const Status st = solver.Solve(qp, &sol);
      INFO(nmpc::ToString(st) << ": " << sol.message << " kkt " << sol.kkt_residual);
      REQUIRE(st == Status::kConverged);
      int active = 0;
      const Eigen::VectorXd z = ActiveSetKkt(qp, d, sol, &active);
      CHECK(active > 0);
      const Dense D = MakeDense(qp, d);
      CHECK(MaxAbs(Stack(sol, D) - z) <= 1e-9 * std::max(1.0, MaxAbs(z)));
      CHECK(KktViolation(qp, d, sol) <= 1e-9);
      ++tried;
    }
  }
  CHECK(tried == 12);
}

TEST_CASE("stagewise QP with rank-deficient control Hessians is solved through its bounds",
          "[qp]") {
  // R = 0 and S = 0 at every other stage, R of rank 1 at the others: the
  // cost is linear in those controls, whose bounds make the problem well
  // posed (they end up at a bound or where the dynamics price them).
  StagewiseQpDims d;
  d.nx = 4;
  d.nu = 2;
  d.N = 8;
  StagewiseQp qp = RandomQp(d, 41);
  for (int k = 0; k < d.N; ++k) {
    qp.S[k].setZero();
    if (k % 2 == 0) {
      qp.R[k].setZero();
    } else {
      const Eigen::Vector2d g(1.0, -2.0);
      qp.R[k] = g * g.transpose();  // rank 1
    }
    qp.r[k] *= 20.0;  // a linear cost that pushes the flat directions to their bounds
    qp.lu[k].setConstant(-1.0);
    qp.uu[k].setConstant(1.0);
  }
  StagewiseQpSolver::Options o;
  o.tol = 1e-12;
  StagewiseQpSolver solver(d, o);
  StagewiseQpSolution sol(d);
  const Status st = solver.Solve(qp, &sol);
  INFO(nmpc::ToString(st) << ": " << sol.message << " kkt " << sol.kkt_residual);
  REQUIRE(st == Status::kConverged);
  CHECK(KktViolation(qp, d, sol) <= 1e-9);
  int active = 0;
  const Eigen::VectorXd z = ActiveSetKkt(qp, d, sol, &active);
  CHECK(active > 0);
  const Dense D = MakeDense(qp, d);
  CHECK(MaxAbs(Stack(sol, D) - z) <= 1e-8 * std::max(1.0, MaxAbs(z)));
}

TEST_CASE("stagewise QP unbounded below (singular Hessian, no bounds) is reported, not thrown",
          "[qp]") {
  // No cost curvature on u_1, a linear cost on it and no bound: the
  // objective decreases without limit along u_1 (its effect on the state
  // is cancelled by nothing: x has no cost either). Not a converged status.
  StagewiseQpDims d;
  d.nx = 2;
  d.nu = 1;
  d.N = 3;
  StagewiseQp qp(d);
  for (int k = 0; k < d.N; ++k) {
    qp.A[k].setIdentity();
    qp.B[k].setOnes();
    qp.r[k].setConstant(1.0);
  }
  qp.x0.setZero();
  StagewiseQpSolver::Options o;
  o.max_iter = 50;
  StagewiseQpSolver solver(d, o);
  StagewiseQpSolution sol(d);
  Status st = Status::kNotSolved;
  REQUIRE_NOTHROW(st = solver.Solve(qp, &sol));
  INFO(nmpc::ToString(st) << ": " << sol.message << " after " << sol.iterations);
  CHECK(st != Status::kConverged);
  CHECK(st != Status::kNotSolved);
  CHECK(std::string(sol.message).size() > 0);
  CHECK(sol.iterations <= o.max_iter);
  // The same problem with the controls bounded is well posed: u = lower bound.
  for (int k = 0; k < d.N; ++k) {
    qp.lu[k].setConstant(-2.0);
    qp.uu[k].setConstant(2.0);
  }
  REQUIRE(solver.Solve(qp, &sol) == Status::kConverged);
  for (int k = 0; k < d.N; ++k) CHECK(sol.u[k][0] == Approx(-2.0).margin(1e-7));
}
