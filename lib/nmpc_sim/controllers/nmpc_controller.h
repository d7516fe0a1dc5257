#pragma once
// NmpcController: receding-horizon nonlinear MPC (Rawlings, Mayne & Diehl,
// Model Predictive Control: Theory, Computation, and Design, 2nd ed., 2017,
// ch. 2 and 8) over one of the three transcriptions of nmpc_sim/ocp, solved
// by Ipopt (spec section 3), or, for direct transcription, by the SQP solver
// on the stagewise QP (solvers/sqp_solver.h; options.solver = kSqp).
//
// SQP: the same NLP, the same guesses and multipliers (in Ipopt's layout),
// the same failure handling below (its statuses: Solve_Succeeded,
// Maximum_Iterations_Exceeded and Maximum_WallTime_Exceeded as Ipopt's,
// Infeasible_QP, QP_Failure, Line_Search_Failure, Invalid_Input). With
// sqp.rti (real-time iterations) each sample runs SqpSolver::Prepare on the
// shifted plan, whose x_0 is the plan's prediction of the state (the
// measured state is not read), then SqpSolver::Feedback with the measured
// state: one QP, full step (status RTI_Step, a success). The first sample
// (no plan yet) prepares at the cold guess, which starts at the measured
// state. SolveRecord::prepare_wall_s / feedback_wall_s time the two phases.
//
// At every sample t (period dt of the problem unless overridden), with the
// measured state x:
//   X_ref row k = reference state at t + k dt (k = 0..N; zeros if the
//   reference has no state part), U_ref row k = reference control at
//   t + k dt (k = 0..N-1, or 0..N for Hermite-Simpson; zeros if it has no
//   control part); solve the NLP; apply u_0 with zero-order hold.
//
// Initial guess:
//   warm_start = none : the all-zeros vector, Ipopt's own multipliers
//                       (the reference's cold start, spec 3.0).
//   warm_start = shift: the previous plan (primal and all multipliers)
//                       shifted one sample (drop the first knot, repeat the
//                       last), with x_0 replaced by the measured state. The
//                       first solve (and any solve without a plan) starts
//                       from x repeated and the U_ref rows, each clamped into
//                       its bounds. Measured in test_nmpc_controller.cc and
//                       bench/bench_transcriptions.cc: on the pendulum this
//                       guess needs fewer Ipopt iterations than zeros.
//
// Control rate (problem.R_du): the control this controller returned last
// is the transcription's previous control (SetPreviousControl), so the
// rate term covers u_0 - u_prev from the second sample on; the first
// sample (and the first after Reset) has no u_0 term.
//
// Failures: a solve whose status is not Solve_Succeeded or
// Solved_To_Acceptable_Level (an iteration or time limit, an evaluation
// that was not finite, ...) is recorded (SolveRecord::success = false) and
// never thrown. Then:
//   on_failure = use_iterate, and Ipopt's last iterate z is finite and
//     primal feasible to iterate_tolerance (max violation of the constraint
//     rows c_L <= c(z) <= c_U and of the bounds z_L <= z <= z_U, both
//     absolute, unscaled): z becomes the plan and is applied
//     (used_iterate = true), as the Optimization.UseSuboptimalSolution
//     property of MATLAB's nlmpc (Model Predictive Control Toolbox) does.
//     Its multipliers warm-start the next solve.
//   otherwise (on_failure = fallback, the default): the controller applies
//     the next control of the previous plan (advanced by one sample per
//     failure; the plan's last control is repeated), or, without such a
//     plan, u_ref(t) clamped into the control bounds (fallback_used = true).
// The next solve (warm_start: shift) starts from the best point available,
// shifted one sample, with its multipliers (SolveRecord::start):
//   "iterate": the last iterate of a solve stopped by a limit
//     (Maximum_Iterations_Exceeded, Maximum_CpuTime_Exceeded,
//     Maximum_WallTime_Exceeded) when it and its multipliers are finite,
//     applied or not: it is the previous start improved by the iterations
//     the limit allowed;
//   "plan": otherwise the last applied plan (a success or an applied
//     iterate; after fallbacks, advanced as above);
//   "cold": only when there is neither (the first solve, or every solve so
//     far failed without a usable iterate).
// A failure thus never makes the next solve cold while a plan exists. A
// non-finite or wrongly sized state throws std::runtime_error (a fault that
// must end the run).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/ocp/optimal_control_problem.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/references/reference.h"
#include "nmpc_sim/solvers/ipopt_solver.h"
#include "nmpc_sim/solvers/sqp_solver.h"

namespace nmpc {

struct NmpcControllerOptions {
  enum class WarmStart {
    kShift,  ///< shifted previous primal-dual solution (default)
    kNone,   ///< zeros at every sample (the reference)
  };
  enum class OnFailure {
    kFallback,    ///< apply the previous plan's next control (default)
    kUseIterate,  ///< apply Ipopt's last iterate if primal feasible, else fall back
  };
  enum class Solver {
    kIpopt,  ///< Ipopt (default; every transcription)
    kSqp,    ///< SqpSolver (direct transcription, Hermite-Simpson)
  };
  /// Transcription of the horizon problem: a registered method name.
  std::string method = DefaultNmpcMethod();
  Solver solver = Solver::kIpopt;
  /// SQP options (solver kSqp); max_wall_time and num_threads are taken
  /// from ipopt.max_wall_time and num_threads.
  SqpSolver::Options sqp;
  WarmStart warm_start = WarmStart::kShift;
  /// Keep one PlanRecord per solve (plan_records()).
  bool record_plans = false;
  /// Seconds between samples; 0 means the problem's dt.
  double sample_period = 0.0;
  OnFailure on_failure = OnFailure::kFallback;
  /// use_iterate: the largest constraint-row and bound violation (absolute)
  /// at which a failed solve's iterate is still applied.
  double iterate_tolerance = 1e-6;
  /// Ipopt options (defaults: the reference's tol 1e-7, adaptive mu, silent).
  /// The per-solve real-time budget is ipopt.max_wall_time.
  IpoptSolver::Options ipopt;
  /// Threads sharing the horizon intervals' derivative work
  /// (Transcription::SetNumThreads; direct transcription and direct
  /// shooting). The results are bit-for-bit the same for any count.
  int num_threads = 1;

  /// The options of the solver that runs: `ipopt` in full for kIpopt (its
  /// registry and linear-solver probe, IpoptSolver::Options::IsValid), only
  /// ipopt.max_wall_time for kSqp.
  bool IsValid(std::string* error) const;
};

/// "shift" / "none".
const char* WarmStartName(NmpcControllerOptions::WarmStart warm_start);
[[nodiscard]] bool ParseWarmStart(const std::string& name,
                                  NmpcControllerOptions::WarmStart* warm_start);
/// "ipopt" / "sqp".
const char* SolverName(NmpcControllerOptions::Solver solver);
[[nodiscard]] bool ParseSolver(const std::string& name, NmpcControllerOptions::Solver* solver);
/// "fallback" / "use_iterate".
const char* OnFailureName(NmpcControllerOptions::OnFailure on_failure);
[[nodiscard]] bool ParseOnFailure(const std::string& name,
                                  NmpcControllerOptions::OnFailure* on_failure);

class NmpcController final : public Controller {
 public:
  /// `problem.plant` (the controller's model) must outlive the controller.
  /// `reference` may be null (zero references). Throws std::invalid_argument
  /// for an invalid problem, options or reference dimensions.
  NmpcController(const OptimalControlProblem& problem, std::shared_ptr<const Reference> reference,
                 const NmpcControllerOptions& options = NmpcControllerOptions());

  /// controller.type of a scenario (runner/controllers/nmpc_entry.cc).
  static constexpr const char kTypeName[] = "nmpc";
  /// kTypeName.
  const std::string& type_name() const override { return type_name_; }
  int num_controls() const override { return transcription_->num_controls(); }
  double sample_period() const override { return sample_period_; }
  /// Forgets the plan and the records.
  void Reset() override;
  void Compute(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) override;
  const std::vector<SolveRecord>* solve_records() const override { return &solve_records_; }
  const std::vector<PlanRecord>* plan_records() const override {
    return options_.record_plans ? &plan_records_ : nullptr;
  }

  const NmpcControllerOptions& options() const { return options_; }
  const Transcription& transcription() const { return *transcription_; }
  /// The summary of the most recent solve.
  const IpoptSolver::Summary& last_summary() const { return last_summary_; }
  /// The starting point of the most recent solve (before Ipopt projects it
  /// into the bounds).
  const Eigen::VectorXd& last_initial_guess() const { return last_guess_; }

 private:
  void ColdGuess(const Eigen::VectorXd& x, Eigen::VectorXd* z) const;
  void ShiftPlan();  // advance plan_ by one sample
  Eigen::VectorXd Clamp(const Eigen::VectorXd& z) const;

  std::string type_name_ = kTypeName;
  NmpcControllerOptions options_;
  std::shared_ptr<const Reference> reference_;
  std::unique_ptr<Transcription> transcription_;
  std::unique_ptr<IpoptSolver> solver_;  // solver kIpopt
  std::unique_ptr<SqpSolver> sqp_;       // solver kSqp
  double sample_period_;
  Eigen::VectorXd z_lower_, z_upper_;

  bool have_plan_ = false;
  Eigen::VectorXd plan_z_;
  IpoptSolver::Multipliers plan_multipliers_;
  // The point the next solve shifts from, when it is not the plan: a
  // limit-stopped solve's iterate.
  bool have_iterate_start_ = false;
  Eigen::VectorXd iterate_z_;
  IpoptSolver::Multipliers iterate_multipliers_;
  Eigen::MatrixXd X_ref_, U_ref_;
  Eigen::VectorXd last_u_;  // the control returned last (empty: none yet)
  IpoptSolver::Summary last_summary_;
  Eigen::VectorXd last_guess_;
  std::vector<SolveRecord> solve_records_;
  std::vector<PlanRecord> plan_records_;
};

}  // namespace nmpc
