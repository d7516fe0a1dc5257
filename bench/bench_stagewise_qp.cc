// StagewiseQpSolver: time per QP solve (cold start, as the SQP solves its
// QPs) at the quadcopter's sizes, nx = 12, nu = 4, against the horizon
// N = 10 .. 320, on two problems:
//  * BM_QuadTrackingQp: the QP of the quadcopter NMPC (the shipped
//    quad_lemniscate_dt controller: RK4 with nh = 2, dt = 0.1, Q = I,
//    QN = 3 I, R = 0.01 I, 0 <= u <= 20) linearised along the lemniscate
//    reference, in the SQP's step form (variables = deviations from the
//    linearisation point), from a measured state 0.05 m, 0.05 rad and
//    0.05 m/s off the reference: a typical closed-loop QP (5 IPM
//    iterations, as the SQP's QPs on quad_lemniscate_dt take; 0.1 takes 7).
//  * BM_StagewiseQpSolve: a random well-posed QP (non-expansive A, positive
//    definite stage Hessians with cross terms) with box bounds on every
//    state and control, tight enough that many are active at the solution;
//    the same seed for every N.
// Counters: IPM iterations per solve and the (CPU) time per iteration.
//
//   ./bench_stagewise_qp [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
//   python3 bench/qp_horizon_scaling.py build/bench/bench_stagewise_qp   (table + fitted exponents)
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

#include <benchmark/benchmark.h>
#include <Eigen/Dense>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/models/quadcopter.h"
#include "nmpc_sim/ocp/rk4_step.h"
#include "nmpc_sim/references/flatness_reference.h"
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
      qp.A[k] =
          Eigen::MatrixXd::Identity(d.nx, d.nx) + Random(rng, d.nx, d.nx, 0.3 / std::sqrt(d.nx));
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

StagewiseQp MakeQuadQp(const StagewiseQpDims& d) {
  const std::unique_ptr<nmpc::Plant> plant = nmpc::MakePlant("quadcopter");
  const nmpc::FlatnessReference reference(nmpc::MakeLemniscate(nmpc::LemniscateOptions()),
                                          nmpc::QuadcopterParameters());
  const double dt = 0.1;
  nmpc::Rk4Step step(*plant, dt, 2);
  const std::unique_ptr<nmpc::PlantWorkspace> ws = plant->MakeWorkspace();
  StagewiseQp qp(d);
  Eigen::VectorXd x, u, x_next, x_ref_next;
  Eigen::MatrixXd A, B;
  for (int k = 0; k <= d.N; ++k) {
    qp.Q[k].setIdentity();
    if (k == d.N) {
      qp.Q[k] *= 3.0;
      break;
    }
    qp.R[k] = 0.01 * Eigen::MatrixXd::Identity(d.nu, d.nu);
    reference.State(k * dt, &x);
    reference.Control(k * dt, &u);
    reference.State((k + 1) * dt, &x_ref_next);
    step.Linearize(*ws, x, u, k * dt, &x_next, &A, &B);
    qp.A[k] = A;
    qp.B[k] = B;
    qp.b[k] = x_next - x_ref_next;  // the reference is not exactly an RK4 trajectory
    qp.lu[k] = -u;                  // 0 <= u + du <= 20
    qp.uu[k] = Eigen::VectorXd::Constant(d.nu, 20.0) - u;
  }
  // State order of the quadcopter: position, attitude, velocity, rates.
  qp.x0.setZero();
  const double off = 0.05;
  qp.x0.segment(0, 3).setConstant(off);
  qp.x0.segment(3, 3).setConstant(off);
  qp.x0.segment(6, 3).setConstant(off);
  return qp;
}

void Run(benchmark::State& state, const StagewiseQp& qp, const StagewiseQpDims& d,
         const StagewiseQpSolver::Options& options) {
  StagewiseQpSolver solver(d, options);
  StagewiseQpSolution sol(d);
  if (solver.Solve(qp, &sol) != StagewiseQpSolution::Status::kConverged)
    throw std::runtime_error("the benchmark QP did not converge");
  const int iterations = sol.iterations;
  for (auto _ : state) {
    solver.Solve(qp, &sol);
    benchmark::DoNotOptimize(sol.objective);
  }
  state.counters["ipm_iter"] = iterations;
  state.counters["s_per_iter"] =
      benchmark::Counter(static_cast<double>(iterations) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

StagewiseQpDims QuadDims(const benchmark::State& state) {
  StagewiseQpDims d;
  d.nx = 12;
  d.nu = 4;
  d.N = static_cast<int>(state.range(0));
  return d;
}

void BM_QuadTrackingQp(benchmark::State& state) {
  const StagewiseQpDims d = QuadDims(state);
  StagewiseQpSolver::Options o;
  o.tol = 1e-10;  // the SQP's default qp_tol
  Run(state, MakeQuadQp(d), d, o);
}

void BM_StagewiseQpSolve(benchmark::State& state) {
  const StagewiseQpDims d = QuadDims(state);
  Run(state, MakeQp(d), d, {});
}

BENCHMARK(BM_QuadTrackingQp)
    ->Arg(10)
    ->Arg(20)
    ->Arg(40)
    ->Arg(80)
    ->Arg(160)
    ->Arg(320)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StagewiseQpSolve)
    ->Arg(10)
    ->Arg(20)
    ->Arg(40)
    ->Arg(80)
    ->Arg(160)
    ->Arg(320)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
