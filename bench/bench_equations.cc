// The quadcopter as the compiled C++ model (AutoDiffPlant<QuadcopterModel>)
// against the same right-hand side written as equations (EquationsPlant,
// the expressions of scenarios/equations/quadcopter.yaml): Dynamics,
// Linearize, WeightedHessian, the 4-point NonlinearWeightedHessians of one
// RK4 interval, and a whole Hermite-Simpson Hessian (N = 10).
//
//   ./bench_equations [--benchmark_filter=...]
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "nmpc_sim/models/equations_plant.h"
#include "nmpc_sim/models/hessian_structure.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/runner/controllers/built_in_controllers.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/scenario/scenario_plant.h"

namespace {

// 0: built-in, 1: equations (read from the shipped scenario).
std::unique_ptr<nmpc::Plant> MakeQuadcopter(int64_t which) {
  if (which == 0) return nmpc::MakePlant("quadcopter");
  nmpc::RegisterBuiltInControllers();
  const nmpc::Scenario s =
      nmpc::LoadScenario(std::string(NMPC_SIM_SOURCE_DIR) + "/scenarios/equations/quadcopter.yaml");
  return nmpc::MakeScenarioPlant(s.plant);
}
const char* Name(int64_t which) { return which == 0 ? "built-in" : "equations"; }

struct Point {
  std::unique_ptr<nmpc::Plant> plant;
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(12, -0.3, 0.4);
  Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(4, 4.0, 6.0);
  Eigen::VectorXd mu = Eigen::VectorXd::LinSpaced(12, -1.0, 1.0);
  Eigen::VectorXd f;
  Eigen::MatrixXd fx, fu, jac, hess;
  std::unique_ptr<nmpc::PlantWorkspace> ws;
  explicit Point(int64_t which) : plant(MakeQuadcopter(which)), ws(plant->MakeWorkspace()) {}
};

void BM_Dynamics(benchmark::State& state) {
  Point s(state.range(0));
  for (auto _ : state) {
    s.plant->Dynamics(*s.ws, s.x, s.u, 0.0, &s.f);
    benchmark::DoNotOptimize(s.f.data());
  }
  state.SetLabel(Name(state.range(0)));
}
void BM_Linearize(benchmark::State& state) {
  Point s(state.range(0));
  for (auto _ : state) {
    s.plant->Linearize(*s.ws, s.x, s.u, 0.0, &s.f, &s.fx, &s.fu);
    benchmark::DoNotOptimize(s.fx.data());
  }
  state.SetLabel(Name(state.range(0)));
}
void BM_WeightedHessian(benchmark::State& state) {
  Point s(state.range(0));
  for (auto _ : state) {
    s.plant->WeightedHessian(*s.ws, s.x, s.u, 0.0, s.mu, &s.f, &s.jac, &s.hess);
    benchmark::DoNotOptimize(s.hess.data());
  }
  state.SetLabel(Name(state.range(0)));
}
void BM_NonlinearWeightedHessians4(benchmark::State& state) {
  Point s(state.range(0));
  const auto* structure = dynamic_cast<const nmpc::PlantHessianStructure*>(s.plant.get());
  Eigen::MatrixXd X(12, 4), Mu(12, 4), blocks;
  for (int l = 0; l < 4; ++l) X.col(l) = s.x * (1.0 + 0.01 * l), Mu.col(l) = s.mu;
  const double t[4] = {0.0, 0.05, 0.05, 0.1};
  for (auto _ : state) {
    structure->NonlinearWeightedHessians(*s.ws, X, s.u, t, Mu, &blocks);
    benchmark::DoNotOptimize(blocks.data());
  }
  state.SetLabel(Name(state.range(0)));
}
void BM_HermiteSimpsonHessian(benchmark::State& state) {
  auto plant = MakeQuadcopter(state.range(0));
  nmpc::OptimalControlProblem p;
  p.plant = plant.get();
  p.N = 10;
  p.dt = 0.1;
  p.Q = Eigen::MatrixXd::Identity(12, 12);
  p.QN = 3.0 * p.Q;
  p.R = 0.01 * Eigen::MatrixXd::Identity(4, 4);
  p.u_lower = Eigen::VectorXd::Zero(4);
  p.u_upper = Eigen::VectorXd::Constant(4, 20.0);
  auto tr = nmpc::MakeTranscription("hermite_simpson", p);
  const Eigen::MatrixXd X = Eigen::MatrixXd::Zero(p.N + 1, 12);
  const Eigen::MatrixXd U = Eigen::MatrixXd::Constant(tr->num_control_reference_rows(), 4, 4.905);
  tr->SetProblemData(0.0, Eigen::VectorXd::Constant(12, 0.1), X, U);
  Eigen::VectorXd z = tr->MakeGuess(X, U);
  z.array() += 0.05;
  const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(tr->num_constraints(), 0.3);
  Eigen::VectorXd h(tr->num_hessian_nonzeros());
  for (auto _ : state) {
    tr->HessianValues(z, 1.0, lambda, h);
    benchmark::DoNotOptimize(h.data());
  }
  state.SetLabel(Name(state.range(0)));
}

BENCHMARK(BM_Dynamics)->Arg(0)->Arg(1);
BENCHMARK(BM_Linearize)->Arg(0)->Arg(1);
BENCHMARK(BM_WeightedHessian)->Arg(0)->Arg(1);
BENCHMARK(BM_NonlinearWeightedHessians4)->Arg(0)->Arg(1);
BENCHMARK(BM_HermiteSimpsonHessian)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
