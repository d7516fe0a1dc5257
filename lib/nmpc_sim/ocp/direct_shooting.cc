#include "nmpc_sim/ocp/direct_shooting.h"

#include "nmpc_sim/ocp/transcription_capabilities.h"

#include <stdexcept>

namespace nmpc {

// The backward recursion of the header comment: from the intervals' A_k,
// B_k, H_k and the terminal 2 sigma QN, the dense Hessian over the controls.
class DirectShooting::HessianRecursion {
 public:
  virtual ~HessianRecursion() = default;
  /// H (N nu x N nu): every entry written.
  /// terminal_weight = 2 sigma: G_N = terminal_weight QN.
  virtual void Compute(const std::vector<IntervalWork>& work, const Eigen::MatrixXd& QN,
                       double terminal_weight, Eigen::MatrixXd* H) = 0;
};

// NX, NU: compile-time sizes, or Eigen::Dynamic for both.
template <int NX, int NU>
class DirectShooting::HessianRecursionArithmetic final : public DirectShooting::HessianRecursion {
  static constexpr int NV = (NX == Eigen::Dynamic || NU == Eigen::Dynamic) ? Eigen::Dynamic : NX + NU;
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

  void Compute(const std::vector<IntervalWork>& work, const Eigen::MatrixXd& QN,
               double terminal_weight, Eigen::MatrixXd* H) override {
    const int nx = nx_, nu = nu_;
    G_ = terminal_weight * QN;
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
    if constexpr (NX == Eigen::Dynamic)
      return l * r;
    else
      return l.lazyProduct(r);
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
  RequireSupported(TranscriptionMethod::kDirectShooting, problem);
  const int n = num_variables(), nv = nx_ + nu_;
  for (int k = 0; k < N_; ++k) steps_.push_back(std::make_unique<Rk4Step>(plant_, dt_, problem.nh));
  const std::vector<int> all = IndexRange(0, n);
  hess_block_ = hessian_.AddBlock(all, all);
  FinalizeStructures(0);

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
  rollout_z_.setZero(n);
  rollout_x0_.setZero(nx_);
  H_.setZero(n, n);
}

void DirectShooting::Rollout(const ConstVectorRef& z) {
  if (have_rollout_ && rollout_t0_ == t0_ && z == rollout_z_ && x0_ == rollout_x0_) return;
  rollout_z_ = z;
  rollout_x0_ = x0_;
  rollout_t0_ = t0_;
  have_rollout_ = true;
  have_linearization_ = false;
  xs_[0] = x0_;
  for (int k = 0; k < N_; ++k) {
    work_[k].u = z.segment(control_offset(k), nu_);
    steps_[k]->Evaluate(xs_[k], work_[k].u, t0_ + k * dt_, &xs_[k + 1]);
  }
}

void DirectShooting::Linearize() {
  if (have_linearization_) return;
  have_linearization_ = true;
  workers_->ForEach(N_, [this](int k) {
    IntervalWork& w = work_[k];
    steps_[k]->Linearize(xs_[k], w.u, t0_ + k * dt_, &w.x_next, &w.A, &w.B);
  });
}

double DirectShooting::Cost(const ConstVectorRef& z) {
  double J = 0.0;
  for (int k = 0; k <= N_; ++k) J += StateCost(k, xs_[k]);
  for (int k = 0; k < N_; ++k) J += ControlCost(k, z.segment(control_offset(k), nu_));
  return J;
}

void DirectShooting::Adjoint(double scale) {
  e_ = xs_[N_] - X_ref_.row(N_).transpose();
  p_[N_].noalias() = (2.0 * scale) * QN_ * e_;
  for (int k = N_ - 1; k >= 1; --k) {
    e_ = xs_[k] - X_ref_.row(k).transpose();
    p_[k].noalias() = (2.0 * scale * StateStageWeight(k)) * Q_ * e_;
    p_[k].noalias() += work_[k].A.transpose() * p_[k + 1];
  }
}

double DirectShooting::Objective(const ConstVectorRef& z) {
  Rollout(z);
  return Cost(z);
}

void DirectShooting::Gradient(const ConstVectorRef& z, VectorRef gradient) {
  Rollout(z);
  Linearize();
  Adjoint(1.0);
  for (int k = 0; k < N_; ++k) {
    auto g = gradient.segment(control_offset(k), nu_);
    ControlCostGradient(k, z.segment(control_offset(k), nu_), g);
    g.noalias() += work_[k].B.transpose() * p_[k + 1];
  }
}

void DirectShooting::Constraints(const ConstVectorRef&, VectorRef) {}
void DirectShooting::JacobianValues(const ConstVectorRef&, VectorRef) {}

// H_k = Hess(p_{k+1}' Phi_k) + 2 w blockdiag(Q [k > 0], R) (the k = 0 state
// term is constant: Dx_0 = 0).
void DirectShooting::IntervalHessian(int k, double sigma_f) {
  IntervalWork& w = work_[k];
  if (p_[k + 1].isZero(0.0))
    w.H_step.setZero();
  else
    steps_[k]->WeightedHessian(p_[k + 1], &w.H_step);
  if (k > 0) w.H_step.topLeftCorner(nx_, nx_) += (2.0 * sigma_f * StateStageWeight(k)) * Q_;
  w.H_step.bottomRightCorner(nu_, nu_) += (2.0 * sigma_f * ControlStageWeight()) * R_;
}

void DirectShooting::HessianValues(const ConstVectorRef& z, double sigma_f, const ConstVectorRef&,
                                   VectorRef values) {
  Rollout(z);
  Linearize();  // usually done already, by the gradient at this iterate
  Adjoint(sigma_f);
  workers_->ForEach(N_, [this, sigma_f](int k) { IntervalHessian(k, sigma_f); });
  recursion_->Compute(work_, QN_, 2.0 * sigma_f, &H_);
  values.setZero();
  hessian_.Add(hess_block_, H_, 1.0, values.data());
}

void DirectShooting::Extract(const Eigen::VectorXd& z, Eigen::MatrixXd* X, Eigen::MatrixXd* U) {
  Rollout(z);
  X->resize(N_ + 1, nx_);
  for (int k = 0; k <= N_; ++k) X->row(k) = xs_[k].transpose();
  U->resize(N_, nu_);
  for (int k = 0; k < N_; ++k) U->row(k) = z.segment(control_offset(k), nu_).transpose();
}

}  // namespace nmpc
