#include "nmpc_sim/ocp/direct_shooting.h"

#include "nmpc_sim/ocp/transcription_registry.h"

#include <stdexcept>

namespace nmpc {

// The backward recursion of the header comment: from the intervals' A_k,
// B_k, H_k and the terminal 2 sigma QN, the dense Hessian over the controls.
class DirectShooting::HessianRecursion {
 public:
  virtual ~HessianRecursion() = default;
  /// H (N nu x N nu): every entry written.
  /// GN: the terminal G_N (2 sigma QN plus the path constraints' at k = N).
  virtual void Compute(const std::vector<IntervalWork>& work, const Eigen::MatrixXd& GN,
                       Eigen::MatrixXd* H) = 0;
};

// NX, NU: compile-time sizes, or Eigen::Dynamic for both.
template <int NX, int NU>
class DirectShooting::HessianRecursionArithmetic final : public DirectShooting::HessianRecursion {
  static constexpr int NV =
      (NX == Eigen::Dynamic || NU == Eigen::Dynamic) ? Eigen::Dynamic : NX + NU;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;
  using MatXV = Eigen::Matrix<double, NX, NV>;
  using MatVV = Eigen::Matrix<double, NV, NV>;

 public:
  HessianRecursionArithmetic(int N, int nx, int nu) : N_(N), nx_(nx), nu_(nu) {
    G_.setZero(nx, nx);
    A_.setZero(nx, nx);
    B_.setZero(nx, nu);
    tmp_.setZero(nx, nu);
    F_.setZero(nx, nx + nu);
    P_.setZero(nx, nx + nu);
    K_.setZero(nx + nu, nx + nu);
    Z_.assign(N, MatXU::Zero(nx, nu));
  }

  void Compute(const std::vector<IntervalWork>& work, const Eigen::MatrixXd& GN,
               Eigen::MatrixXd* H) override {
    const int nx = nx_, nu = nu_;
    G_ = GN;
    for (int k = N_ - 1; k >= 0; --k) {
      const IntervalWork& w = work[k];
      A_ = w.A;  // fixed-size copies: the products below then unroll
      B_ = w.B;
      F_.leftCols(nx) = A_;
      F_.rightCols(nu) = B_;
      P_.noalias() = Product(G_, F_);
      K_ = w.H_step;
      K_.noalias() += Product(F_.transpose(), P_);
      // The diagonal block, and the blocks with the later controls j > k:
      // B_k' Z_j, where Z_j = (A_{k+1}' ... A_{j-1}') Y_j.
      H->block(k * nu, k * nu, nu, nu) = K_.bottomRightCorner(nu, nu);
      for (int j = k + 1; j < N_; ++j) {
        auto block = H->block(j * nu, k * nu, nu, nu);
        block.noalias() = Product(Z_[j].transpose(), B_);
        H->block(k * nu, j * nu, nu, nu) = block.transpose();
      }
      if (k == 0) break;
      for (int j = k + 1; j < N_; ++j) {
        tmp_.noalias() = Product(A_.transpose(), Z_[j]);
        Z_[j] = tmp_;
      }
      Z_[k] = K_.topRightCorner(nx, nu);
      // G_k = Kxx, kept exactly symmetric (its lower triangle mirrored).
      G_ = K_.topLeftCorner(nx, nx);
      G_.template triangularView<Eigen::StrictlyUpper>() = G_.transpose();
    }
  }

 private:
  // Coefficient-based (unrolled) products for the fixed sizes, blocked ones
  // for dynamic sizes (a larger plant).
  template <typename L, typename R>
  static auto Product(const L& l, const R& r) {
    if constexpr (NX == Eigen::Dynamic) return l * r;
    else return l.lazyProduct(r);
  }

  int N_, nx_, nu_;
  MatXX G_, A_;
  MatXV F_, P_;
  MatVV K_;
  MatXU B_, tmp_;
  std::vector<MatXU> Z_;
};

std::unique_ptr<DirectShooting::HessianRecursion> DirectShooting::MakeRecursion(int N, int nx,
                                                                                int nu) {
  if (nx == 12 && nu == 4) return std::make_unique<HessianRecursionArithmetic<12, 4>>(N, nx, nu);
  if (nx == 6 && nu == 2) return std::make_unique<HessianRecursionArithmetic<6, 2>>(N, nx, nu);
  if (nx == 4 && nu == 1) return std::make_unique<HessianRecursionArithmetic<4, 1>>(N, nx, nu);
  if (nx == 2 && nu == 1) return std::make_unique<HessianRecursionArithmetic<2, 1>>(N, nx, nu);
  return std::make_unique<HessianRecursionArithmetic<Eigen::Dynamic, Eigen::Dynamic>>(N, nx, nu);
}

DirectShooting::~DirectShooting() = default;

DirectShooting::DirectShooting(const OptimalControlProblem& problem)
    : Transcription(problem, problem.N, 0) {
  RequireSupported(kMethodName, problem);
  const int n = num_variables(), nv = nx_ + nu_;
  for (int k = 0; k < N_; ++k) steps_.push_back(std::make_unique<Rk4Step>(plant_, dt_, problem.nh));
  const std::vector<int> all = IndexRange(0, N_ * nu_);
  hess_block_ = hessian_.AddBlock(all, all);
  RegisterSlackBlocks(0);
  int max_rows = 0;
  if (path_) {
    for (const PathRows::Entry& e : path_->entries()) {
      const int ncols = (e.knot + (path_->reads_control(e) ? 1 : 0)) * nu_;
      jac_path_.push_back(jacobian_.AddBlock(IndexRange(e.row0, e.count), IndexRange(0, ncols)));
      max_rows = std::max(max_rows, e.count);
    }
    Dx_.assign(N_ + 1, Eigen::MatrixXd::Zero(nx_, N_ * nu_));
    path_px_.assign(N_ + 1, Eigen::VectorXd::Zero(nx_));
    path_local_.setZero(max_rows, N_ * nu_);
  }
  FinalizeStructures(num_path_rows());

  xs_.assign(N_ + 1, Eigen::VectorXd::Zero(nx_));
  p_.assign(N_ + 1, Eigen::VectorXd::Zero(nx_));
  work_.resize(N_);
  for (int k = 0; k < N_; ++k) {
    IntervalWork& w = work_[k];
    w.u.setZero(nu_);
    w.x_next.setZero(nx_);
    w.A.setZero(nx_, nx_);
    w.B.setZero(nx_, nu_);
    w.H_step.setZero(nv, nv);
  }
  recursion_ = MakeRecursion(N_, nx_, nu_);
  e_.setZero(nx_);
  GN_.setZero(nx_, nx_);
  rollout_z_.setZero(n);
  rollout_x0_.setZero(nx_);
  H_.setZero(N_ * nu_, N_ * nu_);
}

void DirectShooting::Rollout(const ConstVectorRef& z) {
  // Only the controls matter (the slacks do not enter the rollout).
  if (have_rollout_ && rollout_t0_ == t0_ && z == rollout_z_ && x0_ == rollout_x0_) return;
  rollout_z_ = z;
  rollout_x0_ = x0_;
  rollout_t0_ = t0_;
  have_rollout_ = true;
  have_linearization_ = false;
  xs_[0] = x0_;
  for (int k = 0; k < N_; ++k) {
    work_[k].u = z.segment(control_offset(k), nu_);
    steps_[k]->Evaluate(*workspaces_[0], xs_[k], work_[k].u, t0_ + k * dt_, &xs_[k + 1]);
  }
}

void DirectShooting::Linearize() {
  if (have_linearization_) return;
  have_linearization_ = true;
  workers_->ForEach(N_, [this](int k, int slot) {
    IntervalWork& w = work_[k];
    steps_[k]->Linearize(*workspaces_[slot], xs_[k], w.u, t0_ + k * dt_, &w.x_next, &w.A, &w.B);
  });
}

double DirectShooting::Cost(const ConstVectorRef& z) {
  double J = 0.0;
  for (int k = 0; k <= N_; ++k) J += StateCost(k, xs_[k]);
  for (int k = 0; k < N_; ++k) J += ControlCost(k, z.segment(control_offset(k), nu_));
  return J + ExtraObjective(z);
}

void DirectShooting::Adjoint(double scale, bool with_path) {
  with_path = with_path && path_;
  e_ = xs_[N_] - X_ref_.row(N_).transpose();
  p_[N_].noalias() = (2.0 * scale) * QN_ * e_;
  if (with_path) p_[N_] += path_px_[N_];
  for (int k = N_ - 1; k >= 1; --k) {
    e_ = xs_[k] - X_ref_.row(k).transpose();
    p_[k].noalias() = (2.0 * scale * StateStageWeight(k)) * Q_ * e_;
    p_[k].noalias() += work_[k].A.transpose() * p_[k + 1];
    if (with_path) p_[k] += path_px_[k];
  }
}

void DirectShooting::Sensitivities() {
  Dx_[0].setZero();
  for (int k = 0; k < N_; ++k) {
    Dx_[k + 1].leftCols(k * nu_).noalias() = work_[k].A * Dx_[k].leftCols(k * nu_);
    Dx_[k + 1].middleCols(k * nu_, nu_) = work_[k].B;
    Dx_[k + 1].rightCols((N_ - k - 1) * nu_).setZero();
  }
}

double DirectShooting::Objective(const ConstVectorRef& z) {
  Rollout(z);
  return Cost(z);
}

void DirectShooting::Gradient(const ConstVectorRef& z, VectorRef gradient) {
  Rollout(z);
  Linearize();
  Adjoint(1.0, false);
  for (int k = 0; k < N_; ++k) {
    auto g = gradient.segment(control_offset(k), nu_);
    ControlCostGradient(k, z.segment(control_offset(k), nu_), g);
    g.noalias() += work_[k].B.transpose() * p_[k + 1];
  }
  ExtraGradient(z, gradient);
}

void DirectShooting::Constraints(const ConstVectorRef& z, VectorRef c) {
  if (!path_) return;
  Rollout(z);
  for (const PathRows::Entry& e : path_->entries()) {
    const double* u = path_->reads_control(e) ? z.data() + control_offset(e.knot) : nullptr;
    c.segment(e.row0, e.count) = path_->Evaluate(e, xs_[e.knot].data(), u, KnotTime(e.knot));
  }
  SlackConstraintTerms(z, c);
}

void DirectShooting::JacobianValues(const ConstVectorRef& z, VectorRef values) {
  values.setZero();
  if (!path_) return;
  Rollout(z);
  Linearize();
  Sensitivities();
  const auto& entries = path_->entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const PathRows::Entry& e = entries[i];
    const bool reads_u = path_->reads_control(e);
    const double* u = reads_u ? z.data() + control_offset(e.knot) : nullptr;
    const Eigen::MatrixXd& J = path_->Jacobian(e, xs_[e.knot].data(), u, KnotTime(e.knot));
    const int ncols = (e.knot + (reads_u ? 1 : 0)) * nu_;
    auto local = path_local_.topLeftCorner(e.count, ncols);
    local.noalias() = J.leftCols(nx_) * Dx_[e.knot].leftCols(ncols);
    if (reads_u) local.rightCols(nu_) += J.rightCols(nu_);
    jacobian_.Add(jac_path_[i], local, 1.0, values.data());
  }
  SlackJacobian(values.data());
}

// H_k = Hess(p_{k+1}' Phi_k) + 2 w blockdiag(Q [k > 0], R) (the k = 0 state
// term is constant: Dx_0 = 0).
void DirectShooting::IntervalHessian(int k, double sigma_f, PlantWorkspace& ws) {
  IntervalWork& w = work_[k];
  if (p_[k + 1].isZero(0.0)) w.H_step.setZero();
  else  // at the rollout's point, linearised already (Linearize)
    steps_[k]->WeightedHessian(ws, xs_[k], w.u, t0_ + k * dt_, p_[k + 1], &w.H_step);
  if (k > 0) w.H_step.topLeftCorner(nx_, nx_) += (2.0 * sigma_f * StateStageWeight(k)) * Q_;
  w.H_step.bottomRightCorner(nu_, nu_) += (2.0 * sigma_f * ControlStageWeight()) * R_;
}

void DirectShooting::HessianValues(const ConstVectorRef& z, double sigma_f,
                                   const ConstVectorRef& lambda, VectorRef values) {
  Rollout(z);
  Linearize();  // usually done already, by the gradient at this iterate
  GN_ = (2.0 * sigma_f) * QN_;
  if (path_) {
    // The path rows' adjoint terms gx' mu at their knots (k = 0 has no
    // state sensitivity).
    for (Eigen::VectorXd& px : path_px_) px.setZero();
    for (const PathRows::Entry& e : path_->entries()) {
      const auto mu = lambda.segment(e.row0, e.count);
      if (e.knot == 0 || mu.isZero(0.0)) continue;
      const double* u = path_->reads_control(e) ? z.data() + control_offset(e.knot) : nullptr;
      const Eigen::MatrixXd& J = path_->Jacobian(e, xs_[e.knot].data(), u, KnotTime(e.knot));
      path_px_[e.knot].noalias() += J.leftCols(nx_).transpose() * mu;
    }
  }
  Adjoint(sigma_f, true);
  workers_->ForEach(
      N_, [this, sigma_f](int k, int slot) { IntervalHessian(k, sigma_f, *workspaces_[slot]); });
  if (path_) {
    for (const PathRows::Entry& e : path_->entries()) {
      const auto mu = lambda.segment(e.row0, e.count);
      if (!path_->HasCurvature(e.group) || mu.isZero(0.0)) continue;
      const double* u = path_->reads_control(e) ? z.data() + control_offset(e.knot) : nullptr;
      const Eigen::MatrixXd& Hg =
          path_->Hessian(e, xs_[e.knot].data(), u, KnotTime(e.knot), mu.data());
      if (e.knot < N_) work_[e.knot].H_step += Hg;
      else GN_ += Hg.topLeftCorner(nx_, nx_);
    }
  }
  recursion_->Compute(work_, GN_, &H_);
  AddRateHessianDense(sigma_f, &H_);
  values.setZero();
  hessian_.Add(hess_block_, H_, 1.0, values.data());
  SlackHessian(sigma_f, values.data());
}

void DirectShooting::Extract(const Eigen::VectorXd& z, Eigen::MatrixXd* X, Eigen::MatrixXd* U) {
  Rollout(z);
  X->resize(N_ + 1, nx_);
  for (int k = 0; k <= N_; ++k) X->row(k) = xs_[k].transpose();
  U->resize(N_, nu_);
  for (int k = 0; k < N_; ++k) U->row(k) = z.segment(control_offset(k), nu_).transpose();
}

}  // namespace nmpc
