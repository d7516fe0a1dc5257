// The plant AD kernels on the quadcopter (nv = 16) and the acrobot (nv = 5):
// Dynamics, Linearize, WeightedHessian and the lane kernel
// NonlinearWeightedHessians of AutoDiffPlant (ad_kernels.h),
// against the previous kernels on nested Eigen::AutoDiffScalar (kept here
// only as the measured baseline: forward-over-forward over all nv inputs).
//
//   ./bench_plant_kernels [--benchmark_filter=...]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "nmpc_sim/models/acrobot.h"
#include "nmpc_sim/models/autodiff_plant.h"
#include "nmpc_sim/models/quadcopter.h"
#include "nmpc_sim/ocp/rk4_step.h"

namespace {

std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1e", v);
  return buf;
}

// The previous forward-over-forward kernel (Eigen AutoDiff nested).
template <typename Model>
void NestedEigenHessian(const typename Model::Parameters& p, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& u, const Eigen::VectorXd& mu,
                        Eigen::MatrixXd* jacobian, Eigen::MatrixXd* hessian) {
  constexpr int kNx = Model::kNumStates, kNu = Model::kNumControls, kNv = kNx + kNu;
  using FirstOrder = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNv, 1>>;
  using SecondOrder = Eigen::AutoDiffScalar<Eigen::Matrix<FirstOrder, kNv, 1>>;
  Eigen::Matrix<SecondOrder, kNx, 1> xa;
  Eigen::Matrix<SecondOrder, kNu, 1> ua;
  for (int i = 0; i < kNv; ++i) {
    SecondOrder s;
    s.value() = FirstOrder(i < kNx ? x(i) : u(i - kNx), kNv, i);
    s.derivatives().resize(kNv);
    for (int j = 0; j < kNv; ++j)
      s.derivatives()(j) = FirstOrder(i == j ? 1.0 : 0.0, Eigen::Matrix<double, kNv, 1>::Zero());
    if (i < kNx) xa(i) = s;
    else ua(i - kNx) = s;
  }
  Eigen::Matrix<SecondOrder, kNx, 1> out;
  Model::Rhs(p, xa, ua, 0.0, &out);
  jacobian->resize(kNx, kNv);
  hessian->setZero(kNv, kNv);
  for (int i = 0; i < kNx; ++i) {
    const auto& d = out(i).derivatives();
    if (d.size() == 0) {
      jacobian->row(i).setZero();
      continue;
    }
    for (int j = 0; j < kNv; ++j) {
      (*jacobian)(i, j) = d(j).value();
      const auto& dd = d(j).derivatives();
      if (dd.size() != 0 && mu(i) != 0.0) hessian->col(j) += mu(i) * dd;
    }
  }
}

template <typename Model>
struct Point {
  static constexpr int kNx = Model::kNumStates, kNu = Model::kNumControls;
  nmpc::AutoDiffPlant<Model> plant;
  std::unique_ptr<nmpc::PlantWorkspace> ws = plant.MakeWorkspace();
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(kNx, -0.3, 0.4);
  Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(kNu, 4.0, 6.0);
  Eigen::VectorXd mu = Eigen::VectorXd::LinSpaced(kNx, -1.0, 1.0);
  Eigen::VectorXd f;
  Eigen::MatrixXd fx, fu, jac, hess;
};

template <typename Model>
void BM_Dynamics(benchmark::State& state) {
  Point<Model> s;
  for (auto _ : state) {
    s.plant.Dynamics(*s.ws, s.x, s.u, 0.0, &s.f);
    benchmark::DoNotOptimize(s.f.data());
  }
}
template <typename Model>
void BM_Linearize(benchmark::State& state) {
  Point<Model> s;
  for (auto _ : state) {
    s.plant.Linearize(*s.ws, s.x, s.u, 0.0, &s.f, &s.fx, &s.fu);
    benchmark::DoNotOptimize(s.fx.data());
  }
}
template <typename Model>
void BM_WeightedHessian(benchmark::State& state) {
  Point<Model> s;
  for (auto _ : state) {
    s.plant.WeightedHessian(*s.ws, s.x, s.u, 0.0, s.mu, &s.f, &s.jac, &s.hess);
    benchmark::DoNotOptimize(s.hess.data());
  }
  state.SetLabel("nonlinear variables: " + std::to_string(s.plant.nonlinear_variables().size()) +
                 " of " + std::to_string(s.plant.num_variables()));
}
template <typename Model>
void BM_WeightedHessianOnly(benchmark::State& state) {
  Point<Model> s;
  Eigen::MatrixXd hess;
  for (auto _ : state) {
    s.plant.WeightedHessianOnly(*s.ws, s.x, s.u, 0.0, s.mu, &hess);
    benchmark::DoNotOptimize(hess.data());
  }
  s.plant.WeightedHessian(*s.ws, s.x, s.u, 0.0, s.mu, &s.f, &s.jac, &s.hess);
  state.SetLabel("tangents over the nonlinear variables only; max |difference|: " +
                 Sci((hess - s.hess).cwiseAbs().maxCoeff()));
}
// The lane kernel: the stage Hessians of one RK4 interval (8 points sharing
// u) at once; reported per point, beside WeightedHessianOnly's per call.
template <typename Model>
void BM_NonlinearWeightedHessians8(benchmark::State& state) {
  Point<Model> s;
  constexpr int kPoints = 8;
  Eigen::MatrixXd X(s.kNx, kPoints), Mu(s.kNx, kPoints), W;
  double t[kPoints] = {};
  for (int l = 0; l < kPoints; ++l) {
    X.col(l) = s.x * (1.0 + 0.05 * l);
    Mu.col(l) = s.mu * (1.0 - 0.03 * l);
  }
  for (auto _ : state) {
    s.plant.NonlinearWeightedHessians(*s.ws, X, s.u, t, Mu, &W);
    benchmark::DoNotOptimize(W.data());
  }
  state.SetItemsProcessed(state.iterations() * kPoints);
  double err = 0.0;
  const std::vector<int>& S = s.plant.nonlinear_variables();
  const int m = static_cast<int>(S.size());
  for (int l = 0; l < kPoints; ++l) {
    Eigen::MatrixXd hess;
    s.plant.WeightedHessianOnly(*s.ws, X.col(l), s.u, 0.0, Mu.col(l), &hess);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) err = std::max(err, std::abs(W(a, l * m + b) - hess(S[a], S[b])));
  }
  state.SetLabel(
      "8 points per call (items/s = points/s); max |difference| to "
      "WeightedHessianOnly: " +
      Sci(err));
}
template <typename Model>
void BM_WeightedHessianNestedEigen(benchmark::State& state) {
  Point<Model> s;
  Eigen::MatrixXd jac, hess;
  for (auto _ : state) {
    NestedEigenHessian<Model>(s.plant.model_parameters(), s.x, s.u, s.mu, &jac, &hess);
    benchmark::DoNotOptimize(hess.data());
  }
  s.plant.WeightedHessian(*s.ws, s.x, s.u, 0.0, s.mu, &s.f, &s.jac, &s.hess);
  const double err = (hess - s.hess).cwiseAbs().maxCoeff() + (jac - s.jac).cwiseAbs().maxCoeff();
  state.SetLabel("max |difference| to AutoDiffPlant: " + Sci(err));
}

// One RK4 interval (dt = 0.1, nh = 2: 8 stages) as the transcriptions use
// it: its Jacobians (Linearize, alternating between two points so that the
// remembered point is never reused), then the Hessian of lambda' Phi there.
template <typename Model>
void BM_Rk4Linearize(benchmark::State& state) {
  Point<Model> s;
  nmpc::Rk4Step step(s.plant, 0.1, 2);
  Eigen::VectorXd x_other = s.x.array() + 1e-6, x_next;
  Eigen::MatrixXd A, B;
  long i = 0;
  for (auto _ : state) {
    step.Linearize(*s.ws, (i++ & 1) ? x_other : s.x, s.u, 0.0, &x_next, &A, &B);
    benchmark::DoNotOptimize(A.data());
  }
  state.SetLabel("8 stages per call");
}
template <typename Model>
void BM_Rk4WeightedHessian(benchmark::State& state) {
  Point<Model> s;
  nmpc::Rk4Step step(s.plant, 0.1, 2);
  Eigen::VectorXd x_next;
  Eigen::MatrixXd A, B, H;
  step.Linearize(*s.ws, s.x, s.u, 0.0, &x_next, &A, &B);
  for (auto _ : state) {
    step.WeightedHessian(*s.ws, s.x, s.u, 0.0, s.mu, &H);  // at the linearised point
    benchmark::DoNotOptimize(H.data());
  }
  state.SetLabel("8 stages per call");
}

}  // namespace

BENCHMARK_TEMPLATE(BM_Rk4Linearize, nmpc::QuadcopterModel);
BENCHMARK_TEMPLATE(BM_Rk4WeightedHessian, nmpc::QuadcopterModel);
BENCHMARK_TEMPLATE(BM_Dynamics, nmpc::QuadcopterModel);
BENCHMARK_TEMPLATE(BM_Linearize, nmpc::QuadcopterModel);
BENCHMARK_TEMPLATE(BM_WeightedHessian, nmpc::QuadcopterModel);
BENCHMARK_TEMPLATE(BM_WeightedHessianOnly, nmpc::QuadcopterModel);
BENCHMARK_TEMPLATE(BM_NonlinearWeightedHessians8, nmpc::QuadcopterModel);
BENCHMARK_TEMPLATE(BM_WeightedHessianNestedEigen, nmpc::QuadcopterModel);
BENCHMARK_TEMPLATE(BM_Linearize, nmpc::AcrobotModel);
BENCHMARK_TEMPLATE(BM_WeightedHessian, nmpc::AcrobotModel);
BENCHMARK_TEMPLATE(BM_WeightedHessianOnly, nmpc::AcrobotModel);
BENCHMARK_TEMPLATE(BM_NonlinearWeightedHessians8, nmpc::AcrobotModel);
BENCHMARK_TEMPLATE(BM_WeightedHessianNestedEigen, nmpc::AcrobotModel);

BENCHMARK_MAIN();
