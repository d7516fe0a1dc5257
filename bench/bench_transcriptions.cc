// Derivative evaluation per transcription and warm/cold Ipopt solves on the
// notebook-03 quadcopter NMPC problem: N = 10, nh = 2, dt = 0.1, Q = I,
// QN = 3 I, R = 0.01 I, u in [0, 20], lemniscate reference (tfac = 1.2).
// The derivative benchmarks take (method, threads) and alternate between two
// points, as Ipopt's iterates do, so that no remembered linearisation is
// reused across iterations.
//
//   ./bench_transcriptions [--benchmark_filter=...]
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/models/quadcopter.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/references/flatness_reference.h"
#include "nmpc_sim/solvers/ipopt_solver.h"
#include "nmpc_sim/solvers/malloc_tuning.h"

namespace {

using nmpc::IpoptSolver;
using nmpc::Transcription;

struct Setup {
  std::unique_ptr<nmpc::Plant> plant = nmpc::MakePlant("quadcopter");
  nmpc::FlatnessReference reference{nmpc::MakeLemniscate(nmpc::LemniscateOptions()),
                                    nmpc::QuadcopterParameters()};
  std::unique_ptr<Transcription> tr;
  Eigen::MatrixXd X_ref, U_ref;
  Eigen::VectorXd x0, z, z_other, lambda;
  long evaluations = 0;

  explicit Setup(const std::string& method, int threads = 1) {
    nmpc::OptimalControlProblem p;
    p.plant = plant.get();
    p.N = 10;
    p.nh = 2;
    p.dt = 0.1;
    p.Q = Eigen::MatrixXd::Identity(12, 12);
    p.QN = 3.0 * p.Q;
    p.R = 0.01 * Eigen::MatrixXd::Identity(4, 4);
    p.u_lower = Eigen::VectorXd::Zero(4);
    p.u_upper = Eigen::VectorXd::Constant(4, 20.0);
    tr = nmpc::MakeTranscription(method, p);
    tr->SetNumThreads(threads);
    Load(0.0);
    reference.State(0.0, &x0);
    z = tr->MakeGuess(X_ref, U_ref);
    z_other = z.array() + 1e-6;
    lambda = Eigen::VectorXd::Constant(tr->num_constraints(), 0.3);
  }
  const Eigen::VectorXd& NextPoint() { return (evaluations++ & 1) ? z_other : z; }
  void Load(double t) {
    nmpc::SampleStates(reference, t, 0.1, 10, &X_ref);
    nmpc::SampleControls(reference, t, 0.1, tr->num_control_reference_rows() - 1, &U_ref);
    Eigen::VectorXd x;
    reference.State(t, &x);
    tr->SetProblemData(t, x, X_ref, U_ref);
  }
};

// Benchmark argument i: the i-th registered method.
std::string Method(int64_t i) {
  return nmpc::TranscriptionMethodNames().at(static_cast<std::size_t>(i));
}

void Label(benchmark::State& state, const Setup& s) {
  state.SetLabel(std::string(s.tr->method_name()) +
                 " threads=" + std::to_string(s.tr->num_threads()) +
                 " n=" + std::to_string(s.tr->num_variables()) +
                 " m=" + std::to_string(s.tr->num_constraints()) +
                 " nnz_jac=" + std::to_string(s.tr->num_jacobian_nonzeros()) +
                 " nnz_hess=" + std::to_string(s.tr->num_hessian_nonzeros()));
}

void BM_Gradient(benchmark::State& state) {
  Setup s(Method(state.range(0)), state.range(1));
  Eigen::VectorXd g(s.tr->num_variables());
  for (auto _ : state) {
    s.tr->Gradient(s.NextPoint(), g);
    benchmark::DoNotOptimize(g.data());
  }
  Label(state, s);
}

void BM_Jacobian(benchmark::State& state) {
  Setup s(Method(state.range(0)), state.range(1));
  Eigen::VectorXd v(s.tr->num_jacobian_nonzeros());
  for (auto _ : state) {
    s.tr->JacobianValues(s.NextPoint(), v);
    benchmark::DoNotOptimize(v.data());
  }
  Label(state, s);
}

// Ipopt evaluates the Jacobian (DT, HS) or the gradient (DS) at an iterate
// before the Hessian there; so does this benchmark, and times the pair.
void BM_JacobianAndHessian(benchmark::State& state) {
  Setup s(Method(state.range(0)), state.range(1));
  Eigen::VectorXd v(s.tr->num_hessian_nonzeros()), jv(s.tr->num_jacobian_nonzeros()),
      g(s.tr->num_variables());
  for (auto _ : state) {
    const Eigen::VectorXd& z = s.NextPoint();
    if (s.tr->num_constraints() > 0) s.tr->JacobianValues(z, jv);
    else s.tr->Gradient(z, g);
    s.tr->HessianValues(z, 1.0, s.lambda, v);
    benchmark::DoNotOptimize(v.data());
  }
  Label(state, s);
}

// One NMPC sample: solve at t = 0 once (setup), then time the solve at
// t = dt from the shifted primal-dual plan (range(1) = 1) or cold (0).
void BM_Solve(benchmark::State& state) {
  Setup s(Method(state.range(0)));
  const bool warm = state.range(1) == 1;
  IpoptSolver solver(s.tr.get(), IpoptSolver::Options());
  Eigen::VectorXd z0 = s.tr->MakeGuess(s.x0.transpose().replicate(11, 1), s.U_ref);
  IpoptSolver::Summary first = solver.Solve(z0);
  const Eigen::VectorXd plan = solver.solution();
  const IpoptSolver::Multipliers mult = solver.multipliers();
  Eigen::MatrixXd X, U;
  s.tr->Extract(plan, &X, &U);
  const Eigen::VectorXd x1 = X.row(1).transpose();  // the plant follows the plan
  IpoptSolver::Multipliers shifted;
  shifted.bound_lower = s.tr->Shift(mult.bound_lower);
  shifted.bound_upper = s.tr->Shift(mult.bound_upper);
  shifted.constraints = s.tr->ShiftConstraintMultipliers(mult.constraints);
  Eigen::VectorXd z_warm = s.tr->Shift(plan);
  if (s.tr->num_state_knots() > 0) z_warm.segment(s.tr->state_offset(0), 12) = x1;
  s.Load(0.1);
  s.tr->SetProblemData(0.1, x1, s.X_ref, s.U_ref);
  const Eigen::VectorXd z_cold = s.tr->MakeGuess(x1.transpose().replicate(11, 1), s.U_ref);
  IpoptSolver::Summary summary;
  for (auto _ : state) {
    summary = warm ? solver.Solve(z_warm, &shifted) : solver.Solve(z_cold);
    if (!summary.success) state.SkipWithError(summary.status.c_str());
  }
  state.counters["ipopt_iterations"] = summary.iterations;
  state.counters["first_solve_iterations"] = first.iterations;
  state.counters["callback_ms"] = 1e3 * summary.eval_wall_s;
  Label(state, s);
}

// The first solve from zeros (the reference) vs from x0 repeated + u_ref.
void BM_FirstSolveGuess(benchmark::State& state) {
  Setup s(Method(state.range(0)));
  const bool zeros = state.range(1) == 0;
  IpoptSolver solver(s.tr.get(), IpoptSolver::Options());
  const Eigen::VectorXd z0 = zeros ? Eigen::VectorXd::Zero(s.tr->num_variables())
                                   : s.tr->MakeGuess(s.x0.transpose().replicate(11, 1), s.U_ref);
  IpoptSolver::Summary summary;
  for (auto _ : state) summary = solver.Solve(z0);
  state.counters["ipopt_iterations"] = summary.iterations;
  state.SetLabel(std::string(s.tr->method_name()) + (zeros ? " from zeros" : " from x0/u_ref") +
                 " " + summary.status);
}

}  // namespace

BENCHMARK(BM_Gradient)->ArgsProduct({{0, 1, 2}, {1, 2}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Jacobian)->ArgsProduct({{0, 1, 2}, {1, 2}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_JacobianAndHessian)->ArgsProduct({{0, 1, 2}, {1, 2}})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Solve)->ArgsProduct({{0, 1, 2}, {1, 0}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FirstSolveGuess)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  nmpc::TuneMallocForRepeatedSolves();  // as nmpc-sim does
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
