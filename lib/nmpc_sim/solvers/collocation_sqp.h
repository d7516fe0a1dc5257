#pragma once
// CollocationSqp: the SQP of sqp_solver.h for the Hermite-Simpson NLP
// (ocp/hermite_simpson.h), used by SqpSolver for that method. Same options,
// statuses, globalisation (l1 merit, Armijo backtracking), inexact-QP rule
// (InexactQpStepUsable), convergence test
// (the NLP's KKT residual, absolute inf-norm) and RTI split as the
// direct-transcription SQP; this header states what differs.
//
// The NLP is read only through the Transcription interface (Objective,
// Gradient, Constraints, the sparse JacobianValues / HessianValues), so it
// is exactly the one Ipopt solves (cost with its quadrature, bounds, both
// control holds), with z and the multipliers in Ipopt's layout
// (L = J + lambda'c - zL'(z - l) + zU'(z - u)).
//
// Rows: c_0 = x0 - x_0; defects d_k(x_k, x_{k+1}, u_k [, u_{k+1}]) (k < N);
// xr_N - x_N and ur_N - u_N when the terminal constraints are on.
//
// Stagewise form. The linearised defect
//   Da dx_k + Db dx_{k+1} + Dua du_k + Dub du_{k+1} + d_k = 0   (Dub = 0 for zero_order)
// is solved for dx_{k+1} (Db = -3/(2h) I + O(1), invertible for small h;
// a singular Db is kQpFailure):
//   dx_{k+1} = A_k dx_k + B_k du_k + C_k du_{k+1} + b_k,  [A B C b] = -Db^-1 [Da Dua Dub d].
// The linear hold's du_{k+1} is a later stage's control, so the QP state is
// augmented with the knot's control, s_{k+1} = [dx_k; du_k] (nx + nu), and
// the QP control of stage j is w_j = du_j (j = 0..N): N + 1 QP stages,
//   stage 0:     s_1 = [0; I] w_0 + [x0 - x_0; 0]         (s_0 a dummy, fixed at 0)
//   stage k + 1: s_{k+2} = [A_k B_k; 0 0] s_{k+1} + [C_k; I] w_{k+1} + [b_k; 0],
// bounds on s_{k+1} are the bounds of (x_k, u_k), the terminal constraints
// are bounds on s_{N+1} (intersected with the variable bounds). The same
// form serves the zero-order hold (C = 0).
//
// Hessian. Each knot's cost block is split equally among the intervals
// whose local variables v_k = [x_k, x_{k+1}, u_k (, u_{k+1})] hold it (the
// zero-order hold's u_N, in none, goes to the terminal stage), and interval
// k's piece H_k = cost share (+ exact: Hess_v(lambda_k' d_k), from
// HermiteSimpson::HessianValues with the defect multipliers of one parity of
// k at a time, so the pieces do not overlap) is, for the exact Hessian,
// projected onto eigenvalues >= hessian_floor (exact when every piece is
// PD; the sum of PSD pieces keeps every Riccati step well posed). The
// pieces couple x_k with x_{k+1}: substituting the linearised dynamics,
// v_k = T_k [s_{k+1}; w_{k+1}] + t_k (t_k: b_k in the x_{k+1} slot), gives
// stage k + 1 the block T'H_k T and linear term T'H_k t_k, equal to the
// original QP's objective on its feasible set. The dynamics multipliers of
// that QP then differ from the original's by the substituted term's gradient:
//   pi_k = pi_k(QP) + (H_k v_k*)_{x_{k+1}},
// and lambda(defect k) = -Db^-T pi_k (the QP row is -Db^-1 times the
// linearised defect), lambda(c_0) = pi_0(QP)'s x part, the terminal rows'
// multipliers lam_l - lam_u of s_{N+1}.
//
// Not supported (std::invalid_argument, as for direct transcription): path
// constraints, R_du. Evaluation is on the calling thread (the
// transcription's own derivative code); num_threads is not used.

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "nmpc_sim/ocp/transcription.h"
#include "nmpc_sim/solvers/ipopt_solver.h"
#include "nmpc_sim/solvers/sqp_solver.h"
#include "nmpc_sim/solvers/stagewise_qp.h"

namespace nmpc {

class CollocationSqp {
 public:
  using Options = SqpSolver::Options;
  using Summary = SqpSolver::Summary;
  using Status = SqpSolver::Status;

  /// `transcription` must be a HermiteSimpson; not owned. Throws std::invalid_argument.
  CollocationSqp(Transcription* transcription, const Options& options);

  Summary Solve(const Eigen::VectorXd& z0, const IpoptSolver::Multipliers* warm);
  void Prepare(const Eigen::VectorXd& z0, const IpoptSolver::Multipliers* warm);
  Summary Feedback();

  const Eigen::VectorXd& solution() const { return z_; }
  const IpoptSolver::Multipliers& multipliers() const { return mult_; }

 private:
  struct Slot {
    int k = -1, a = 0, b = 0;  // interval (or knot), local row / column
  };
  int Local(int col, int k) const;  // local index of variable `col` in interval k, -1 if none
  void Load(const Eigen::VectorXd& z0, const IpoptSolver::Multipliers* warm, bool pin_x0);
  bool Linearize();
  bool BuildQp();
  void ReadQpSolution();  // d_, lambda_qp_, zl_qp_, zu_qp_
  double KktResidual();
  double Evaluate(const Eigen::VectorXd& z, double nu, double* objective, double* l1);
  Summary Finish(Summary s, Status status, const char* message);

  Transcription* tr_;
  Options options_;
  int nx_, nu_, N_, nl_, ns_, n_, m_;
  bool linear_;
  bool exact_;
  int term_x_row_ = -1, term_u_row_ = -1;
  Eigen::VectorXd zl_, zu_;
  // Sparse structure maps.
  std::vector<Slot> jac_slot_;      // per Jacobian nonzero: defect k, row, local column
  std::vector<Slot> hess_slot_[2];  // per Hessian nonzero, per parity: interval, local a, b
  std::vector<Slot> cost_slot_;     // per Hessian nonzero: knot, index in [x; u] (a, b)
  bool have_cost_ = false;
  std::vector<Eigen::MatrixXd> cost_;        // per knot (nx+nu)^2: the cost Hessian
  std::vector<Eigen::MatrixXd> cost_piece_;  // per interval nl^2: its cost share
  std::vector<Eigen::MatrixXd> piece_;       // per interval nl^2: H_k
  std::vector<Eigen::MatrixXd> Ddef_;        // per interval nx x nl
  std::vector<Eigen::MatrixXd> AB_;          // per interval nx x nl: -Db^-1 [Da 0 Dua Dub]
  std::vector<Eigen::VectorXd> bk_;          // per interval: -Db^-1 d_k
  std::vector<Eigen::PartialPivLU<Eigen::MatrixXd>> lu_;
  Eigen::MatrixXd T_, HT_, block_, terminal_cost_, P_;
  Eigen::VectorXd lv_, hv_, lin_, pi1_, y_, st_;
  const char* failure_ = nullptr;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig_;

  StagewiseQpDims dims_;
  StagewiseQp qp_;
  StagewiseQpSolution qp_sol_;
  std::unique_ptr<StagewiseQpSolver> qp_solver_;

  Eigen::VectorXd z_, z_trial_, d_, grad_, c_, c_trial_, jac_, hess_, lam_par_;
  Eigen::VectorXd lambda_qp_, zl_qp_, zu_qp_;
  IpoptSolver::Multipliers mult_;
  double nu_merit_ = 0.0;
  double eval_s_ = 0.0;
  bool prepared_ = false;
  Status prepare_status_ = Status::kNotSolved;
  double prepare_s_ = 0.0;
};

}  // namespace nmpc
