#include "nmpc_sim/solvers/stagewise_qp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Cholesky>

namespace nmpc {

using Status = StagewiseQpSolution::Status;

namespace {

constexpr double kInfinity = 1e20;  // |bound| >= this is absent, like +-inf
constexpr int kDyn = Eigen::Dynamic;
constexpr int SumDims(int a, int b) { return (a == kDyn || b == kDyn) ? kDyn : a + b; }

bool Finite(double v) { return std::isfinite(v); }

// Small dense products on fixed-size blocks: d (=, +=, -=) l * r, one result
// column at a time, accumulated in a fixed-size vector (in registers) from
// the columns of l broadcast by the entries of r, without the packing of
// operands that Eigen's general product kernel does; dynamic sizes use
// Eigen's product.
enum class Acc { kSet, kAdd, kSub };
template <Acc kAcc, typename Dst, typename L, typename R>
inline void Product(Dst&& d, const L& l, const R& r) {
  constexpr bool kFixed =
      L::RowsAtCompileTime != kDyn && L::ColsAtCompileTime != kDyn && R::ColsAtCompileTime != kDyn;
  if constexpr (kFixed) {
    using Col = Eigen::Matrix<double, L::RowsAtCompileTime, 1>;
    for (int j = 0; j < R::ColsAtCompileTime; ++j) {
      Col c;
      if constexpr (kAcc == Acc::kSet) c.noalias() = l.col(0) * r(0, j);
      else c = d.col(j);
      for (int p = kAcc == Acc::kSet ? 1 : 0; p < L::ColsAtCompileTime; ++p) {
        if constexpr (kAcc == Acc::kSub) c.noalias() -= l.col(p) * r(p, j);
        else c.noalias() += l.col(p) * r(p, j);
      }
      d.col(j) = c;
    }
  } else {
    if constexpr (kAcc == Acc::kSet) d.noalias() = l * r;
    else if constexpr (kAcc == Acc::kAdd) d.noalias() += l * r;
    else d.noalias() -= l * r;
  }
}

template <typename Vec>
bool SizeIs(const std::vector<Vec>& v, size_t n, int rows, int cols) {
  if (v.size() != n) return false;
  for (const auto& m : v)
    if (m.rows() != rows || m.cols() != cols) return false;
  return true;
}

}  // namespace

bool StagewiseQpDims::IsValid(std::string* error) const {
  std::string e;
  if (nx < 1) e = fmt::format("nx must be >= 1, found {}", nx);
  else if (nu < 1) e = fmt::format("nu must be >= 1, found {}", nu);
  else if (N < 1) e = fmt::format("N must be >= 1, found {}", N);
  else if (ng < 0) e = fmt::format("ng must be >= 0, found {}", ng);
  else if (ng_N < 0) e = fmt::format("ng_N must be >= 0, found {}", ng_N);
  if (error) *error = e;
  return e.empty();
}

StagewiseQp::StagewiseQp(const StagewiseQpDims& d) {
  const double inf = std::numeric_limits<double>::infinity();
  A.assign(d.N, Eigen::MatrixXd::Zero(d.nx, d.nx));
  B.assign(d.N, Eigen::MatrixXd::Zero(d.nx, d.nu));
  b.assign(d.N, Eigen::VectorXd::Zero(d.nx));
  Q.assign(d.N + 1, Eigen::MatrixXd::Zero(d.nx, d.nx));
  S.assign(d.N, Eigen::MatrixXd::Zero(d.nu, d.nx));
  R.assign(d.N, Eigen::MatrixXd::Zero(d.nu, d.nu));
  q.assign(d.N + 1, Eigen::VectorXd::Zero(d.nx));
  r.assign(d.N, Eigen::VectorXd::Zero(d.nu));
  lx.assign(d.N + 1, Eigen::VectorXd::Constant(d.nx, -inf));
  ux.assign(d.N + 1, Eigen::VectorXd::Constant(d.nx, inf));
  lu.assign(d.N, Eigen::VectorXd::Constant(d.nu, -inf));
  uu.assign(d.N, Eigen::VectorXd::Constant(d.nu, inf));
  C.assign(d.N, Eigen::MatrixXd::Zero(d.ng, d.nx));
  C.push_back(Eigen::MatrixXd::Zero(d.ng_N, d.nx));
  D.assign(d.N, Eigen::MatrixXd::Zero(d.ng, d.nu));
  lg.assign(d.N, Eigen::VectorXd::Constant(d.ng, -inf));
  lg.push_back(Eigen::VectorXd::Constant(d.ng_N, -inf));
  ug.assign(d.N, Eigen::VectorXd::Constant(d.ng, inf));
  ug.push_back(Eigen::VectorXd::Constant(d.ng_N, inf));
  x0 = Eigen::VectorXd::Zero(d.nx);
}

bool StagewiseQp::HasShape(const StagewiseQpDims& d, std::string* error) const {
  const size_t n = d.N, n1 = d.N + 1;
  const char* bad = nullptr;
  if (!SizeIs(A, n, d.nx, d.nx)) bad = "A";
  else if (!SizeIs(B, n, d.nx, d.nu)) bad = "B";
  else if (!SizeIs(b, n, d.nx, 1)) bad = "b";
  else if (!SizeIs(Q, n1, d.nx, d.nx)) bad = "Q";
  else if (!SizeIs(S, n, d.nu, d.nx)) bad = "S";
  else if (!SizeIs(R, n, d.nu, d.nu)) bad = "R";
  else if (!SizeIs(q, n1, d.nx, 1)) bad = "q";
  else if (!SizeIs(r, n, d.nu, 1)) bad = "r";
  else if (!SizeIs(lx, n1, d.nx, 1)) bad = "lx";
  else if (!SizeIs(ux, n1, d.nx, 1)) bad = "ux";
  else if (!SizeIs(lu, n, d.nu, 1)) bad = "lu";
  else if (!SizeIs(uu, n, d.nu, 1)) bad = "uu";
  else if (C.size() != n1 ||
           !std::all_of(C.begin(), C.end() - 1,
                        [&](const auto& m) { return m.rows() == d.ng && m.cols() == d.nx; }) ||
           C.back().rows() != d.ng_N || C.back().cols() != d.nx)
    bad = "C";
  else if (!SizeIs(D, n, d.ng, d.nu)) bad = "D";
  else if (lg.size() != n1 ||
           !std::all_of(lg.begin(), lg.end() - 1,
                        [&](const auto& v) { return v.size() == d.ng; }) ||
           lg.back().size() != d.ng_N)
    bad = "lg";
  else if (ug.size() != n1 ||
           !std::all_of(ug.begin(), ug.end() - 1,
                        [&](const auto& v) { return v.size() == d.ng; }) ||
           ug.back().size() != d.ng_N)
    bad = "ug";
  else if (x0.size() != d.nx) bad = "x0";
  if (error)
    *error = bad ? fmt::format("stagewise QP member {} does not have the dims' shape", bad) : "";
  return bad == nullptr;
}

StagewiseQpSolution::StagewiseQpSolution(const StagewiseQpDims& d) {
  x.assign(d.N + 1, Eigen::VectorXd::Zero(d.nx));
  u.assign(d.N, Eigen::VectorXd::Zero(d.nu));
  pi.assign(d.N, Eigen::VectorXd::Zero(d.nx));
  lambda_x0 = Eigen::VectorXd::Zero(d.nx);
  lam_lx.assign(d.N + 1, Eigen::VectorXd::Zero(d.nx));
  lam_ux.assign(d.N + 1, Eigen::VectorXd::Zero(d.nx));
  lam_lu.assign(d.N, Eigen::VectorXd::Zero(d.nu));
  lam_uu.assign(d.N, Eigen::VectorXd::Zero(d.nu));
  lam_lg.assign(d.N, Eigen::VectorXd::Zero(d.ng));
  lam_lg.push_back(Eigen::VectorXd::Zero(d.ng_N));
  lam_ug.assign(d.N, Eigen::VectorXd::Zero(d.ng));
  lam_ug.push_back(Eigen::VectorXd::Zero(d.ng_N));
}

namespace {

bool SolutionHasShape(const StagewiseQpSolution& s, const StagewiseQpDims& d) {
  const size_t n = d.N, n1 = d.N + 1;
  auto rows_ok = [](const std::vector<Eigen::VectorXd>& v, size_t count, int last, int others) {
    if (v.size() != count) return false;
    for (size_t i = 0; i < count; ++i)
      if (v[i].size() != (i + 1 == count ? last : others)) return false;
    return true;
  };
  return SizeIs(s.x, n1, d.nx, 1) && SizeIs(s.u, n, d.nu, 1) && SizeIs(s.pi, n, d.nx, 1) &&
         s.lambda_x0.size() == d.nx && SizeIs(s.lam_lx, n1, d.nx, 1) &&
         SizeIs(s.lam_ux, n1, d.nx, 1) && SizeIs(s.lam_lu, n, d.nu, 1) &&
         SizeIs(s.lam_uu, n, d.nu, 1) && rows_ok(s.lam_lg, n1, d.ng_N, d.ng) &&
         rows_ok(s.lam_ug, n1, d.ng_N, d.ng);
}

}  // namespace

const char* ToString(Status status) {
  switch (status) {
    case Status::kNotSolved:
      return "not_solved";
    case Status::kConverged:
      return "converged";
    case Status::kMaxIterations:
      return "max_iter";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kNumericalFailure:
      return "numerical_failure";
    case Status::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

bool StagewiseQpSolver::Options::IsValid(std::string* error) const {
  std::string e;
  if (!(tol > 0.0 && Finite(tol))) e = fmt::format("tol must be > 0, found {}", tol);
  else if (max_iter < 1) e = fmt::format("max_iter must be >= 1, found {}", max_iter);
  else if (!(mu0 > 0.0 && Finite(mu0))) e = fmt::format("mu0 must be > 0, found {}", mu0);
  else if (!(fraction_to_boundary > 0.0 && fraction_to_boundary < 1.0))
    e = fmt::format("fraction_to_boundary must be in (0, 1), found {}", fraction_to_boundary);
  else if (!(regularization >= 0.0 && Finite(regularization)))
    e = fmt::format("regularization must be >= 0, found {}", regularization);
  else if (!(infeasible_dual_limit > 0.0))
    e = fmt::format("infeasible_dual_limit must be > 0, found {}", infeasible_dual_limit);
  else if (!(warm_start_floor > 0.0 && Finite(warm_start_floor)))
    e = fmt::format("warm_start_floor must be > 0, found {}", warm_start_floor);
  if (error) *error = e;
  return e.empty();
}

class StagewiseQpSolver::Kernel {
 public:
  virtual ~Kernel() = default;
  virtual Status Solve(const StagewiseQp& qp, StagewiseQpSolution* sol, WarmStart warm) = 0;
  virtual bool fixed_size() const = 0;
};

namespace {

// The IPM on blocks of compile-time size NX, NU (or Eigen::Dynamic).
template <int NX, int NU>
class RiccatiIpm final : public StagewiseQpSolver::Kernel {
  static constexpr int NV = SumDims(NX, NU);
  using MatX = Eigen::Matrix<double, NX, NX>;
  using MatU = Eigen::Matrix<double, NU, NU>;
  using MatV = Eigen::Matrix<double, NV, NV>;
  using MatXV = Eigen::Matrix<double, NX, NV>;
  using MatUX = Eigen::Matrix<double, NU, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;
  using MatVX = Eigen::Matrix<double, NV, NX>;
  using MatGV = Eigen::Matrix<double, kDyn, NV>;
  using MatGX = Eigen::Matrix<double, kDyn, NX>;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using VecV = Eigen::Matrix<double, NV, 1>;
  using Options = StagewiseQpSolver::Options;
  using WarmStart = StagewiseQpSolver::WarmStart;

  // Stage k < N: v = [x; u].
  struct Stage {
    MatXV AB;   // [A B]
    MatVX ABt;  // [A B]'
    VecX b;
    MatV H;       // [Q S'; S R]
    VecV h;       // [q; r]
    MatGV CD, W;  // [C D]; W = diag(Sigma_g) [C D]
    VecV v, dv, grad, rhs, hbar;
    VecX pi, dpi, c, P_c, p;
    MatX P;        // cost-to-go Hessian of this stage's x
    MatU L;        // Cholesky factor of Rbar (lower triangle)
    MatXU Yt, Kt;  // Hbar_xu L^-T, and K' = -Hbar_xu Rbar^-1
    VecU kff;
  };

 public:
  RiccatiIpm(const StagewiseQpDims& d, const Options& o)
      : d_(d), o_(o), nx_(d.nx), nu_(d.nu), nv_(d.nx + d.nu), st_(d.N) {
    for (Stage& s : st_) {
      s.AB.resize(nx_, nv_);
      s.ABt.resize(nv_, nx_);
      s.b.resize(nx_);
      s.H.resize(nv_, nv_);
      s.h.resize(nv_);
      s.CD.resize(d.ng, nv_);
      s.W.resize(d.ng, nv_);
      for (VecV* v : {&s.v, &s.dv, &s.grad, &s.rhs, &s.hbar}) v->setZero(nv_);
      for (VecX* v : {&s.pi, &s.dpi, &s.c, &s.P_c, &s.p}) v->setZero(nx_);
      s.P.resize(nx_, nx_);
      s.L.setZero(nu_, nu_);
      s.Yt.setZero(nx_, nu_);
      s.Kt.setZero(nx_, nu_);
      s.kff.setZero(nu_);
    }
    QN_.resize(nx_, nx_);
    qN_.resize(nx_);
    CN_.resize(d.ng_N, nx_);
    WN_.resize(d.ng_N, nx_);
    for (VecX* v : {&xN_, &dxN_, &gradN_, &rhsN_, &pN_, &xn_}) v->setZero(nx_);
    PN_.resize(nx_, nx_);
    Hbar_.resize(nv_, nv_);
    M_.resize(nx_, nv_);
    x0_.resize(nx_);
    if constexpr (NX == kDyn) chol0_.compute(MatX::Identity(nx_, nx_));
    // Inequality rows, stacked: stage k < N: [x; u; C x + D u], stage N: [x; C x].
    off_.resize(d.N + 1);
    int m = 0;
    for (int k = 0; k <= d.N; ++k) {
      off_[k] = m;
      m += k < d.N ? nv_ + d.ng : nx_ + d.ng_N;
    }
    for (Eigen::VectorXd* v : {&lo_, &up_,  &ml_,  &mu_,  &sl_,  &su_,  &ll_,  &lu_,  &rpl_, &rpu_,
                               &gv_, &dgv_, &dsl_, &dsu_, &dll_, &dlu_, &rcl_, &rcu_, &sig_, &w_})
      v->setZero(m);
  }

  bool fixed_size() const override { return NX != kDyn; }

  Status Solve(const StagewiseQp& qp, StagewiseQpSolution* sol, WarmStart warm) override {
    sol->iterations = 0;
    sol->message = "";
    Status status = Load(qp, &sol->message);
    sol->status = status;
    if (status != Status::kNotSolved) {  // nothing iterated: the guess stays
      const double inf = std::numeric_limits<double>::infinity();
      sol->kkt_residual = sol->stationarity = sol->equality = sol->inequality = inf;
      sol->complementarity = sol->objective = inf;
      return status;
    }
    Initialize(*sol, warm);
    sol->status = status = Iterate(sol);
    Store(sol);
    return status;
  }

 private:
  // ---- block views ---------------------------------------------------------
  template <typename V>
  auto Xp(V&& v) const {
    return v.template head<NX>(nx_);
  }
  template <typename V>
  auto Up(V&& v) const {
    return v.template segment<NU>(nx_, nu_);
  }
  template <typename V>
  auto Box(V&& v, int k) const {
    return v.template segment<NV>(off_[k], nv_);
  }
  template <typename V>
  auto Gen(V&& v, int k) const {
    return v.segment(off_[k] + nv_, d_.ng);
  }
  template <typename V>
  auto BoxN(V&& v) const {
    return v.template segment<NX>(off_[d_.N], nx_);
  }
  template <typename V>
  auto GenN(V&& v) const {
    return v.segment(off_[d_.N] + nx_, d_.ng_N);
  }
  const MatX& Pnext(int k) const { return k + 1 < d_.N ? st_[k + 1].P : PN_; }
  const VecX& pnext(int k) const { return k + 1 < d_.N ? st_[k + 1].p : pN_; }
  const VecX& Xnext(int k) {
    if (k + 1 < d_.N) {
      xn_ = Xp(st_[k + 1].v);
      return xn_;
    }
    return xN_;
  }

  // ---- data ----------------------------------------------------------------
  Status Load(const StagewiseQp& qp, const char** message) {
    bool finite = qp.x0.allFinite();
    for (int k = 0; k < d_.N; ++k) {
      Stage& s = st_[k];
      s.AB.template leftCols<NX>(nx_) = qp.A[k];
      s.AB.template rightCols<NU>(nu_) = qp.B[k];
      s.ABt = s.AB.transpose();
      s.b = qp.b[k];
      s.H.template topLeftCorner<NX, NX>(nx_, nx_) = qp.Q[k];
      s.H.template bottomLeftCorner<NU, NX>(nu_, nx_) = qp.S[k];
      s.H.template topRightCorner<NX, NU>(nx_, nu_) = qp.S[k].transpose();
      s.H.template bottomRightCorner<NU, NU>(nu_, nu_) = qp.R[k];
      Xp(s.h) = qp.q[k];
      Up(s.h) = qp.r[k];
      s.CD.leftCols(nx_) = qp.C[k];
      s.CD.rightCols(nu_) = qp.D[k];
      finite = finite && s.AB.allFinite() && s.b.allFinite() && s.H.allFinite() &&
               s.h.allFinite() && s.CD.allFinite();
      auto lo = Box(lo_, k), up = Box(up_, k);
      Xp(lo) = qp.lx[k];
      Up(lo) = qp.lu[k];
      Xp(up) = qp.ux[k];
      Up(up) = qp.uu[k];
      Gen(lo_, k) = qp.lg[k];
      Gen(up_, k) = qp.ug[k];
    }
    QN_ = qp.Q[d_.N];
    qN_ = qp.q[d_.N];
    CN_ = qp.C[d_.N];
    finite = finite && QN_.allFinite() && qN_.allFinite() && CN_.allFinite();
    BoxN(lo_) = qp.lx[d_.N];
    BoxN(up_) = qp.ux[d_.N];
    GenN(lo_) = qp.lg[d_.N];
    GenN(up_) = qp.ug[d_.N];
    x0_ = qp.x0;
    if (!finite) {
      *message = "the QP data (A, B, b, Q, S, R, q, r, C, D or x0) has a NaN or infinite entry";
      return Status::kInvalidInput;
    }
    // Masks of the bounds that exist.
    const int m = static_cast<int>(lo_.size());
    num_ineq_ = 0;
    for (int i = 0; i < m; ++i) {
      if (std::isnan(lo_[i]) || std::isnan(up_[i])) {
        *message = "a bound is NaN";
        return Status::kInvalidInput;
      }
      if (lo_[i] >= kInfinity || up_[i] <= -kInfinity) {
        *message = "a lower bound is +inf or an upper bound is -inf";
        return Status::kInfeasible;
      }
      ml_[i] = lo_[i] > -kInfinity ? 1.0 : 0.0;
      mu_[i] = up_[i] < kInfinity ? 1.0 : 0.0;
      if (lo_[i] > up_[i]) {
        *message = "a lower bound exceeds its upper bound";
        return Status::kInfeasible;
      }
    }
    if (d_.x0_fixed) {
      for (int i = 0; i < nx_; ++i) {
        const int j = off_[0] + i;
        if ((ml_[j] != 0.0 && x0_[i] < lo_[j] - o_.tol) ||
            (mu_[j] != 0.0 && x0_[i] > up_[j] + o_.tol)) {
          *message = "the fixed initial state is outside the bounds of x_0";
          return Status::kInfeasible;
        }
        ml_[j] = mu_[j] = 0.0;  // not constraints of the QP
      }
    }
    for (int i = 0; i < m; ++i) {
      if (ml_[i] == 0.0) lo_[i] = 0.0;
      if (mu_[i] == 0.0) up_[i] = 0.0;
      num_ineq_ += static_cast<int>(ml_[i] + mu_[i]);
    }
    return Status::kNotSolved;
  }

  void ComputeGv() {
    for (int k = 0; k < d_.N; ++k) {
      Box(gv_, k) = st_[k].v;
      if (d_.ng) Gen(gv_, k).noalias() = st_[k].CD * st_[k].v;
    }
    BoxN(gv_) = xN_;
    if (d_.ng_N) GenN(gv_).noalias() = CN_ * xN_;
  }
  void ComputeGdv() {
    for (int k = 0; k < d_.N; ++k) {
      Box(dgv_, k) = st_[k].dv;
      if (d_.ng) Gen(dgv_, k).noalias() = st_[k].CD * st_[k].dv;
    }
    BoxN(dgv_) = dxN_;
    if (d_.ng_N) GenN(dgv_).noalias() = CN_ * dxN_;
  }

  void Initialize(const StagewiseQpSolution& sol, WarmStart warm) {
    const bool primal = warm != WarmStart::kCold, dual = warm == WarmStart::kPrimalDual;
    for (int k = 0; k < d_.N; ++k) {
      Stage& s = st_[k];
      if (primal) {
        Xp(s.v) = sol.x[k];
        Up(s.v) = sol.u[k];
      } else {
        s.v.setZero();
      }
      if (dual) s.pi = sol.pi[k];
      else s.pi.setZero();
    }
    if (primal) xN_ = sol.x[d_.N];
    else xN_.setZero();
    if (d_.x0_fixed) Xp(st_[0].v) = x0_;
    ComputeGv();
    const double s0 = std::sqrt(o_.mu0), floor = o_.warm_start_floor;
    if (dual) {
      for (int k = 0; k <= d_.N; ++k) {
        auto set = [&](Eigen::VectorXd& flat, const Eigen::VectorXd& x, int at) {
          flat.segment(off_[k] + at, x.size()) = x;
        };
        set(ll_, sol.lam_lx[k], 0);
        set(lu_, sol.lam_ux[k], 0);
        if (k < d_.N) {
          set(ll_, sol.lam_lu[k], nx_);
          set(lu_, sol.lam_uu[k], nx_);
        }
        set(ll_, sol.lam_lg[k], k < d_.N ? nv_ : nx_);
        set(lu_, sol.lam_ug[k], k < d_.N ? nv_ : nx_);
      }
    }
    for (int i = 0; i < static_cast<int>(lo_.size()); ++i) {
      const double smin = dual ? floor : s0;
      sl_[i] = ml_[i] != 0.0 ? std::max(gv_[i] - lo_[i], smin) : 1.0;
      su_[i] = mu_[i] != 0.0 ? std::max(up_[i] - gv_[i], smin) : 1.0;
      if (dual) {
        ll_[i] = ml_[i] != 0.0 ? std::max(ll_[i], floor) : 0.0;
        lu_[i] = mu_[i] != 0.0 ? std::max(lu_[i], floor) : 0.0;
      } else {
        ll_[i] = ml_[i] * o_.mu0 / sl_[i];
        lu_[i] = mu_[i] * o_.mu0 / su_[i];
      }
    }
  }

  // ---- residuals -----------------------------------------------------------
  // grad = H v + h + G'(lam_u - lam_l) (the stationarity without the
  // dynamics multipliers), the dynamics residual c, the slack residuals,
  // and the KKT measures.
  void Residuals(StagewiseQpSolution* sol) {
    ComputeGv();
    rpl_ = ml_.cwiseProduct(gv_ - lo_ - sl_);
    rpu_ = mu_.cwiseProduct(up_ - gv_ - su_);
    w_ = lu_ - ll_;  // scratch: G' (lam_u - lam_l)
    double stat = 0.0, eq = 0.0;
    for (int k = 0; k < d_.N; ++k) {
      Stage& s = st_[k];
      Product<Acc::kSet>(s.grad, s.H, s.v);
      s.grad += s.h + Box(w_, k);
      if (d_.ng) s.grad.noalias() += s.CD.transpose() * Gen(w_, k);
      Product<Acc::kSet>(s.c, s.AB, s.v);
      s.c += s.b - Xnext(k);
      eq = std::max(eq, s.c.template lpNorm<Eigen::Infinity>());
      s.hbar = s.grad;  // scratch: the stationarity
      Product<Acc::kAdd>(s.hbar, s.ABt, s.pi);
      if (k > 0) Xp(s.hbar) -= st_[k - 1].pi;
      if (k == 0 && d_.x0_fixed) {
        if (sol) sol->lambda_x0 = Xp(s.hbar);
        Xp(s.hbar).setZero();
      }
      stat = std::max(stat, s.hbar.template lpNorm<Eigen::Infinity>());
    }
    gradN_.noalias() = QN_ * xN_;
    gradN_ += qN_ + BoxN(w_);
    if (d_.ng_N) gradN_.noalias() += CN_.transpose() * GenN(w_);
    stat = std::max(stat, (gradN_ - st_[d_.N - 1].pi).template lpNorm<Eigen::Infinity>());
    stationarity_ = stat;
    equality_ = eq;
    inequality_ =
        std::max(rpl_.template lpNorm<Eigen::Infinity>(), rpu_.template lpNorm<Eigen::Infinity>());
    double comp = 0.0, sum = 0.0;
    for (int i = 0; i < static_cast<int>(sl_.size()); ++i) {
      const double a = sl_[i] * ll_[i], b = su_[i] * lu_[i];
      comp = std::max(comp, std::max(a, b));
      sum += a + b;
    }
    complementarity_ = comp;
    mu_avg_ = num_ineq_ ? sum / num_ineq_ : 0.0;
    kkt_ = std::max(std::max(stationarity_, equality_), std::max(inequality_, complementarity_));
  }

  // ---- the Newton system ---------------------------------------------------
  // delta: absolute regularisation of the whole diagonal; rel: of the
  // diagonal of Rbar relative to its own size (the rescue for rounding when
  // Sigma is huge near convergence).
  bool Factorize(double delta, double rel) {
    sig_ = ml_.cwiseProduct(ll_.cwiseQuotient(sl_)) + mu_.cwiseProduct(lu_.cwiseQuotient(su_));
    PN_ = QN_;
    PN_.diagonal() += BoxN(sig_) + VecX::Constant(nx_, delta);
    if (d_.ng_N) {
      WN_.noalias() = GenN(sig_).asDiagonal() * CN_;
      PN_.noalias() += CN_.transpose() * WN_;
    }
    for (int k = d_.N - 1; k >= 0; --k) {
      Stage& s = st_[k];
      Hbar_ = s.H;
      Hbar_.diagonal() += Box(sig_, k) + VecV::Constant(nv_, delta);
      if (d_.ng) {
        s.W.noalias() = Gen(sig_, k).asDiagonal() * s.CD;
        Hbar_.noalias() += s.CD.transpose() * s.W;
      }
      // Hbar += [A B]' P_{k+1} [A B], by blocks (the symmetric u-x block
      // once). With x_0 fixed, stage 0 needs only Rbar (dx_0 = 0: neither
      // P_0 nor K_0 is used).
      const bool full = k > 0 || !d_.x0_fixed;
      auto Mx = M_.template leftCols<NX>(nx_);
      auto Mu = M_.template rightCols<NU>(nu_);
      Product<Acc::kSet>(Mu, Pnext(k), s.AB.template rightCols<NU>(nu_));
      Product<Acc::kAdd>(Hbar_.template bottomRightCorner<NU, NU>(nu_, nu_),
                         s.ABt.template bottomRows<NU>(nu_), Mu);
      if (full) {
        Product<Acc::kSet>(Mx, Pnext(k), s.AB.template leftCols<NX>(nx_));
        Product<Acc::kAdd>(Hbar_.template topLeftCorner<NX, NX>(nx_, nx_),
                           s.ABt.template topRows<NX>(nx_), Mx);
        Product<Acc::kAdd>(Hbar_.template topRightCorner<NX, NU>(nx_, nu_),
                           s.ABt.template topRows<NX>(nx_), Mu);
      }
      // Rbar = L L' (Cholesky, unblocked: nu is small), Yt = Hbar_xu L^-T,
      // P = Hbar_xx - Yt Yt', K' = -Yt L^-1.
      s.L = Hbar_.template bottomRightCorner<NU, NU>(nu_, nu_);
      s.Yt = Hbar_.template topRightCorner<NX, NU>(nx_, nu_);
      for (int j = 0; j < nu_; ++j) {
        double dj = s.L(j, j) + rel * std::abs(s.L(j, j));
        for (int i = 0; i < j; ++i) dj -= s.L(j, i) * s.L(j, i);
        if (!(dj > 0.0)) return false;  // also NaN
        const double ljj = std::sqrt(dj);
        s.L(j, j) = ljj;
        for (int i = j + 1; i < nu_; ++i) {
          double a = s.L(i, j);
          for (int m = 0; m < j; ++m) a -= s.L(i, m) * s.L(j, m);
          s.L(i, j) = a / ljj;
        }
        if (!full) continue;
        for (int m = 0; m < j; ++m) s.Yt.col(j) -= s.L(j, m) * s.Yt.col(m);
        s.Yt.col(j) /= ljj;
      }
      if (!full) continue;
      s.P = Hbar_.template topLeftCorner<NX, NX>(nx_, nx_);
      Product<Acc::kSub>(s.P, s.Yt, s.Yt.transpose());
      for (int j = nu_ - 1; j >= 0; --j) {
        s.Kt.col(j) = -s.Yt.col(j);
        for (int m = j + 1; m < nu_; ++m) s.Kt.col(j) -= s.L(m, j) * s.Kt.col(m);
        s.Kt.col(j) /= s.L(j, j);
      }
    }
    if (!d_.x0_fixed) {
      chol0_.compute(st_[0].P);
      if (chol0_.info() != Eigen::Success) return false;
    }
    return true;
  }

  // The step for complementarity residuals rcl_, rcu_ (lam .* s - target):
  // dv, dpi, then ds, dlam. Eliminating ds and dlam from the linearised
  // KKT system turns G'(dlam_u - dlam_l) into G' Sigma G dv - G' w, so the
  // reduced QP's gradient is the stationarity residual minus G' w.
  void SolveNewton() {
    w_ = mu_.cwiseProduct((rcu_ + lu_.cwiseProduct(rpu_)).cwiseQuotient(su_)) -
         ml_.cwiseProduct((rcl_ + ll_.cwiseProduct(rpl_)).cwiseQuotient(sl_));
    rhsN_ = gradN_ - BoxN(w_);
    if (d_.ng_N) rhsN_.noalias() -= CN_.transpose() * GenN(w_);
    pN_ = rhsN_;
    for (int k = d_.N - 1; k >= 0; --k) {
      Stage& s = st_[k];
      s.rhs = s.grad - Box(w_, k);
      if (d_.ng) s.rhs.noalias() -= s.CD.transpose() * Gen(w_, k);
      s.P_c = pnext(k);
      Product<Acc::kAdd>(s.P_c, Pnext(k), s.c);
      s.hbar = s.rhs;
      Product<Acc::kAdd>(s.hbar, s.ABt, s.P_c);
      // kff = -Rbar^-1 hbar_u (two triangular solves with L).
      s.kff = -Up(s.hbar);
      for (int i = 0; i < nu_; ++i) {
        for (int m = 0; m < i; ++m) s.kff[i] -= s.L(i, m) * s.kff[m];
        s.kff[i] /= s.L(i, i);
      }
      for (int i = nu_ - 1; i >= 0; --i) {
        for (int m = i + 1; m < nu_; ++m) s.kff[i] -= s.L(m, i) * s.kff[m];
        s.kff[i] /= s.L(i, i);
      }
      if (k == 0 && d_.x0_fixed) continue;  // p_0 unused
      s.p = Xp(s.hbar);
      Product<Acc::kAdd>(s.p, s.Kt, Up(s.hbar));
    }
    Stage& s0 = st_[0];
    if (d_.x0_fixed) {
      Xp(s0.dv).setZero();
    } else {
      Xp(s0.dv) = -s0.p;
      chol0_.solveInPlace(Xp(s0.dv));
    }
    for (int k = 0; k < d_.N; ++k) {
      Stage& s = st_[k];
      if (k == 0 && d_.x0_fixed) Up(s.dv) = s.kff;  // dx_0 = 0
      else
        for (int i = 0; i < nu_; ++i) s.dv[nx_ + i] = s.kff[i] + s.Kt.col(i).dot(Xp(s.dv));
      xn_ = s.c;
      Product<Acc::kAdd>(xn_, s.AB, s.dv);
      if (k + 1 < d_.N) Xp(st_[k + 1].dv) = xn_;
      else dxN_ = xn_;
      s.dpi = pnext(k) - s.pi;
      Product<Acc::kAdd>(s.dpi, Pnext(k), xn_);
    }
    ComputeGdv();
    dsl_ = ml_.cwiseProduct(dgv_ + rpl_);
    dsu_ = mu_.cwiseProduct(rpu_ - dgv_);
    dll_ = -ml_.cwiseProduct((rcl_ + ll_.cwiseProduct(dsl_)).cwiseQuotient(sl_));
    dlu_ = -mu_.cwiseProduct((rcu_ + lu_.cwiseProduct(dsu_)).cwiseQuotient(su_));
  }

  // Largest alpha in (0, 1] keeping s + alpha ds >= 0 and lam + alpha dlam >= 0.
  double MaxStep() const {
    double a = 1.0;
    auto limit = [&a](const Eigen::VectorXd& x, const Eigen::VectorXd& dx) {
      for (int i = 0; i < static_cast<int>(x.size()); ++i)
        if (dx[i] < 0.0) a = std::min(a, -x[i] / dx[i]);
    };
    limit(sl_, dsl_);
    limit(su_, dsu_);
    limit(ll_, dll_);
    limit(lu_, dlu_);
    return a;
  }

  double MaxDual() const {
    return std::max(ll_.template lpNorm<Eigen::Infinity>(), lu_.template lpNorm<Eigen::Infinity>());
  }

  Status Iterate(StagewiseQpSolution* sol) {
    for (int it = 0;; ++it) {
      Residuals(nullptr);
      sol->iterations = it;
      if (!std::isfinite(kkt_)) {
        sol->message = "the iterates are not finite";
        return Status::kNumericalFailure;
      }
      if (kkt_ <= o_.tol) return Status::kConverged;
      if (it >= o_.max_iter) {
        sol->message = "the iteration limit was reached";
        return Status::kMaxIterations;
      }
      const double primal = std::max(equality_, inequality_);
      if (MaxDual() > o_.infeasible_dual_limit && primal > o_.tol) {
        sol->message = "the multipliers diverge (primal infeasible)";
        return Status::kInfeasible;
      }
      // Near convergence Sigma spans many orders of magnitude and rounding
      // can make a reduced Hessian numerically indefinite: retry with a
      // larger regularisation (it changes the step, not the solution).
      bool factored = Factorize(o_.regularization, 0.0);
      for (double rel = 1e-12; !factored && rel <= 1e-4; rel *= 100.0)
        factored = Factorize(std::max(o_.regularization, 1e-8), rel);
      if (!factored) {
        sol->message = "a Riccati Cholesky factorisation failed (indefinite reduced Hessian)";
        return Status::kNumericalFailure;
      }
      double alpha = 1.0;
      if (num_ineq_ > 0) {
        // Predictor (affine scaling): target s .* lam = 0.
        rcl_ = ml_.cwiseProduct(sl_.cwiseProduct(ll_));
        rcu_ = mu_.cwiseProduct(su_.cwiseProduct(lu_));
        SolveNewton();
        const double a_aff = MaxStep();
        double mu_aff = 0.0;
        for (int i = 0; i < static_cast<int>(sl_.size()); ++i)
          mu_aff += (sl_[i] + a_aff * dsl_[i]) * (ll_[i] + a_aff * dll_[i]) +
                    (su_[i] + a_aff * dsu_[i]) * (lu_[i] + a_aff * dlu_[i]);
        mu_aff /= num_ineq_;
        // Centring target sigma mu, floored at a tenth of the tolerance: below
        // that the barrier terms Sigma only grow (and with them the rounding
        // in the Riccati factors) without helping convergence.
        const double sigma = std::pow(std::max(0.0, mu_aff) / mu_avg_, 3);
        const double target = std::max(sigma * mu_avg_, 0.1 * o_.tol);
        // Corrector: target sigma mu, with the second-order term.
        rcl_ = ml_.cwiseProduct(sl_.cwiseProduct(ll_) + dsl_.cwiseProduct(dll_) -
                                Eigen::VectorXd::Constant(sl_.size(), target));
        rcu_ = mu_.cwiseProduct(su_.cwiseProduct(lu_) + dsu_.cwiseProduct(dlu_) -
                                Eigen::VectorXd::Constant(su_.size(), target));
        SolveNewton();
        const double tau = std::max(o_.fraction_to_boundary, 1.0 - mu_avg_);
        alpha = std::min(1.0, tau * MaxStep());
        if (alpha < 1e-12) {
          sol->message = primal > o_.tol ? "the step length vanished (primal infeasible)"
                                         : "the step length vanished";
          return primal > o_.tol ? Status::kInfeasible : Status::kNumericalFailure;
        }
      } else {
        rcl_.setZero();
        rcu_.setZero();
        SolveNewton();
      }
      for (int k = 0; k < d_.N; ++k) {
        st_[k].v += alpha * st_[k].dv;
        st_[k].pi += alpha * st_[k].dpi;
      }
      xN_ += alpha * dxN_;
      sl_ += alpha * dsl_;
      su_ += alpha * dsu_;
      ll_ += alpha * dll_;
      lu_ += alpha * dlu_;
    }
  }

  void Store(StagewiseQpSolution* sol) {
    Residuals(sol);
    double obj = 0.0;
    for (int k = 0; k < d_.N; ++k) {
      const Stage& s = st_[k];
      sol->x[k] = Xp(s.v);
      sol->u[k] = Up(s.v);
      sol->pi[k] = s.pi;
      sol->lam_lx[k] = Xp(Box(ll_, k));
      sol->lam_ux[k] = Xp(Box(lu_, k));
      sol->lam_lu[k] = Up(Box(ll_, k));
      sol->lam_uu[k] = Up(Box(lu_, k));
      sol->lam_lg[k] = Gen(ll_, k);
      sol->lam_ug[k] = Gen(lu_, k);
      Product<Acc::kSet>(st_[k].rhs, s.H, s.v);  // scratch (a temporary would allocate)
      obj += 0.5 * s.v.dot(st_[k].rhs) + s.h.dot(s.v);
    }
    sol->x[d_.N] = xN_;
    sol->lam_lx[d_.N] = BoxN(ll_);
    sol->lam_ux[d_.N] = BoxN(lu_);
    sol->lam_lg[d_.N] = GenN(ll_);
    sol->lam_ug[d_.N] = GenN(lu_);
    rhsN_.noalias() = QN_ * xN_;
    obj += 0.5 * xN_.dot(rhsN_) + qN_.dot(xN_);
    if (!d_.x0_fixed) sol->lambda_x0.setZero();
    sol->objective = obj;
    sol->kkt_residual = kkt_;
    sol->stationarity = stationarity_;
    sol->equality = equality_;
    sol->inequality = inequality_;
    sol->complementarity = complementarity_;
  }

  StagewiseQpDims d_;
  Options o_;
  int nx_, nu_, nv_;
  std::vector<Stage> st_;
  MatX QN_, PN_;
  // Factorisation scratch, shared by the stages (only L, Yt, Kt and P are
  // kept per stage: less memory traffic at long horizons).
  MatV Hbar_;  // Newton Hessian of the stage plus [A B]' P_{k+1} [A B]
  MatXV M_;    // P_{k+1} [A B]
  VecX qN_, xN_, dxN_, gradN_, rhsN_, pN_, x0_, xn_;
  MatGX CN_, WN_;
  Eigen::LLT<MatX> chol0_;
  std::vector<int> off_;
  int num_ineq_ = 0;
  // Inequality rows (stacked): bounds, masks (1 = the bound exists), slacks,
  // multipliers, slack residuals, G v and G dv, steps, complementarity
  // residuals, Sigma and the condensed right-hand side.
  Eigen::VectorXd lo_, up_, ml_, mu_, sl_, su_, ll_, lu_, rpl_, rpu_, gv_, dgv_, dsl_, dsu_, dll_,
      dlu_, rcl_, rcu_, sig_, w_;
  double stationarity_ = 0, equality_ = 0, inequality_ = 0, complementarity_ = 0, mu_avg_ = 0,
         kkt_ = 0;
};

}  // namespace

StagewiseQpSolver::StagewiseQpSolver(const StagewiseQpDims& dims, const Options& options)
    : dims_(dims), options_(options) {
  std::string error;
  if (!dims.IsValid(&error)) throw std::invalid_argument("invalid stagewise QP dims: " + error);
  if (!options.IsValid(&error))
    throw std::invalid_argument("invalid stagewise QP options: " + error);
  if (dims.nx == 12 && dims.nu == 4) kernel_ = std::make_unique<RiccatiIpm<12, 4>>(dims, options);
  else kernel_ = std::make_unique<RiccatiIpm<kDyn, kDyn>>(dims, options);
}

StagewiseQpSolver::~StagewiseQpSolver() = default;

bool StagewiseQpSolver::fixed_size_kernel() const { return kernel_->fixed_size(); }

StagewiseQpSolution::Status StagewiseQpSolver::Solve(const StagewiseQp& qp,
                                                     StagewiseQpSolution* solution,
                                                     WarmStart warm) {
  if (!solution) throw std::invalid_argument("StagewiseQpSolver::Solve: null solution");
  std::string error;
  if (!qp.HasShape(dims_, nullptr)) {
    qp.HasShape(dims_, &error);
    throw std::invalid_argument("StagewiseQpSolver::Solve: " + error);
  }
  if (!SolutionHasShape(*solution, dims_))
    throw std::invalid_argument(
        "StagewiseQpSolver::Solve: the solution does not have the dims' shape");
  return kernel_->Solve(qp, solution, warm);
}

}  // namespace nmpc
