#pragma once
// AdKernels<Model>: the AD kernels behind AutoDiffPlant (f, its Jacobian, and
// the Hessian of mu' f), all from the model's one templated Rhs.
//
// Structure. At construction the model's Rhs is run on ad::SparsityScalar
// (sparsity_scalar.h) at a few fixed points; the union of the outputs'
// `dep` sets is the Jacobian's sparsity and of their `nl` sets the set S of
// variables f is nonlinear in (m = |S|), from the operations, not from
// values. If Rhs compares a value that depends on an input (a branch, a
// saturation written with `if`), the operations of the other branch are not
// seen: the structure is then the dense one (every output depends on every
// variable, every variable nonlinear), which holds for every branch.
// The variables are numbered with S first.
//
// Time. A model that declares kTimeInvariant is checked at construction: f
// is evaluated at the probe points at several times, and a difference is a
// std::logic_error (the lane kernel below relies on the declaration).
//
//  * Linearize: forward mode, ad::GradientScalar<nv> (value + gradient).
//  * WeightedHessian: Rhs is recorded on a tape (ad::TapeScalar, tape_ad.h)
//    with forward tangents over all nv inputs (the Jacobian); one reverse
//    sweep of scalar adjoints weighted by mu, and one symmetric rank update
//    per nonlinear tape node over the nonlinear variables in that node's
//    support, give Hess_v(mu' f). Every entry outside S x S is structurally
//    zero. WeightedHessianOnly skips f and J and keeps the tangents m wide.
//  * NonlinearWeightedHessians: WeightedHessianOnly over S for several
//    points sharing u (an RK4 interval's stages), with Rhs recorded once on
//    ad::Lanes values (lanes.h) for up to 8 points: the tape's bookkeeping
//    is shared and the per-lane arithmetic runs in vector instructions.
//
// Storage. The kernels are const: everything an evaluation writes (the
// tapes and adjoints of the three value types, the lane counters) is in the
// caller's Workspace, passed to every Hessian kernel (AutoDiffPlant's
// PlantWorkspace holds one). PrepareWorkspace sizes its tapes for twice the
// length of this model's recording (measured once, at construction), so
// that evaluations do not allocate; results never depend on what a
// workspace held before.
//
// Every elementary function's derivatives come from the one table
// (expr/elementary.h, via elementary_ad.h). Timings: docs/performance.md
// (bench/bench_plant_kernels.cc).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/common/checks.h"
#include "nmpc_sim/models/gradient_scalar.h"
#include "nmpc_sim/models/sparsity_scalar.h"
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
    // Probe points: deterministic, spread over [-0.9, 0.9] and distinct per
    // component. The sets do not depend on them unless Rhs branches, which
    // the log detects.
    std::uint64_t nl = 0, state = 0x9E3779B97F4A7C15ull;
    std::array<std::uint64_t, kNx> dep{};
    ad::SparsityLog log;
    constexpr int kProbes = 3;
    std::array<Eigen::Matrix<double, kNx, 1>, kProbes> px;
    std::array<Eigen::Matrix<double, kNu, 1>, kProbes> pu;
    for (int point = 0; point < kProbes; ++point) {
      Eigen::Matrix<ad::SparsityScalar, kNx, 1> x;
      Eigen::Matrix<ad::SparsityScalar, kNu, 1> u;
      for (int i = 0; i < kNv; ++i) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        const double value = static_cast<double>(state >> 11) * 0x1.0p-53 * 1.8 - 0.9;
        if (i < kNx) {
          x(i) = ad::SparsityScalar::Variable(value, i, &log);
          px[point](i) = value;
        } else {
          u(i - kNx) = ad::SparsityScalar::Variable(value, i, &log);
          pu[point](i - kNx) = value;
        }
      }
      Eigen::Matrix<ad::SparsityScalar, kNx, 1> out;
      Model::Rhs(params, x, u, 0.1 * point, &out);
      for (int i = 0; i < kNx; ++i) {
        nl |= out(i).nl;
        dep[i] |= out(i).dep;
      }
    }
    const std::uint64_t all = kNv >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << kNv) - 1;
    branches_ = log.compared != 0;
    if (branches_) {
      nl = all;
      dep.fill(all);
    }
    if constexpr (kTimeInvariant) {
      for (int point = 0; point < kProbes; ++point) {
        Eigen::Matrix<double, kNx, 1> f0, f1;
        Model::Rhs(params, px[point], pu[point], 0.0, &f0);
        for (const double t : {0.37, -11.0, 1.0e4}) {
          Model::Rhs(params, px[point], pu[point], t, &f1);
          for (int i = 0; i < kNx; ++i)
            if (!(f0(i) == f1(i)) && !(std::isnan(f0(i)) && std::isnan(f1(i))))
              throw std::logic_error(std::string("plant '") + Model::TypeName() +
                                     "' declares kTimeInvariant but its right-hand side "
                                     "changes with t");
        }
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
    // The length of one recording (at a fixed point), for PrepareWorkspace.
    Workspace probe;
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(kNx, 0.3),
                          u = Eigen::VectorXd::Constant(kNu, 0.3), mu = Eigen::VectorXd::Ones(kNx);
    Eigen::VectorXd f;
    Eigen::MatrixXd jacobian, hessian;
    WeightedHessian(params, probe, x, u, 0.0, mu, &f, &jacobian, &hessian);
    recording_length_ = probe.template Get<double>().tape.size();
  }

  /// How a workspace's NonlinearWeightedHessians calls were evaluated
  /// (cumulative; for tests and benchmarks).
  struct LaneCounts {
    long lane_blocks = 0;    ///< blocks of points taped together on lanes
    long scalar_points = 0;  ///< points evaluated one at a time
  };

  /// Points per lane recording (NonlinearWeightedHessians).
  static constexpr int kLanes = 8;
  /// Lanes for the last few points (an RK4 substep's 4 stages).
  static constexpr int kFewLanes = 4;

  /// What the Hessian kernels write: per value type (double, kLanes and
  /// kFewLanes lanes) a tape and its adjoints, and the lane counters. Owned
  /// by the caller and used by one thread at a time; the kernels' results
  /// never depend on its earlier contents.
  class Workspace {
   public:
    LaneCounts lane_counts;

   private:
    friend class AdKernels;
    template <typename V>
    struct Recording {
      ad::HessianTape<kNv, V> tape;
      std::vector<V> adjoint;
    };
    template <typename V>
    Recording<V>& Get() {
      return std::get<Recording<V>>(recordings_);
    }
    std::tuple<Recording<double>, Recording<ad::Lanes<kLanes>>, Recording<ad::Lanes<kFewLanes>>>
        recordings_;
  };

  /// Sizes ws's tapes and adjoints for twice the length of this model's
  /// recording (plus 64 nodes), all three value types, so that its Hessian
  /// kernels do not allocate (a model that branches may record more on
  /// some path: that tape then grows once and keeps its storage).
  void PrepareWorkspace(Workspace* ws) const {
    PrepareRecording<double>(ws);
    PrepareRecording<ad::Lanes<kLanes>>(ws);
    PrepareRecording<ad::Lanes<kFewLanes>>(ws);
  }

  /// Sorted indices into v = [x; u] of the variables f is nonlinear in.
  const std::vector<int>& nonlinear_variables() const { return nonlinear_; }
  /// Rhs compares input-dependent values: the structure is the dense one.
  bool branches() const { return branches_; }
  /// Per output f_i, the sorted indices into v it depends on (structural).
  const std::vector<std::vector<int>>& jacobian_structure() const { return jacobian_structure_; }

  /// f, fx, fu by forward mode (GradientScalar<nv>).
  void Linearize(const Parameters& params, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                 double t, Eigen::VectorXd* f, Eigen::MatrixXd* fx, Eigen::MatrixXd* fu) const {
    using S = ad::GradientScalar<kNv>;
    Eigen::Matrix<S, kNx, 1> xa;
    Eigen::Matrix<S, kNu, 1> ua;
    for (int i = 0; i < kNx; ++i) xa(i).SetVariable(x(i), i);
    for (int j = 0; j < kNu; ++j) ua(j).SetVariable(u(j), kNx + j);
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
  void WeightedHessian(const Parameters& params, Workspace& ws, const Eigen::VectorXd& x,
                       const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                       Eigen::VectorXd* f, Eigen::MatrixXd* jacobian,
                       Eigen::MatrixXd* hessian) const {
    f->resize(kNx);
    jacobian->resize(kNx, kNv);
    hessian->setZero(kNv, kNv);
    const double* xs[1] = {x.data()};
    const double* mus[1] = {mu.data()};
    double* out[1] = {hessian->data()};
    TapedHessian<double, 1>(params, ws, xs, u.data(), t, mus, out, f->data(), jacobian->data(),
                            false);
  }

  /// Hess_v(mu' f) alone: the tangents then span only the m nonlinear
  /// variables, not all nv.
  void WeightedHessianOnly(const Parameters& params, Workspace& ws, const Eigen::VectorXd& x,
                           const Eigen::VectorXd& u, double t, const Eigen::VectorXd& mu,
                           Eigen::MatrixXd* hessian) const {
    hessian->setZero(kNv, kNv);
    const double* xs[1] = {x.data()};
    const double* mus[1] = {mu.data()};
    double* out[1] = {hessian->data()};
    TapedHessian<double, 1>(params, ws, xs, u.data(), t, mus, out, nullptr, nullptr, false);
  }

  /// Hess_S(mu_l' f)(x_l, u, t_l) over the nonlinear variables S for the
  /// points l < count = X.cols() that share the control u (the stages of
  /// one RK4 interval): block l of `hessians` (m x count m, columns l m ..)
  /// for column l of X and Mu, in the order of nonlinear_variables(). The
  /// points are taped kLanes (the last few kFewLanes) at a time on
  /// ad::Lanes values, so that one recording's bookkeeping serves several
  /// points and the arithmetic runs in vector instructions; each lane does
  /// WeightedHessianOnly's operations (a lane whose adjoint is zero where
  /// another's is not adds zeros the scalar kernel skips; a point whose
  /// result is not finite is redone one at a time), so the results agree
  /// to rounding (on this build the shipped plants' are bit-identical,
  /// tests/unit/test_models.cc). Lanes are used where the model is
  /// time-invariant (Model::kTimeInvariant) or the points share t; where a
  /// comparison in Rhs answers differently between lanes (the tape's
  /// divergence flag, lanes.h) those points are evaluated one at a time.
  /// ws.lane_counts counts which way each point went.
  void NonlinearWeightedHessians(const Parameters& params, Workspace& ws, const Eigen::MatrixXd& X,
                                 const Eigen::VectorXd& u, const double* t,
                                 const Eigen::MatrixXd& Mu, Eigen::MatrixXd* hessians) const {
    NMPC_DEMAND(X.rows() == kNx && Mu.rows() == kNx && Mu.cols() == X.cols() && u.size() == kNu &&
                (t != nullptr || X.cols() == 0));
    const int count = static_cast<int>(X.cols());
    const int m = static_cast<int>(nonlinear_.size());
    hessians->resize(m, count * m);  // every entry is written
    for (int first = 0; first < count;) {
      const int left = count - first;
      if (left > kFewLanes) {
        first +=
            LaneBlock<kLanes>(params, ws, X, u, t, Mu, first, std::min(kLanes, left), hessians);
      } else if (left > 1) {
        first += LaneBlock<kFewLanes>(params, ws, X, u, t, Mu, first, left, hessians);
      } else {
        first += LaneBlock<1>(params, ws, X, u, t, Mu, first, 1, hessians);
      }
    }
  }

 private:
  template <typename M, typename = void>
  struct TimeInvariant : std::false_type {};
  template <typename M>
  struct TimeInvariant<M, std::void_t<decltype(M::kTimeInvariant)>>
      : std::integral_constant<bool, M::kTimeInvariant> {};
  /// The model declares that Rhs does not read t.
  static constexpr bool kTimeInvariant = TimeInvariant<Model>::value;

  // NonlinearWeightedHessians for the c <= L points from `first` on L lanes
  // (lanes past c repeat the first point, with no output; L = 1: scalar).
  // Returns c.
  template <int L>
  int LaneBlock(const Parameters& params, Workspace& ws, const Eigen::MatrixXd& X,
                const Eigen::VectorXd& u, const double* t, const Eigen::MatrixXd& Mu, int first,
                int c, Eigen::MatrixXd* hessians) const {
    const int m = static_cast<int>(nonlinear_.size());
    const double* xs[L];
    const double* mus[L];
    double* out[L];
    bool same_time = true;
    for (int l = 0; l < L; ++l) {
      const int k = first + (l < c ? l : 0);
      xs[l] = X.col(k).data();
      mus[l] = Mu.col(k).data();
      out[l] = l < c ? hessians->data() + static_cast<std::size_t>(k) * m * m : nullptr;
      same_time = same_time && t[k] == t[first];
    }
    LaneCounts& counts = ws.lane_counts;
    if constexpr (L > 1) {
      if ((kTimeInvariant || same_time) &&
          TapedHessian<ad::Lanes<L>, L>(params, ws, xs, u.data(), t[first], mus, out, nullptr,
                                        nullptr, true)) {
        ++counts.lane_blocks;
        // A lane whose adjoint is zero where another's is not adds 0 * d;
        // with an infinite partial (sqrt at 0) that is NaN where the scalar
        // kernel skips the node: such points are redone one at a time.
        for (int l = 0; l < c; ++l) {
          const double* h = out[l];
          bool finite = true;  // (& rather than &&: no branch per entry)
          for (int e = 0; e < m * m; ++e) finite &= std::isfinite(h[e]);
          if (!finite) {
            ++counts.scalar_points;
            TapedHessian<double, 1>(params, ws, xs + l, u.data(), t[first + l], mus + l, out + l,
                                    nullptr, nullptr, true);
          }
        }
        return c;
      }
    }
    counts.scalar_points += c;
    for (int l = 0; l < c; ++l)
      TapedHessian<double, 1>(params, ws, xs + l, u.data(), t[first + l], mus + l, out + l, nullptr,
                              nullptr, true);
    return c;
  }

  static double Lane(double v, int) { return v; }
  template <int L>
  static double Lane(const ad::Lanes<L>& v, int l) {
    return v[l];
  }
  template <typename V, int L>
  static V Gather(const double* const* p, int i) {
    V v;
    if constexpr (L == 1) {
      v = p[0][i];
    } else {
      for (int l = 0; l < L; ++l) v[l] = p[l][i];
    }
    return v;
  }

  // The taped Hessian of mu' f for L points at once (V = ad::Lanes<L>) or
  // one (V = double, L = 1), recorded on ws's tape for V: x and mu of point
  // l at xs[l], mus[l]; its
  // Hessian goes to out[l] (null: not wanted), column-major: over S (m x m,
  // every entry written) if `over_nonlinear`, else nv x nv with only the
  // S x S entries written (the rest zero on entry). f and jacobian
  // (column-major nx x nv) are both set (only with L = 1) or both null (then
  // the tangents are m wide). Returns false, with nothing written, when the
  // lanes took different branches.
  template <typename V, int L>
  bool TapedHessian(const Parameters& params, Workspace& ws, const double* const* xs,
                    const double* u, double t, const double* const* mus, double* const* out,
                    double* f, double* jacobian, bool over_nonlinear) const {
    using S = ad::TapeScalar<kNv, V>;
    typename Workspace::template Recording<V>& recording = ws.template Get<V>();
    ad::HessianTape<kNv, V>& tape = recording.tape;
    std::vector<V>& adjoint = recording.adjoint;
    const int m = static_cast<int>(nonlinear_.size());
    tape.Clear(jacobian ? kNv : m);
    Eigen::Matrix<S, kNx, 1> xa;
    Eigen::Matrix<S, kNu, 1> ua;
    for (int i = 0; i < kNx; ++i) xa(i) = S(Gather<V, L>(xs, i), tape.Leaf(position_[i]), &tape);
    for (int j = 0; j < kNu; ++j) ua(j) = S(V(u[j]), tape.Leaf(position_[kNx + j]), &tape);
    Eigen::Matrix<S, kNx, 1> out_f;
    Model::Rhs(params, xa, ua, t, &out_f);
    if (tape.diverged()) return false;
    const int size = tape.size();
    if (static_cast<int>(adjoint.size()) < size) adjoint.resize(size);
    if (size > 0)  // V is double or an array of doubles
      std::memset(static_cast<void*>(adjoint.data()), 0,
                  sizeof(V) * static_cast<std::size_t>(size));
    for (int i = 0; i < kNx; ++i) {
      if (jacobian) {
        f[i] = Lane(out_f(i).v, 0);
        for (int j = 0; j < kNv; ++j)
          jacobian[j * kNx + i] =
              out_f(i).i < 0 ? 0.0 : Lane(tape.tangent(out_f(i).i)[position_[j]], 0);
      }
      if (out_f(i).i >= 0) adjoint[out_f(i).i] += Gather<V, L>(mus, i);
    }
    // Reverse sweep and the local second-order terms, abar_n T_n' d2phi_n T_n,
    // over the nonlinear variables (the first m tangent entries) in the
    // node's support only.
    const std::uint64_t nonlinear_mask = m >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << m) - 1;
    V w[kNv * kNv];  // lower triangle, row-major m x m
    for (int k = 0; k < m * m; ++k) w[k] = 0.0;
    int support[kNv];
    for (int n = size - 1; n >= 0; --n) {
      const V abar = adjoint[n];
      if (ad::AllZero(abar)) continue;
      const auto& node = tape.node(n);
      if (node.a >= 0) adjoint[node.a] += node.da * abar;
      if (node.b >= 0) adjoint[node.b] += node.db * abar;
      using Node = typename ad::HessianTape<kNv, V>::Node;
      if (node.kind == Node::kLinear || (node.kind == Node::kCurved && ad::AllZero(node.daa) &&
                                         ad::AllZero(node.dab) && ad::AllZero(node.dbb)))
        continue;
      int c = 0;
      for (std::uint64_t bits = node.support & nonlinear_mask; bits != 0; bits &= bits - 1)
        support[c++] = __builtin_ctzll(bits);  // ascending
      const auto& ta = tape.tangent(node.a);
      if (node.kind == Node::kProduct) {  // abar (ta tb' + tb ta')
        const auto& tb = tape.tangent(node.b);
        for (int i = 0; i < c; ++i) {
          const int p = support[i];
          const V ap = abar * tb[p], bp = abar * ta[p];
          for (int j = 0; j <= i; ++j) {
            const int q = support[j];
            w[p * m + q] += ap * ta[q] + bp * tb[q];
          }
        }
        continue;
      }
      if (node.b < 0) {
        const V cc = abar * node.daa;
        for (int i = 0; i < c; ++i) {
          const int p = support[i];
          const V cp = cc * ta[p];
          for (int j = 0; j <= i; ++j) w[p * m + support[j]] += cp * ta[support[j]];
        }
        continue;
      }
      const auto& tb = tape.tangent(node.b);
      const V caa = abar * node.daa, cab = abar * node.dab, cbb = abar * node.dbb;
      for (int i = 0; i < c; ++i) {
        const int p = support[i];
        const V ap = caa * ta[p] + cab * tb[p], bp = cab * ta[p] + cbb * tb[p];
        for (int j = 0; j <= i; ++j) {
          const int q = support[j];
          w[p * m + q] += ap * ta[q] + bp * tb[q];
        }
      }
    }
    for (int l = 0; l < L; ++l) {
      double* h = out[l];
      if (!h) continue;
      for (int p = 0; p < m; ++p)
        for (int q = 0; q <= p; ++q) {
          const double value = Lane(w[p * m + q], l);
          if (over_nonlinear) {
            h[q * m + p] = value;
            h[p * m + q] = value;
          } else {
            h[order_[q] * kNv + order_[p]] = value;
            h[order_[p] * kNv + order_[q]] = value;
          }
        }
    }
    return true;
  }

  template <typename V>
  void PrepareRecording(Workspace* ws) const {
    const int n = 2 * recording_length_ + 64;
    typename Workspace::template Recording<V>& recording = ws->template Get<V>();
    recording.tape.Preallocate(n);
    if (static_cast<int>(recording.adjoint.size()) < n) recording.adjoint.resize(n);
  }

  int recording_length_ = 0;  // tape nodes of one recording at the constructor's probe point

  std::vector<int> nonlinear_;
  bool branches_ = false;
  std::vector<std::vector<int>> jacobian_structure_;
  std::array<int, kNv> order_{};     // AD position -> variable index in v
  std::array<int, kNv> position_{};  // variable index in v -> AD position
};

}  // namespace nmpc
