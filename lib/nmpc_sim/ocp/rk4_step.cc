#include "nmpc_sim/ocp/rk4_step.h"

#include <vector>

#include "nmpc_sim/common/checks.h"
#include "nmpc_sim/models/hessian_structure.h"

namespace nmpc {

class Rk4Step::Impl {
 public:
  virtual ~Impl() = default;
  virtual bool fixed_size() const = 0;
  virtual void Evaluate(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                        double t0, Eigen::VectorXd* x_next) = 0;
  virtual void Linearize(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                         double t0, Eigen::VectorXd* x_next, Eigen::MatrixXd* A,
                         Eigen::MatrixXd* B) = 0;
  virtual void WeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& u, double t0, const Eigen::VectorXd& lambda,
                               Eigen::MatrixXd* hessian) = 0;
};

namespace {

// NX, NU: compile-time sizes, or Eigen::Dynamic for both.
template <int NX, int NU>
class Rk4StepArithmetic final : public Rk4Step::Impl {
  static constexpr int NV =
      (NX == Eigen::Dynamic || NU == Eigen::Dynamic) ? Eigen::Dynamic : NX + NU;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;
  // fu row by row (a row is added to K's control columns in one go).
  using RowsXU = Eigen::Matrix<double, NX, NU, NU == 1 ? Eigen::ColMajor : Eigen::RowMajor>;
  // Row-major: K = fx Sy is formed from rows of Sy (fx is sparse).
  using MatXV = Eigen::Matrix<double, NX, NV, Eigen::RowMajor>;
  // Row-major so that a row (length nv) is contiguous for the rank updates.
  using RowsXV = Eigen::Matrix<double, Eigen::Dynamic, NV, Eigen::RowMajor, NX, NV>;
  using MatVV = Eigen::Matrix<double, NV, NV, Eigen::RowMajor>;

 public:
  Rk4StepArithmetic(const Plant& plant, double dt, int num_substeps)
      : plant_(plant),
        nx_(plant.num_states()),
        nu_(plant.num_controls()),
        nv_(nx_ + nu_),
        nh_(num_substeps),
        h_(dt / num_substeps),
        nonlinear_(NonlinearVariables(plant)),
        structure_(dynamic_cast<const PlantHessianStructure*>(&plant)) {
    for (const std::vector<int>& row : JacobianStructure(plant)) {
      std::vector<int> xs;
      for (int j : row)
        if (j < nx_) xs.push_back(j);
      fx_structure_.push_back(xs);
    }
    stages_.resize(4 * nh_);
    for (Stage& st : stages_) {
      st.y.setZero(nx_);
      st.Sy.setZero(nx_, nv_);
      st.k.setZero(nx_);
      st.fx.setZero(nx_, nx_);
      st.fu.setZero(nx_, nu_);
      st.K.setZero(nx_, nv_);
      st.mu.setZero(nx_);
    }
    u_.setZero(nu_);
    s_.setZero(nx_);
    a_.setZero(nx_);
    g_.setZero(nx_);
    S_.setZero(nx_, nv_);
    x_point_.setZero(nx_);
    x_next_.setZero(nx_);
    du_.setZero(nu_);
    dy_.setZero(nx_);
    df_.setZero(nx_);
    ey_.setZero(nx_);
    ef_.setZero(nx_);
    dfx_.setZero(nx_, nx_);
    dfu_.setZero(nx_, nu_);
    for (VecX& k : ev_.k) k.setZero(nx_);
    ev_.s.setZero(nx_);
    const int m = static_cast<int>(nonlinear_.size());
    mx_ = 0;
    while (mx_ < m && nonlinear_[mx_] < nx_) ++mx_;  // nonlinear_ is sorted: states first
    Jx_.setZero(mx_, nv_);
    T_.setZero(mx_, nv_);
    H_.setZero(nv_, nv_);
    const int num_stages = 4 * nh_;
    stage_y_.setZero(nx_, num_stages);
    stage_mu_.setZero(nx_, num_stages);
    stage_t_.assign(num_stages, 0.0);
    stage_W_.setZero(m, num_stages * m);
    dmu_.setZero(nx_);
    dW_.setZero(nv_, nv_);
  }

  bool fixed_size() const override { return NX != Eigen::Dynamic; }

  void Evaluate(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t0,
                Eigen::VectorXd* x_next) override {
    // Uses its own scratch so that a recorded Linearize point stays valid.
    du_ = u;  // du_ is Evaluate's only (Linearize and WeightedHessian use u_)
    ev_.s = x;
    for (int i = 0; i < nh_; ++i) {
      const double ti = t0 + i * h_;
      Dynamics(ws, ev_.s, ti, &ev_.k[0]);
      Dynamics(ws, ev_.s + 0.5 * h_ * ev_.k[0], ti + 0.5 * h_, &ev_.k[1]);
      Dynamics(ws, ev_.s + 0.5 * h_ * ev_.k[1], ti + 0.5 * h_, &ev_.k[2]);
      Dynamics(ws, ev_.s + h_ * ev_.k[2], ti + h_, &ev_.k[3]);
      ev_.s += (h_ / 6.0) * (ev_.k[0] + 2.0 * ev_.k[1] + 2.0 * ev_.k[2] + ev_.k[3]);
    }
    *x_next = ev_.s;
  }

  void Linearize(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t0,
                 Eigen::VectorXd* x_next, Eigen::MatrixXd* A, Eigen::MatrixXd* B) override {
    if (!AtPoint(x, u, t0)) Stages(ws, x, u, t0);
    CopyOut(x_next, A, B);
  }

  void WeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                       double t0, const Eigen::VectorXd& lambda,
                       Eigen::MatrixXd* hessian) override {
    if (!AtPoint(x, u, t0)) Stages(ws, x, u, t0);
    StageHessians(ws, lambda, hessian);
  }

 private:
  struct Stage {
    double t = 0.0;
    VecX y;    // stage state input
    MatXV Sy;  // dy/d(x, u)
    VecX k;    // stage output f(y, u, t)
    MatXX fx;
    RowsXU fu;
    MatXV K;  // dk/d(x, u)
    VecX mu;  // adjoint of k
  };

  // The remembered stages are those of (x, u, t0).
  bool AtPoint(const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t0) const {
    return have_point_ && t0 == t0_point_ && x == x_point_ && u == u_;
  }

  // The stages of (x, u, t0) with their derivatives, remembered with the point.
  void Stages(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t0) {
    have_point_ = false;
    u_ = u;
    x_point_ = x;
    t0_point_ = t0;
    s_ = x;
    S_.setZero();
    S_.leftCols(nx_).setIdentity();
    const double c[4] = {0.0, 0.5 * h_, 0.5 * h_, h_};  // stage input = s + c_j k_{j-1}
    for (int i = 0; i < nh_; ++i) {
      Stage* st = stages_.data() + 4 * i;
      const double ti = t0 + i * h_;
      for (int j = 0; j < 4; ++j) {
        st[j].t = ti + c[j];
        if (j == 0) {
          st[j].y = s_;
          st[j].Sy = S_;
        } else {
          st[j].y = s_ + c[j] * st[j - 1].k;
          st[j].Sy = S_ + c[j] * st[j - 1].K;
        }
        StageDerivatives(ws, &st[j]);
      }
      s_ += (h_ / 6.0) * (st[0].k + 2.0 * st[1].k + 2.0 * st[2].k + st[3].k);
      S_ += (h_ / 6.0) * (st[0].K + 2.0 * st[1].K + 2.0 * st[2].K + st[3].K);
    }
    x_next_ = s_;
    have_point_ = true;
  }

  // Hess_v(lambda' Phi) from the remembered stages.
  void StageHessians(PlantWorkspace& ws, const Eigen::VectorXd& lambda, Eigen::MatrixXd* hessian) {
    // Reverse sweep over the substeps; a_ is the adjoint of the substep's
    // output state s+ = s + h/6 (k1 + 2 k2 + 2 k3 + k4), with stage inputs
    // y2 = s + h/2 k1, y3 = s + h/2 k2, y4 = s + h k3. The adjoint of the
    // substep's input state is a_ + sum_j fx_j' mu_j (accumulated in s_).
    a_ = lambda;
    for (int i = nh_ - 1; i >= 0; --i) {
      Stage* st = stages_.data() + 4 * i;
      s_ = a_;
      st[3].mu = (h_ / 6.0) * a_;
      g_.noalias() = st[3].fx.transpose() * st[3].mu;  // adjoint of y4
      s_ += g_;
      st[2].mu = (h_ / 3.0) * a_ + h_ * g_;
      g_.noalias() = st[2].fx.transpose() * st[2].mu;  // adjoint of y3
      s_ += g_;
      st[1].mu = (h_ / 3.0) * a_ + (0.5 * h_) * g_;
      g_.noalias() = st[1].fx.transpose() * st[1].mu;  // adjoint of y2
      s_ += g_;
      st[0].mu = (h_ / 6.0) * a_ + (0.5 * h_) * g_;
      g_.noalias() = st[0].fx.transpose() * st[0].mu;  // adjoint of y1 = s
      s_ += g_;
      a_ = s_;
    }
    H_.setZero();
    const int m = static_cast<int>(nonlinear_.size());
    const int num_stages = static_cast<int>(stages_.size());
    if (m > 0) {
      // Every stage's W_j(S,S), m x m side by side: all at once where the
      // plant knows its structure (AutoDiffPlant tapes several together),
      // else one full Hessian per stage (then S is every variable).
      for (int j = 0; j < num_stages; ++j) {
        stage_y_.col(j) = stages_[j].y;
        stage_mu_.col(j) = stages_[j].mu;
        stage_t_[j] = stages_[j].t;
      }
      if (structure_) {
        structure_->NonlinearWeightedHessians(ws, stage_y_, u_, stage_t_.data(), stage_mu_,
                                              &stage_W_);
      } else {
        for (int j = 0; j < num_stages; ++j) {
          dy_ = stages_[j].y;
          dmu_ = stages_[j].mu;
          plant_.WeightedHessianOnly(ws, dy_, u_, stages_[j].t, dmu_, &dW_);
          stage_W_.middleCols(j * m, m) = dW_;
        }
      }
    }
    for (int j = 0; j < num_stages; ++j) {
      if (m == 0) break;
      const Stage& st = stages_[j];
      // W_j over S: entry (a, b) for the nonlinear variables a, b.
      const auto Ws = stage_W_.middleCols(j * m, m);
      // With S = Sx u Su (its states and controls) and E_u selecting Su's
      // columns, J_j(S,:) = [Sy(Sx,:); E_u] and
      //   J' W J = Jx' (Wxx Jx + Wxu E_u) + E_u' (Wxu' Jx) + E_u' Wuu E_u.
      // Row updates of length nv (contiguous rows), skipping exact zeros.
      for (int a = 0; a < mx_; ++a) Jx_.row(a) = st.Sy.row(nonlinear_[a]);
      for (int a = 0; a < mx_; ++a) {
        T_.row(a).setZero();
        for (int b = 0; b < mx_; ++b) {
          const double w = Ws(a, b);
          if (w != 0.0) T_.row(a) += w * Jx_.row(b);
        }
        for (int b = mx_; b < m; ++b) T_(a, nonlinear_[b]) += Ws(a, b);
      }
      for (int a = 0; a < mx_; ++a)
        for (int p = 0; p < nv_; ++p) {
          const double j = Jx_(a, p);
          if (j != 0.0) H_.row(p) += j * T_.row(a);
        }
      for (int a = mx_; a < m; ++a) {
        const int row = nonlinear_[a];
        for (int c = 0; c < mx_; ++c) {
          const double w = Ws(c, a);
          if (w != 0.0) H_.row(row) += w * Jx_.row(c);
        }
        for (int b = mx_; b < m; ++b) H_(row, nonlinear_[b]) += Ws(a, b);
      }
    }
    *hessian = H_;
  }

  template <typename Derived>
  void Dynamics(PlantWorkspace& ws, const Eigen::MatrixBase<Derived>& y, double t, VecX* k) {
    ey_ = y;
    plant_.Dynamics(ws, ey_, du_, t, &ef_);
    *k = ef_;
  }

  void StageDerivatives(PlantWorkspace& ws, Stage* st) {
    dy_ = st->y;
    plant_.Linearize(ws, dy_, u_, st->t, &df_, &dfx_, &dfu_);
    st->k = df_;
    st->fx = dfx_;
    st->fu = dfu_;
    // K = fx Sy + [0 fu] over the structural nonzeros of fx (each row
    // assigned from its first term, so that nothing is zeroed first), fu's
    // row added whole (its structural zeros add exact zeros).
    for (int i = 0; i < nx_; ++i) {
      const std::vector<int>& cols = fx_structure_[i];
      if (cols.empty()) {
        st->K.row(i).setZero();
      } else {
        st->K.row(i) = st->fx(i, cols[0]) * st->Sy.row(cols[0]);
        for (std::size_t q = 1; q < cols.size(); ++q)
          st->K.row(i) += st->fx(i, cols[q]) * st->Sy.row(cols[q]);
      }
      st->K.row(i).tail(nu_) += st->fu.row(i);
    }
  }

  void CopyOut(Eigen::VectorXd* x_next, Eigen::MatrixXd* A, Eigen::MatrixXd* B) const {
    *x_next = x_next_;
    *A = S_.leftCols(nx_);
    *B = S_.rightCols(nu_);
  }

  const Plant& plant_;
  int nx_, nu_, nv_, nh_;
  double h_;
  std::vector<int> nonlinear_;                  // S, indices into v = [x; u]
  const PlantHessianStructure* structure_;      // null: S is every variable
  std::vector<std::vector<int>> fx_structure_;  // per row: fx's nonzero columns
  bool have_point_ = false;  // Linearize's point (x_point_, u_, t0_point_) is valid
  double t0_point_ = 0.0;
  Eigen::VectorXd x_point_, u_;
  std::vector<Stage> stages_;  // 4 per substep
  VecX s_, a_, g_, x_next_;
  // Evaluate's state and stage outputs, on cache lines of their own (see
  // du_ below).
  struct alignas(64) EvaluateScratch {
    VecX s, k[4];
  } ev_;
  MatXV S_;
  int mx_ = 0;     // the states among the nonlinear variables (the first mx_ of them)
  RowsXV Jx_, T_;  // Sy's rows for the nonlinear states; Wxx Jx + Wxu E_u
  MatVV H_;
  // The plant's dynamic-size interface.
  // Evaluate's own (du_, ey_, ef_): with worker threads the rollout runs on
  // the calling thread and the linearisation of the same interval may run on
  // a worker, so the two share no scratch (no cache lines moving between
  // cores at every stage).
  Eigen::VectorXd du_, ey_, ef_;
  Eigen::VectorXd dy_, dmu_, df_;
  Eigen::MatrixXd dfx_, dfu_, dW_;
  // The stages' points, adjoints and times, and their W_j side by side.
  Eigen::MatrixXd stage_y_, stage_mu_, stage_W_;
  std::vector<double> stage_t_;
};

std::unique_ptr<Rk4Step::Impl> MakeArithmetic(const Plant& plant, double dt, int nh,
                                              Rk4Step::Arithmetic arithmetic) {
  const int nx = plant.num_states(), nu = plant.num_controls();
  if (arithmetic == Rk4Step::Arithmetic::kFixedSizeWhereAvailable) {
    if (nx == 12 && nu == 4) return std::make_unique<Rk4StepArithmetic<12, 4>>(plant, dt, nh);
    if (nx == 6 && nu == 2) return std::make_unique<Rk4StepArithmetic<6, 2>>(plant, dt, nh);
    if (nx == 4 && nu == 1) return std::make_unique<Rk4StepArithmetic<4, 1>>(plant, dt, nh);
    if (nx == 2 && nu == 1) return std::make_unique<Rk4StepArithmetic<2, 1>>(plant, dt, nh);
  }
  return std::make_unique<Rk4StepArithmetic<Eigen::Dynamic, Eigen::Dynamic>>(plant, dt, nh);
}

}  // namespace

Rk4Step::Rk4Step(const Plant& plant, double dt, int num_substeps, Arithmetic arithmetic)
    : nx_(plant.num_states()),
      nu_(plant.num_controls()),
      nh_(num_substeps),
      dt_(dt),
      impl_(MakeArithmetic(plant, dt, num_substeps, arithmetic)) {}

Rk4Step::~Rk4Step() = default;

bool Rk4Step::fixed_size() const { return impl_->fixed_size(); }

void Rk4Step::Evaluate(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                       double t0, Eigen::VectorXd* x_next) {
  NMPC_DEMAND(x.size() == nx_ && u.size() == nu_);
  impl_->Evaluate(ws, x, u, t0, x_next);
}

void Rk4Step::Linearize(PlantWorkspace& ws, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                        double t0, Eigen::VectorXd* x_next, Eigen::MatrixXd* A,
                        Eigen::MatrixXd* B) {
  NMPC_DEMAND(x.size() == nx_ && u.size() == nu_);
  impl_->Linearize(ws, x, u, t0, x_next, A, B);
}

void Rk4Step::WeightedHessian(PlantWorkspace& ws, const Eigen::VectorXd& x,
                              const Eigen::VectorXd& u, double t0, const Eigen::VectorXd& lambda,
                              Eigen::MatrixXd* hessian) {
  NMPC_DEMAND(x.size() == nx_ && u.size() == nu_ && lambda.size() == nx_);
  impl_->WeightedHessian(ws, x, u, t0, lambda, hessian);
}

}  // namespace nmpc
