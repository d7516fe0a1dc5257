#include "nmpc_sim/controllers/nmpc_controller.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "nmpc_sim/common/time_grid.h"
#include "nmpc_sim/ocp/interval_workers.h"
#include "nmpc_sim/ocp/transcription_capabilities.h"

namespace nmpc {

bool NmpcControllerOptions::IsValid(std::string* error) const {
  if (!(sample_period >= 0.0) || !std::isfinite(sample_period)) {
    if (error) *error = fmt::format("sample_period must be >= 0, got {}", sample_period);
    return false;
  }
  if (num_threads < 1 || num_threads > IntervalWorkers::kMaxThreads) {
    if (error)
      *error = fmt::format("num_threads must be in 1..{}, got {}", IntervalWorkers::kMaxThreads,
                           num_threads);
    return false;
  }
  if (!(iterate_tolerance > 0.0) || !std::isfinite(iterate_tolerance)) {
    if (error)
      *error = fmt::format("iterate_tolerance must be positive, got {}", iterate_tolerance);
    return false;
  }
  std::string message;
  const TranscriptionCapabilities* capabilities = CapabilitiesOf(method);
  if (!capabilities) {
    if (error) *error = fmt::format("unknown transcription method '{}'", method);
    return false;
  }
  if (solver == Solver::kSqp && !capabilities->sqp) {
    if (error)
      *error = fmt::format("solver sqp supports {} only, not {}",
                           MethodsWith(&TranscriptionCapabilities::sqp), method);
    return false;
  }
  if (solver == Solver::kSqp) {
    // SQP takes max_wall_time from `ipopt` and nothing else: Ipopt's own
    // checks (an application and a trial solve of its linear solver) are for
    // the solver that runs them.
    SqpSolver::Options checked = sqp;
    checked.max_wall_time = ipopt.max_wall_time;
    if (!checked.IsValid(&message)) {
      if (error) *error = "sqp: " + message;
      return false;
    }
    return true;
  }
  if (!ipopt.IsValid(&message)) {
    if (error) *error = "ipopt: " + message;
    return false;
  }
  return true;
}

const char* WarmStartName(NmpcControllerOptions::WarmStart warm_start) {
  return warm_start == NmpcControllerOptions::WarmStart::kShift ? "shift" : "none";
}

bool ParseWarmStart(const std::string& name, NmpcControllerOptions::WarmStart* warm_start) {
  if (name == "shift") *warm_start = NmpcControllerOptions::WarmStart::kShift;
  else if (name == "none") *warm_start = NmpcControllerOptions::WarmStart::kNone;
  else return false;
  return true;
}

const char* SolverName(NmpcControllerOptions::Solver solver) {
  return solver == NmpcControllerOptions::Solver::kIpopt ? "ipopt" : "sqp";
}

bool ParseSolver(const std::string& name, NmpcControllerOptions::Solver* solver) {
  if (name == "ipopt") *solver = NmpcControllerOptions::Solver::kIpopt;
  else if (name == "sqp") *solver = NmpcControllerOptions::Solver::kSqp;
  else return false;
  return true;
}

const char* OnFailureName(NmpcControllerOptions::OnFailure on_failure) {
  return on_failure == NmpcControllerOptions::OnFailure::kFallback ? "fallback" : "use_iterate";
}

bool ParseOnFailure(const std::string& name, NmpcControllerOptions::OnFailure* on_failure) {
  if (name == "fallback") *on_failure = NmpcControllerOptions::OnFailure::kFallback;
  else if (name == "use_iterate") *on_failure = NmpcControllerOptions::OnFailure::kUseIterate;
  else return false;
  return true;
}

NmpcController::NmpcController(const OptimalControlProblem& problem,
                               std::shared_ptr<const Reference> reference,
                               const NmpcControllerOptions& options)
    : options_(options), reference_(std::move(reference)) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("invalid NMPC options: " + error);
  transcription_ = MakeTranscription(options_.method, problem);
  // (SQP evaluates on its own workers: the transcription's would idle.)
  if (options_.solver != NmpcControllerOptions::Solver::kSqp)
    transcription_->SetNumThreads(options_.num_threads);
  const int nx = transcription_->num_states(), nu = transcription_->num_controls();
  if (reference_) {
    if (reference_->has_state() && reference_->num_states() != nx)
      throw std::invalid_argument(
          fmt::format("NMPC reference has {} states, the plant {}", reference_->num_states(), nx));
    if (reference_->has_control() && reference_->num_controls() != nu)
      throw std::invalid_argument(fmt::format("NMPC reference has {} controls, the plant {}",
                                              reference_->num_controls(), nu));
  }
  if (options_.solver == NmpcControllerOptions::Solver::kSqp) {
    SqpSolver::Options sqp = options_.sqp;
    sqp.max_wall_time = options_.ipopt.max_wall_time;
    sqp.num_threads = options_.num_threads;
    sqp_ = std::make_unique<SqpSolver>(transcription_.get(), sqp);
  } else {
    solver_ = std::make_unique<IpoptSolver>(transcription_.get(), options_.ipopt);
  }
  sample_period_ = options_.sample_period > 0.0 ? options_.sample_period : problem.dt;
  transcription_->VariableBounds(&z_lower_, &z_upper_);
  X_ref_.setZero(problem.N + 1, nx);
  U_ref_.setZero(transcription_->num_control_reference_rows(), nu);
}

void NmpcController::Reset() {
  have_plan_ = false;
  plan_z_.resize(0);
  have_iterate_start_ = false;
  iterate_z_.resize(0);
  last_u_.resize(0);
  last_guess_.resize(0);
  solve_records_.clear();
  plan_records_.clear();
  last_summary_ = IpoptSolver::Summary();
}

Eigen::VectorXd NmpcController::Clamp(const Eigen::VectorXd& z) const {
  return z.cwiseMax(z_lower_).cwiseMin(z_upper_);
}

void NmpcController::ColdGuess(const Eigen::VectorXd& x, Eigen::VectorXd* z) const {
  const Transcription& tr = *transcription_;
  // With a state reference, its samples (from the measured state at k = 0):
  // a flatness reference and its u_ref are a trajectory of the model, so the
  // guess is nearly feasible and optimal when the plant is near the reference.
  Eigen::MatrixXd X;
  if (reference_ && reference_->has_state()) {
    X = X_ref_;
    X.row(0) = x.transpose();
  } else {
    X = x.transpose().replicate(tr.horizon() + 1, 1);
  }
  *z = Clamp(tr.MakeGuess(X, U_ref_));
}

void NmpcController::ShiftPlan() {
  plan_z_ = transcription_->Shift(plan_z_);
  plan_multipliers_.bound_lower = transcription_->Shift(plan_multipliers_.bound_lower);
  plan_multipliers_.bound_upper = transcription_->Shift(plan_multipliers_.bound_upper);
  plan_multipliers_.constraints =
      transcription_->ShiftConstraintMultipliers(plan_multipliers_.constraints);
}

void NmpcController::Compute(double t, const Eigen::VectorXd& x, Eigen::VectorXd* u) {
  Transcription& tr = *transcription_;
  const int nx = tr.num_states(), nu = tr.num_controls(), N = tr.horizon();
  if (x.size() != nx)
    throw std::runtime_error(fmt::format("NMPC: state has {} entries, expected {}", x.size(), nx));
  if (!x.allFinite() || !std::isfinite(t))
    throw std::runtime_error(fmt::format("NMPC: non-finite state or time at t = {}", t));

  const double dt = tr.dt();
  const int control_rows = tr.num_control_reference_rows();
  if (reference_ && reference_->has_state()) SampleStates(*reference_, t, dt, N, &X_ref_);
  else X_ref_.setZero(N + 1, nx);
  if (reference_ && reference_->has_control())
    SampleControls(*reference_, t, dt, control_rows - 1, &U_ref_);
  else U_ref_.setZero(control_rows, nu);
  tr.SetProblemData(t, x, X_ref_, U_ref_);
  tr.SetPreviousControl(last_u_);
  tr.VariableBounds(&z_lower_, &z_upper_);  // x_0 may be fixed by bounds to x

  const bool rti = sqp_ && options_.sqp.rti;
  Eigen::VectorXd z0;
  IpoptSolver::Multipliers warm;
  bool use_multipliers = false;
  std::string start;
  if (options_.warm_start == NmpcControllerOptions::WarmStart::kNone) {
    z0.setZero(tr.num_variables());
    start = "zeros";
  } else if (have_iterate_start_ || have_plan_) {
    const bool from_iterate = have_iterate_start_;
    const Eigen::VectorXd& from = from_iterate ? iterate_z_ : plan_z_;
    const IpoptSolver::Multipliers& from_mult =
        from_iterate ? iterate_multipliers_ : plan_multipliers_;
    start = from_iterate ? "iterate" : "plan";
    z0 = tr.Shift(from);
    // (RTI prepares at the plan's predicted x_0: the measured state enters
    // only the feedback QP.)
    if (tr.num_state_knots() > 0 && !rti) z0.segment(tr.state_offset(0), nx) = x;
    // The knot the shift appends (a copy of the old last one) is a poor guess
    // for a moving reference: its defect is about |xdot| dt. With a state
    // reference, the new last knot starts from the reference instead (and
    // the new last control from the control reference, if there is one).
    if (tr.num_state_knots() > 0 && reference_ && reference_->has_state())
      z0.segment(tr.state_offset(tr.num_state_knots() - 1), nx) = X_ref_.row(N).transpose();
    if (reference_ && reference_->has_control()) {
      const int last = tr.num_control_knots() - 1;
      z0.segment(tr.control_offset(last), nu) =
          Clamp(tr.MakeGuess(Eigen::MatrixXd::Zero(tr.num_state_knots(), nx), U_ref_))
              .segment(tr.control_offset(last), nu);
    }
    warm.bound_lower = tr.Shift(from_mult.bound_lower);
    warm.bound_upper = tr.Shift(from_mult.bound_upper);
    warm.constraints = tr.ShiftConstraintMultipliers(from_mult.constraints);
    use_multipliers = true;
  } else {
    ColdGuess(x, &z0);
    start = "cold";
  }

  last_guess_ = z0;
  SqpSolver::Summary sqp_summary;
  if (sqp_) {
    if (rti) {
      sqp_->Prepare(z0, use_multipliers ? &warm : nullptr);
      sqp_summary = sqp_->Feedback();
    } else {
      sqp_summary = sqp_->Solve(z0, use_multipliers ? &warm : nullptr);
    }
    IpoptSolver::Summary& s = last_summary_;
    s = IpoptSolver::Summary();
    s.status = ToString(sqp_summary.status);
    s.success = sqp_summary.success;
    s.iterations = sqp_summary.iterations;
    s.objective = sqp_summary.objective;
    s.constraint_violation = sqp_summary.constraint_violation;
    s.bound_violation = sqp_summary.bound_violation;
    s.has_iterate = sqp_summary.has_iterate;
    s.solve_wall_s = sqp_summary.solve_wall_s;
    s.eval_wall_s = sqp_summary.eval_wall_s;
    s.warm_started = use_multipliers;
  } else {
    last_summary_ = solver_->Solve(z0, use_multipliers ? &warm : nullptr);
  }
  const Eigen::VectorXd& z = sqp_ ? sqp_->solution() : solver_->solution();
  const bool usable = last_summary_.success && z.allFinite();
  // A failed solve's iterate, if asked for and primal feasible (NaN
  // violations compare false).
  const IpoptSolver::Multipliers& mult = sqp_ ? sqp_->multipliers() : solver_->multipliers();
  const bool iterate_finite = last_summary_.has_iterate && z.allFinite() &&
                              mult.bound_lower.allFinite() && mult.bound_upper.allFinite() &&
                              mult.constraints.allFinite();
  const bool iterate_usable =
      !usable && options_.on_failure == NmpcControllerOptions::OnFailure::kUseIterate &&
      iterate_finite && last_summary_.constraint_violation <= options_.iterate_tolerance &&
      last_summary_.bound_violation <= options_.iterate_tolerance;
  // A solve stopped by a limit left an iterate that improves on its start.
  const bool stopped_by_limit = last_summary_.status == "Maximum_Iterations_Exceeded" ||
                                last_summary_.status == "Maximum_CpuTime_Exceeded" ||
                                last_summary_.status == "Maximum_WallTime_Exceeded";

  SolveRecord record;
  record.t = t;
  record.status = last_summary_.status;
  record.success = last_summary_.success;
  record.iterations = last_summary_.iterations;
  record.objective = last_summary_.objective;
  record.constraint_violation = last_summary_.constraint_violation;
  record.solve_wall_s = last_summary_.solve_wall_s;
  record.eval_wall_s = last_summary_.eval_wall_s;
  record.start = start;
  record.prepare_wall_s = sqp_summary.prepare_wall_s;
  record.feedback_wall_s = sqp_summary.feedback_wall_s;
  record.qp_iterations = sqp_summary.qp_iterations;

  have_iterate_start_ = false;
  if (usable || iterate_usable) {
    plan_z_ = z;
    plan_multipliers_ = mult;
    have_plan_ = true;
    record.used_iterate = iterate_usable;
    *u = tr.FirstControl(plan_z_);
  } else {
    record.fallback_used = true;
    if (stopped_by_limit && iterate_finite) {
      iterate_z_ = z;
      iterate_multipliers_ = mult;
      have_iterate_start_ = true;
    }
    if (have_plan_) {
      ShiftPlan();  // the plan now starts at this sample
      *u = tr.FirstControl(plan_z_);
    } else {
      Eigen::VectorXd u_ref = U_ref_.row(0).transpose();
      const auto& p = tr.problem();
      if (p.u_lower.size()) u_ref = u_ref.cwiseMax(p.u_lower);
      if (p.u_upper.size()) u_ref = u_ref.cwiseMin(p.u_upper);
      *u = u_ref;
    }
  }
  solve_records_.push_back(record);
  last_u_ = *u;

  if (options_.record_plans) {
    PlanRecord plan;
    plan.t_solve = t;
    plan.times.resize(N + 1);
    const TimeGrid at(t, dt);
    for (int k = 0; k <= N; ++k) plan.times(k) = at(k);
    Eigen::MatrixXd X, U;
    tr.Extract(z.allFinite() ? z : z0, &X, &U);
    plan.states = X;
    plan.controls.setConstant(N + 1, nu, std::numeric_limits<double>::quiet_NaN());
    plan.controls.topRows(U.rows()) = U;
    plan_records_.push_back(std::move(plan));
  }
}

}  // namespace nmpc
