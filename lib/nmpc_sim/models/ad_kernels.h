#pragma once
// AdKernels<Model>: the AD kernels behind AutoDiffPlant (f, its Jacobian, and
// the Hessian of mu' f), all from the model's one templated Rhs.
//
// At construction the model's Rhs is run on ad::SparsityScalar at a few
// fixed points; the union of the outputs' `nl` sets is the set S of
// variables f is nonlinear in (m = |S|), exactly (structural, no numerical
// test). The variables are then numbered with S first.
//
//  * Linearize: forward mode, ad::HessianScalar<nv, 0> (value + gradient).
//  * WeightedHessian: Rhs is recorded on a tape (ad::TapeScalar, tape_ad.h)
//    with forward tangents over all nv inputs (the Jacobian); one reverse
//    sweep of scalar adjoints weighted by mu, and one symmetric rank update
//    per nonlinear tape node over the nonlinear variables in that node's
//    support, give Hess_v(mu' f). Every entry outside S x S is structurally
//    zero. WeightedHessianOnly skips f and J and keeps the tangents m wide.
//  * WeightedHessianForward: the same by second-order forward mode,
//    ad::HessianScalar<nv, m> (Hessian part over S only, active prefixes);
//    m is a template argument chosen from a table of nv + 1 instantiations.
//
// Measured on the quadcopter (nv = 16, m = 10; bench/bench_plant_kernels):
// tape 2.6-4 us (about 41k instructions for WeightedHessianOnly, 44k with
// f and J, 46k before the support-limited updates; valgrind instruction
// counts, as wall times on this shared machine vary by 30 %), forward
// 4.5-6.5 us, the former nested Eigen::AutoDiffScalar<AutoDiffScalar>
// forward-over-forward 45 us.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/models/second_order_ad.h"
#include "nmpc_sim/models/tape_ad.h"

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
    std::array<std::uint64_t, kNx> dep{};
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
      for (int i = 0; i < kNx; ++i) {
        nl |= out(i).nl;
        dep[i] |= out(i).dep;
      }
    }
    jacobian_structure_.resize(kNx);
    for (int i = 0; i < kNx; ++i)
      for (int j = 0; j < kNv; ++j)
        if (dep[i] >> j & 1) jacobian_structure_[i].push_back(j);
    for (int i = 0; i < kNv; ++i)
      if (nl >> i & 1) nonlinear_.push_back(i);
    int p = 0;
    for (int i : nonlinear_) order_[p++] = i;
    for (int i = 0; i < kNv; ++i)
      if (!(nl >> i & 1)) order_[p++] = i;
    for (int q = 0; q < kNv; ++q) position_[order_[q]] = q;
    // Size this thread's tape (twice the length of one recording) so that
    // WeightedHessian does not allocate.
    Eigen::VectorXd x = Eigen::VectorXd::Constant(kNx, 0.3), u = Eigen::VectorXd::Constant(kNu, 0.3),
                    mu = Eigen::VectorXd::Ones(kNx), f;
    Eigen::MatrixXd jacobian, hessian;
    WeightedHessian(params, x, u, 0.0, mu, &f, &jacobian, &hessian);
    ThreadTape().Reserve(2 * ThreadTape().size() + 64);
    ThreadAdjoint().reserve(2 * ThreadTape().size() + 64);
  }

  /// Sorted indices into v = [x; u] of the variables f is nonlinear in.
  const std::vector<int>& nonlinear_variables() const { return nonlinear_; }
  /// Per output f_i, the sorted indices into v it depends on (structural).
  const std::vector<std::vector<int>>& jacobian_structure() const { return jacobian_structure_; }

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

  /// f, J = [fx fu] and Hess_v(mu' f): one taped forward pass (values and
  /// tangents), one reverse sweep of scalar adjoints, and a rank update per
  /// nonlinear node (tape_ad.h).
  void WeightedHessian(const Parameters& params, const Eigen::VectorXd& x,
                       const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                       Eigen::VectorXd* f, Eigen::MatrixXd* jacobian,
                       Eigen::MatrixXd* hessian) const {
    Hessian(params, x, u, t, mu, f, jacobian, hessian);
  }

  /// Hess_v(mu' f) alone: the tangents then span only the m nonlinear
  /// variables, not all nv.
  void WeightedHessianOnly(const Parameters& params, const Eigen::VectorXd& x,
                           const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                           Eigen::MatrixXd* hessian) const {
    Hessian(params, x, u, t, mu, nullptr, nullptr, hessian);
  }

 private:
  // f and jacobian are both set or both null (then the tangents are m wide).
  void Hessian(const Parameters& params, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
               double t, const Eigen::VectorXd& mu, Eigen::VectorXd* f,
               Eigen::MatrixXd* jacobian, Eigen::MatrixXd* hessian) const {
    using S = ad::TapeScalar<kNv>;
    ad::HessianTape<kNv>& tape = ThreadTape();
    std::vector<double>& adjoint = ThreadAdjoint();
    const int m = static_cast<int>(nonlinear_.size());
    tape.Clear(jacobian ? kNv : m);
    S::tape = &tape;
    Eigen::Matrix<S, kNx, 1> xa;
    Eigen::Matrix<S, kNu, 1> ua;
    for (int i = 0; i < kNx; ++i) xa(i) = S(x(i), tape.Leaf(position_[i]));
    for (int j = 0; j < kNu; ++j) ua(j) = S(u(j), tape.Leaf(position_[kNx + j]));
    Eigen::Matrix<S, kNx, 1> out;
    Model::Rhs(params, xa, ua, t, &out);
    S::tape = nullptr;
    const int size = tape.size();
    adjoint.assign(size, 0.0);
    if (jacobian) {
      f->resize(kNx);
      jacobian->resize(kNx, kNv);
    }
    for (int i = 0; i < kNx; ++i) {
      if (jacobian) {
        (*f)(i) = out(i).v;
        if (out(i).i < 0) {
          jacobian->row(i).setZero();
        } else {
          const auto& g = tape.tangent(out(i).i);
          for (int j = 0; j < kNv; ++j) (*jacobian)(i, j) = g[position_[j]];
        }
      }
      if (out(i).i >= 0) adjoint[out(i).i] += mu(i);
    }
    // Reverse sweep and the local second-order terms, abar_n T_n' d2phi_n T_n,
    // over the nonlinear variables (the first m tangent entries) in the
    // node's support only.
    const std::uint64_t nonlinear_mask = m >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << m) - 1;
    double w[kNv * kNv] = {};  // lower triangle, row-major m x m
    int support[kNv];
    for (int n = size - 1; n >= 0; --n) {
      const double abar = adjoint[n];
      if (abar == 0.0) continue;
      const auto& node = tape.node(n);
      if (node.a >= 0) adjoint[node.a] += node.da * abar;
      if (node.b >= 0) adjoint[node.b] += node.db * abar;
      if (node.daa == 0.0 && node.dab == 0.0 && node.dbb == 0.0) continue;
      int c = 0;
      for (std::uint64_t bits = node.support & nonlinear_mask; bits != 0; bits &= bits - 1)
        support[c++] = __builtin_ctzll(bits);  // ascending
      const auto& ta = tape.tangent(node.a);
      if (node.b < 0) {
        const double cc = abar * node.daa;
        for (int i = 0; i < c; ++i) {
          const int p = support[i];
          const double cp = cc * ta[p];
          for (int j = 0; j <= i; ++j) w[p * m + support[j]] += cp * ta[support[j]];
        }
        continue;
      }
      const auto& tb = tape.tangent(node.b);
      const double caa = abar * node.daa, cab = abar * node.dab, cbb = abar * node.dbb;
      for (int i = 0; i < c; ++i) {
        const int p = support[i];
        const double ap = caa * ta[p] + cab * tb[p], bp = cab * ta[p] + cbb * tb[p];
        for (int j = 0; j <= i; ++j) {
          const int q = support[j];
          w[p * m + q] += ap * ta[q] + bp * tb[q];
        }
      }
    }
    hessian->setZero(kNv, kNv);
    for (int p = 0; p < m; ++p)
      for (int q = 0; q <= p; ++q) {
        (*hessian)(order_[p], order_[q]) = w[p * m + q];
        (*hessian)(order_[q], order_[p]) = w[p * m + q];
      }
  }


 public:
  /// The same by second-order forward mode (ad::HessianScalar): the
  /// previous kernel, kept for comparison (bench/bench_plant_kernels.cc).
  void WeightedHessianForward(const Parameters& params, const Eigen::VectorXd& x,
                              const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                              Eigen::VectorXd* f, Eigen::MatrixXd* jacobian,
                              Eigen::MatrixXd* hessian) const {
    (this->*kTable[nonlinear_.size()])(params, x, u, t, mu, f, jacobian, hessian);
  }

 private:
  static ad::HessianTape<kNv>& ThreadTape() {
    thread_local ad::HessianTape<kNv> tape;
    return tape;
  }
  static std::vector<double>& ThreadAdjoint() {
    thread_local std::vector<double> adjoint;
    return adjoint;
  }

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
  std::vector<std::vector<int>> jacobian_structure_;
  std::array<int, kNv> order_{};     // AD position -> variable index in v
  std::array<int, kNv> position_{};  // variable index in v -> AD position
};

}  // namespace nmpc
