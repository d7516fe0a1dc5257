// StagewiseQpSolver: time per QP solve (cold start) at the quadcopter's
// sizes, nx = 12, nu = 4, against the horizon N = 10 .. 320. The QP is a
// random well-posed one (non-expansive A, positive definite stage Hessians
// with cross terms) with box bounds on every state and control, tight
// enough that some are active at the solution; the same seed for every N.
// Counters: IPM iterations per solve and the time per iteration.
//
//   ./bench_stagewise_qp [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
#include <cmath>
#include <random>
#include <stdexcept>

#include <benchmark/benchmark.h>
#include <Eigen/Dense>

#include "nmpc_sim/solvers/stagewise_qp.h"

namespace {

using nmpc::StagewiseQp;
using nmpc::StagewiseQpDims;
using nmpc::StagewiseQpSolution;
using nmpc::StagewiseQpSolver;

Eigen::MatrixXd Random(std::mt19937& rng, int r, int c, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = scale * u(rng);
  return m;
}

StagewiseQp MakeQp(const StagewiseQpDims& d) {
  std::mt19937 rng(2026);
  StagewiseQp qp(d);
  const int nv = d.nx + d.nu;
  qp.x0 = Random(rng, d.nx, 1, 0.5);
  Eigen::VectorXd x = qp.x0;
  for (int k = 0; k <= d.N; ++k) {
    if (k < d.N) {
      qp.A[k] = Eigen::MatrixXd::Identity(d.nx, d.nx) +
                Random(rng, d.nx, d.nx, 0.3 / std::sqrt(d.nx));
      const double norm = Eigen::JacobiSVD<Eigen::MatrixXd>(qp.A[k]).singularValues()[0];
      if (norm > 1.0) qp.A[k] /= norm;
      qp.B[k] = Random(rng, d.nx, d.nu, 1.0);
      qp.b[k] = Random(rng, d.nx, 1, 0.1);
      const Eigen::MatrixXd M = Random(rng, nv, nv, 1.0);
      const Eigen::MatrixXd H = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(nv, nv);
      qp.Q[k] = H.topLeftCorner(d.nx, d.nx);
      qp.S[k] = H.bottomLeftCorner(d.nu, d.nx);
      qp.R[k] = H.bottomRightCorner(d.nu, d.nu);
      qp.r[k] = Random(rng, d.nu, 1, 10.0);
      qp.lu[k].setConstant(-0.5);
      qp.uu[k].setConstant(0.5);
    } else {
      qp.Q[k].setIdentity();
    }
    qp.q[k] = Random(rng, d.nx, 1, 10.0);
    qp.lx[k] = x.array() - 0.3;  // around the u = 0 trajectory: feasible
    qp.ux[k] = x.array() + 0.3;
    if (k < d.N) x = qp.A[k] * x + qp.b[k];
  }
  return qp;
}

void BM_StagewiseQpSolve(benchmark::State& state) {
  StagewiseQpDims d;
  d.nx = 12;
  d.nu = 4;
  d.N = static_cast<int>(state.range(0));
  const StagewiseQp qp = MakeQp(d);
  StagewiseQpSolver solver(d, {});
  StagewiseQpSolution sol(d);
  if (solver.Solve(qp, &sol) != StagewiseQpSolution::Status::kConverged)
    throw std::runtime_error("the benchmark QP did not converge");
  const int iterations = sol.iterations;
  for (auto _ : state) {
    solver.Solve(qp, &sol);
    benchmark::DoNotOptimize(sol.objective);
  }
  state.counters["ipm_iter"] = iterations;
  state.counters["s_per_iter"] = benchmark::Counter(
      static_cast<double>(iterations) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_StagewiseQpSolve)
    ->Arg(10)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Arg(320)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
