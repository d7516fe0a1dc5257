#pragma once
// DirectShooting: single shooting over RK4 intervals (project spec, section
// 3.3; Betts 2010, section 3.5).
//
//   z = [u_0 .. u_{N-1}]                                  n = N nu, m = 0
//   x_0 = x0_measured,  x_{k+1} = Phi(x_k, u_k, t0 + k dt)  (rolled out)
//   J(z) = sum_{k<N} w (x_k-xr_k)'Q(x_k-xr_k) + (x_N-xr_N)'QN(x_N-xr_N)
//        + sum_{k<N} w (u_k-ur_k)'R(u_k-ur_k)
// (the k = 0 state term is a constant, kept for the reference's J values).
//
// Derivatives (exact; dense n x n Hessian):
//   gradient by the adjoint recursion  p_N = 2 QN e_N,
//     p_k = 2 w Q e_k + A_k' p_{k+1},  dJ/du_k = 2 w R (u_k-ur_k) + B_k' p_{k+1};
//   Hessian = sum_{k<N} M_k' H_k M_k + Dx_N' (2 QN) Dx_N,
//     H_k = Hess_{x,u}(p_{k+1}' Phi_k) + blockdiag(2 w Q [k > 0], 2 w R),
//   with the forward sensitivities Dx_{k+1} = [A_k B_k] M_k, M_k = [Dx_k; E_k]
//   (E_k selects u_k) and Hess(p' Phi) from Rk4Step::WeightedHessian (the
//   cost's Gauss-Newton part and the second-order adjoint part together).
//   The sum is evaluated backwards, without forming Dx (the second-order
//   adjoint recursion; cf. the backward pass of differential dynamic
//   programming, Mayne 1966, here without any term dropped):
//     G_N = 2 QN,  K_k = H_k + [A_k B_k]' G_{k+1} [A_k B_k] = [Kxx Kxu; Kux Kuu],
//     G_k = Kxx (the Hessian of the cost-to-go in x_k with the later
//     controls held), Y_k = Kxu;
//     d2J/du_k^2 = Kuu_k,  d2J/du_i du_j = B_i' (A_{i+1}' ... A_{j-1}') Y_j  (i < j),
//   since the sum's terms from k on equal Dx_k' G_k Dx_k plus, for every
//   j >= k, Kuu_j on (u_j, u_j) and the cross terms Dx_j' Y_j E_j + E_j' Y_j' Dx_j,
//   which expand (Dx_j = A_{j-1} Dx_{j-1} + B_{j-1} E_{j-1}) into the blocks
//   above with i < j (induction on k; Dx_0 = 0). Ipopt's objective factor
//   sigma scales everything: p, the cost terms of H_k and G_N = 2 sigma QN.
//   Only the lower triangle is passed on (both are written).
// No terminal constraints (they are rejected).
//
// Path constraints (path_constraints.h) are imposed on the rolled-out
// states: the row g(x_k(u), u_k, t_k) has the dense Jacobian
//   dg/du_j = gx_k Dx_k[:, j] (+ gu_k for j = k)   over u_0 .. u_{k-1} (u_k),
// with the forward sensitivities Dx_{k+1} = A_k Dx_k + B_k E_k, Dx_0 = 0.
// Its Lagrangian Hessian enters the recursion above: gx_k' mu_k is added to
// the adjoint p_k (the rollout's curvature), Hess_{x,u}(mu_k' g) to H_k
// (k < N) or to G_N (k = N). The R_du term is added to the dense Hessian
// after the recursion.
//
// Evaluation: the states x_k are always rolled out by Rk4Step::Evaluate (the
// objective's rollout); given them, the intervals' linearisations (A_k, B_k)
// and their H_k are independent and run on the transcription's
// IntervalWorkers; the backward recursion then runs on fixed-size matrices
// for the shipped plants' sizes (as Rk4Step does), on dynamic-size ones
// otherwise.

#include <memory>
#include <vector>

#include "nmpc_sim/ocp/rk4_step.h"
#include "nmpc_sim/ocp/transcription.h"

namespace nmpc {

class DirectShooting final : public Transcription {
 public:
  explicit DirectShooting(const OptimalControlProblem& problem);
  ~DirectShooting() override;

  /// The name it is registered under (transcription_registry.cc).
  static constexpr const char* kMethodName = "direct_shooting";
  const char* method_name() const override { return kMethodName; }
  double Objective(const ConstVectorRef& z) override;
  void Gradient(const ConstVectorRef& z, VectorRef gradient) override;
  void Constraints(const ConstVectorRef& z, VectorRef constraints) override;
  void JacobianValues(const ConstVectorRef& z, VectorRef values) override;
  void HessianValues(const ConstVectorRef& z, double sigma_f, const ConstVectorRef& lambda,
                     VectorRef values) override;
  /// X is the RK4 rollout from x0 (N+1 rows).
  void Extract(const Eigen::VectorXd& z, Eigen::MatrixXd* X, Eigen::MatrixXd* U) override;
  /// The path rows' multipliers shifted one knot.
  Eigen::VectorXd ShiftConstraintMultipliers(const Eigen::VectorXd& lambda) const override {
    Eigen::VectorXd out = lambda;
    ShiftPathMultipliers(lambda, &out);
    return out;
  }

 private:
  // One interval's workspace (intervals may be evaluated concurrently).
  struct IntervalWork {
    Eigen::VectorXd u, x_next;
    Eigen::MatrixXd A, B;
    Eigen::MatrixXd H_step;  // H_k: Hess_{x,u} of interval k's Lagrangian terms
  };
  // The backward recursion (direct_shooting.cc), per plant size.
  class HessianRecursion;
  template <int NX, int NU>
  class HessianRecursionArithmetic;
  static std::unique_ptr<HessianRecursion> MakeRecursion(int N, int nx, int nu);
  void Rollout(const ConstVectorRef& z);  // xs_ and work_[k].u (remembers z, t0, x0)
  void Linearize();                       // work_[k].A, .B at the rolled-out xs_ (once per rollout)
  double Cost(const ConstVectorRef& z);
  void Adjoint(double scale, bool with_path);  // p_ from xs_ and the A_k (+ path_px_)
  void Sensitivities();                        // Dx_[k] from the A_k, B_k
  void IntervalHessian(int k, double sigma_f, PlantWorkspace& ws);  // work_[k].H_step

  std::vector<std::unique_ptr<Rk4Step>> steps_;
  int hess_block_ = -1;
  std::vector<Eigen::VectorXd> xs_, p_;
  std::vector<IntervalWork> work_;  // per interval
  std::unique_ptr<HessianRecursion> recursion_;
  Eigen::VectorXd e_;
  Eigen::MatrixXd H_, GN_;
  // Path constraints: forward sensitivities, their adjoint terms, scratch.
  std::vector<Eigen::MatrixXd> Dx_;
  std::vector<Eigen::VectorXd> path_px_;
  std::vector<int> jac_path_;
  Eigen::MatrixXd path_local_;
  // The point of the last rollout (Ipopt evaluates f, the gradient and the
  // Hessian at the same iterate).
  bool have_rollout_ = false;
  bool have_linearization_ = false;  // work_[k].A, .B belong to the current rollout
  Eigen::VectorXd rollout_z_, rollout_x0_;
  double rollout_t0_ = 0.0;
};

}  // namespace nmpc
