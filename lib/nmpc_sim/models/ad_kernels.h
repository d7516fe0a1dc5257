#pragma once
// AdKernels<Model>: the AD kernels behind AutoDiffPlant (f, its Jacobian, and
// the Hessian of mu' f) on the scalar types of second_order_ad.h.
//
// At construction the model's Rhs is run on ad::SparsityScalar at a few
// fixed points; the union of the outputs' `nl` sets is the set S of
// variables f is nonlinear in (m = |S|). The variables are then numbered
// with S first, and WeightedHessian runs Rhs once on
// ad::HessianScalar<nv, m>: a gradient over all nv variables (the Jacobian)
// and a packed Hessian over the m nonlinear ones. The Hessian of mu' f over
// v is exactly that m x m block (every other entry is structurally zero).
// The scalar type's m is a template argument, chosen at run time from a
// table of the nv + 1 instantiations.
//
// For the quadcopter (nv = 16; positions and linear velocities enter
// affinely, so m = 10) this does about a tenth of the work per operation of
// nested Eigen::AutoDiffScalar.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/models/second_order_ad.h"

namespace nmpc {

template <typename Model>
class AdKernels {
 public:
  static constexpr int kNx = Model::kNumStates;
  static constexpr int kNu = Model::kNumControls;
  static constexpr int kNv = kNx + kNu;
  static_assert(kNv <= 64, "AdKernels: at most 64 variables (the sparsity probe's bit sets)");
  using Parameters = typename Model::Parameters;

  explicit AdKernels(const Parameters& params) {
    // Probe points: deterministic, spread over [-1, 1] and distinct per
    // component (the union covers value-dependent branches at these points).
    std::uint64_t nl = 0, state = 0x9E3779B97F4A7C15ull;
    for (int point = 0; point < 3; ++point) {
      Eigen::Matrix<ad::SparsityScalar, kNx, 1> x;
      Eigen::Matrix<ad::SparsityScalar, kNu, 1> u;
      for (int i = 0; i < kNv; ++i) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        const double value = static_cast<double>(state >> 11) * 0x1.0p-53 * 1.8 - 0.9;
        if (i < kNx) x(i) = ad::SparsityScalar::Variable(value, i);
        else u(i - kNx) = ad::SparsityScalar::Variable(value, i);
      }
      Eigen::Matrix<ad::SparsityScalar, kNx, 1> out;
      Model::Rhs(params, x, u, 0.1 * point, &out);
      for (int i = 0; i < kNx; ++i) nl |= out(i).nl;
    }
    for (int i = 0; i < kNv; ++i)
      if (nl >> i & 1) nonlinear_.push_back(i);
    int p = 0;
    for (int i : nonlinear_) order_[p++] = i;
    for (int i = 0; i < kNv; ++i)
      if (!(nl >> i & 1)) order_[p++] = i;
    for (int q = 0; q < kNv; ++q) position_[order_[q]] = q;
  }

  /// Sorted indices into v = [x; u] of the variables f is nonlinear in.
  const std::vector<int>& nonlinear_variables() const { return nonlinear_; }

  /// f, fx, fu by forward mode (HessianScalar<nv, 0>).
  void Linearize(const Parameters& params, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                 double t, Eigen::VectorXd* f, Eigen::MatrixXd* fx, Eigen::MatrixXd* fu) const {
    using S = ad::HessianScalar<kNv, 0>;
    Eigen::Matrix<S, kNx, 1> xa;
    Eigen::Matrix<S, kNu, 1> ua;
    for (int i = 0; i < kNx; ++i) xa(i) = S::Variable(x(i), i);
    for (int j = 0; j < kNu; ++j) ua(j) = S::Variable(u(j), kNx + j);
    Eigen::Matrix<S, kNx, 1> out;
    Model::Rhs(params, xa, ua, t, &out);
    f->resize(kNx);
    fx->resize(kNx, kNx);
    fu->resize(kNx, kNu);
    for (int i = 0; i < kNx; ++i) {
      (*f)(i) = out(i).v;
      for (int j = 0; j < kNx; ++j) (*fx)(i, j) = out(i).g[j];
      for (int j = 0; j < kNu; ++j) (*fu)(i, j) = out(i).g[kNx + j];
    }
  }

  /// f, J = [fx fu] and Hess_v(mu' f) in one second-order forward pass.
  void WeightedHessian(const Parameters& params, const Eigen::VectorXd& x,
                       const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                       Eigen::VectorXd* f, Eigen::MatrixXd* jacobian,
                       Eigen::MatrixXd* hessian) const {
    (this->*kTable[nonlinear_.size()])(params, x, u, t, mu, f, jacobian, hessian);
  }

 private:
  using Kernel = void (AdKernels::*)(const Parameters&, const Eigen::VectorXd&,
                                     const Eigen::VectorXd&, double, const Eigen::VectorXd&,
                                     Eigen::VectorXd*, Eigen::MatrixXd*, Eigen::MatrixXd*) const;

  template <int M>
  void WeightedHessianM(const Parameters& params, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                        Eigen::VectorXd* f, Eigen::MatrixXd* jacobian,
                        Eigen::MatrixXd* hessian) const {
    using S = ad::HessianScalar<kNv, M>;
    Eigen::Matrix<S, kNx, 1> xa;
    Eigen::Matrix<S, kNu, 1> ua;
    for (int i = 0; i < kNx; ++i) xa(i) = S::Variable(x(i), position_[i]);
    for (int j = 0; j < kNu; ++j) ua(j) = S::Variable(u(j), position_[kNx + j]);
    Eigen::Matrix<S, kNx, 1> out;
    Model::Rhs(params, xa, ua, t, &out);
    f->resize(kNx);
    jacobian->resize(kNx, kNv);
    std::array<double, S::kH> w{};
    for (int i = 0; i < kNx; ++i) {
      (*f)(i) = out(i).v;
      for (int j = 0; j < kNv; ++j) (*jacobian)(i, j) = out(i).g[position_[j]];
      const double m = mu(i);
      if (m != 0.0)
        for (int k = 0; k < S::kPacked; ++k) w[k] += m * out(i).h[k];
    }
    hessian->setZero(kNv, kNv);
    for (int p = 0; p < M; ++p)
      for (int q = 0; q <= p; ++q) {
        const double value = w[S::Index(p, q)];
        (*hessian)(order_[p], order_[q]) = value;
        (*hessian)(order_[q], order_[p]) = value;
      }
  }

  template <std::size_t... Ms>
  static constexpr std::array<Kernel, sizeof...(Ms)> MakeTable(std::index_sequence<Ms...>) {
    return {{&AdKernels::WeightedHessianM<static_cast<int>(Ms)>...}};
  }
  static constexpr std::array<Kernel, kNv + 1> kTable =
      MakeTable(std::make_index_sequence<kNv + 1>());

  std::vector<int> nonlinear_;
  std::array<int, kNv> order_{};     // AD position -> variable index in v
  std::array<int, kNv> position_{};  // variable index in v -> AD position
};

}  // namespace nmpc
