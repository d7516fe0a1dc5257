// libnmpc_sim_ipopt.so: everything of nmpc-sim that calls Ipopt, loaded by
// the library on first use (nmpc_sim/solvers/ipopt_module.h says why, how
// and where from). It implements IpoptSolver's Ipopt side (the TNLP over a
// Transcription, the application, the per-solve limits: ipopt_solver.h
// documents them), the checks of ipopt_options.h through Ipopt's option
// registry, and the probe behind LinearSolverLoads (linear_solver_probe.cc). It calls no
// function of the library: only the Transcription's virtual functions and
// inline accessors, so it links Ipopt and nothing of nmpc-sim.

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "linear_solver_probe.h"
#include "nmpc_sim/solvers/ipopt_module.h"

namespace nmpc {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using Clock = std::chrono::steady_clock;

constexpr double kIpoptInfinity = 1e20;
// max_cpu_time at or above this means no limit (Ipopt's own convention).
constexpr double kNoCpuLimit = 1e6;

// CPU time of the whole process (user + system, every thread), s.
double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The per-solve CPU limit: the field, or options["max_cpu_time"] if set
// (which Ipopt would otherwise apply cumulatively).
double CpuLimit(const IpoptSolver::Options& o) {
  const auto it = o.options.find("max_cpu_time");
  if (it == o.options.end()) return o.max_cpu_time;
  if (const auto* d = std::get_if<double>(&it->second)) return *d;
  if (const auto* i = std::get_if<int>(&it->second)) return *i;
  const std::string& text = std::get<std::string>(it->second);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' ? v : NAN;
}

const char* StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

// The whole of `text` as a double or a long (std::stod / std::stol: no
// trailing characters); false when it is not one or is out of range.
template <typename T>
bool ParseWhole(const std::string& text, T* v) {
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, long>);
  std::size_t used = 0;
  try {
    if constexpr (std::is_same_v<T, double>) *v = std::stod(text, &used);
    else *v = std::stol(text, &used);
  } catch (...) {
    return false;
  }
  return used == text.size();
}

// Sets one option through Ipopt's registry; on failure writes a message.
bool SetIpoptOption(Ipopt::IpoptApplication* app, const std::string& name,
                    const IpoptOptionValue& value, std::string* error) {
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app->RegOptions()->GetOption(name);
  if (!Ipopt::IsValid(reg)) {
    *error = fmt::format("unknown Ipopt option '{}'", name);
    return false;
  }
  const Ipopt::RegisteredOptionType type = reg->Type();
  const char* type_name = type == Ipopt::OT_Number    ? "number"
                          : type == Ipopt::OT_Integer ? "integer"
                                                      : "string";
  auto bad = [&](const std::string& shown) {
    *error = fmt::format("invalid value {} for Ipopt option '{}' ({})", shown, name, type_name);
    return false;
  };
  Ipopt::OptionsList* list = Ipopt::GetRawPtr(app->Options());
  if (type == Ipopt::OT_Number) {
    double v = 0.0;
    if (const auto* s = std::get_if<std::string>(&value)) {
      if (!ParseWhole(*s, &v)) return bad("'" + *s + "'");
    } else if (const auto* i = std::get_if<int>(&value)) {
      v = *i;
    } else {
      v = std::get<double>(value);
    }
    if (!list->SetNumericValue(name, v, true, true)) return bad(fmt::format("{}", v));
    return true;
  }
  if (type == Ipopt::OT_Integer) {
    long v = 0;
    if (const auto* s = std::get_if<std::string>(&value)) {
      if (!ParseWhole(*s, &v)) return bad("'" + *s + "'");
    } else if (const auto* i = std::get_if<int>(&value)) {
      v = *i;
    } else {
      const double d = std::get<double>(value);
      if (d != std::floor(d) || std::abs(d) > 2e9) return bad(fmt::format("{}", d));
      v = static_cast<long>(d);
    }
    if (!list->SetIntegerValue(name, static_cast<Index>(v), true, true))
      return bad(fmt::format("{}", v));
    return true;
  }
  const auto* s = std::get_if<std::string>(&value);
  if (!s) return bad("(not a string)");
  if (!list->SetStringValue(name, *s, true, true)) return bad("'" + *s + "'");
  return true;
}

// Builds an application configured with `options`; null + error on failure.
Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeApplication(const IpoptSolver::Options& o,
                                                         std::string* error) {
  // Without a console journal nothing is ever printed (banner included).
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(o.print_level > 0);
  app->Options()->SetIntegerValue("print_level", o.print_level);
  app->Options()->SetStringValue("sb", "yes", true, true);  // banner off where registered
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    *error = "Ipopt initialisation failed";
    return nullptr;
  }
  const std::pair<const char*, IpoptOptionValue> fields[] = {
      {"tol", o.tol},
      {"mu_strategy", o.mu_strategy},
      {"max_iter", o.max_iter},
      {"linear_solver", o.linear_solver},
      {"warm_start_bound_push", o.warm_start_push},
      {"warm_start_mult_bound_push", o.warm_start_push},
      {"warm_start_slack_bound_push", o.warm_start_push},
  };
  for (const auto& [name, value] : fields)
    if (!SetIpoptOption(GetRawPtr(app), name, value, error)) return nullptr;
  for (const auto& [name, value] : o.options) {
    if (!SetIpoptOption(GetRawPtr(app), name, value, error)) return nullptr;
    // Checked by Ipopt's registry above, applied per solve by us instead.
    if (name == "max_cpu_time" && !SetIpoptOption(GetRawPtr(app), name, 1e6, error)) return nullptr;
  }
  return app;
}

// The TNLP: thin, allocation-free callbacks over the transcription.
//
// Every evaluation callback checks that what it hands Ipopt is finite and
// returns false otherwise (Ipopt's check_derivatives_for_naninf is off by
// default, and a NaN or Inf that reaches the linear solver can make it loop
// or abort). Ipopt treats a false return as an evaluation error: in a line
// search it cuts the step back; at a point it must use, the solve ends with
// Invalid_Number_Detected (a failed solve, which the caller records) -- never
// a non-finite number inside MUMPS. `nonfinite_evaluations_` counts them.
class TranscriptionTnlp final : public Ipopt::TNLP {
 public:
  using Multipliers = IpoptSolver::Multipliers;
  // The constraint bounds come from the library (Transcription::ConstraintBounds
  // is not virtual, and the module calls no library function).
  TranscriptionTnlp(Transcription* tr, const Eigen::VectorXd& c_lower,
                    const Eigen::VectorXd& c_upper)
      : tr_(tr), c_lower_(c_lower), c_upper_(c_upper) {
    n_ = tr->num_variables();
    m_ = tr->num_constraints();
    tr->VariableBounds(&z_lower_, &z_upper_);
    start_.setZero(n_);
    z_.setZero(n_);
    result_.bound_lower.setZero(n_);
    result_.bound_upper.setZero(n_);
    result_.constraints.setZero(m_);
  }

  // Per-solve inputs and outputs.
  Eigen::VectorXd start_;
  const Multipliers* warm_ = nullptr;
  Eigen::VectorXd z_;
  Multipliers result_;
  double objective_ = 0.0, violation_ = 0.0, bound_violation_ = 0.0, eval_s_ = 0.0;
  int nonfinite_evaluations_ = 0;
  bool finalized_ = false;
  // Per-solve limits (set by IpoptSolver::Solve) and which one stopped it.
  enum class Stop { kNone, kCpu, kWall };
  double cpu_limit_ = kNoCpuLimit, wall_limit_ = 0.0, cpu_start_ = 0.0;
  Clock::time_point wall_start_;
  Stop stopped_by_ = Stop::kNone;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = tr_->num_jacobian_nonzeros();
    nnz_h_lag = tr_->num_hessian_nonzeros();
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    tr_->VariableBounds(&z_lower_, &z_upper_);  // may follow the problem data (x_0 by bounds)
    for (Index i = 0; i < n; ++i) {
      x_l[i] = std::isinf(z_lower_(i)) ? -kIpoptInfinity : z_lower_(i);
      x_u[i] = std::isinf(z_upper_(i)) ? kIpoptInfinity : z_upper_(i);
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = c_lower_(i);
      g_u[i] = c_upper_(i);
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = start_;
    if (init_z) {
      if (!warm_) return false;
      Eigen::Map<Eigen::VectorXd>(z_L, n) = warm_->bound_lower;
      Eigen::Map<Eigen::VectorXd>(z_U, n) = warm_->bound_upper;
    }
    if (init_lambda && m > 0) {
      if (!warm_) return false;
      Eigen::Map<Eigen::VectorXd>(lambda, m) = warm_->constraints;
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    const auto t = Clock::now();
    obj_value = tr_->Objective(Eigen::Map<const Eigen::VectorXd>(x, n));
    eval_s_ += Seconds(t);
    return Finite(std::isfinite(obj_value));
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const auto t = Clock::now();
    Eigen::Map<Eigen::VectorXd> g(grad_f, n);
    tr_->Gradient(Eigen::Map<const Eigen::VectorXd>(x, n), g);
    eval_s_ += Seconds(t);
    return Finite(g.allFinite());
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    if (m == 0) return true;
    const auto t = Clock::now();
    Eigen::Map<Eigen::VectorXd> c(g, m);
    tr_->Constraints(Eigen::Map<const Eigen::VectorXd>(x, n), c);
    eval_s_ += Seconds(t);
    return Finite(c.allFinite());
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele_jac, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      for (Index i = 0; i < nele_jac; ++i) {
        iRow[i] = tr_->jacobian_rows()[i];
        jCol[i] = tr_->jacobian_cols()[i];
      }
      return true;
    }
    if (nele_jac == 0) return true;
    const auto t = Clock::now();
    Eigen::Map<Eigen::VectorXd> v(values, nele_jac);
    tr_->JacobianValues(Eigen::Map<const Eigen::VectorXd>(x, n), v);
    eval_s_ += Seconds(t);
    return Finite(v.allFinite());
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index nele_hess, Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      for (Index i = 0; i < nele_hess; ++i) {
        iRow[i] = tr_->hessian_rows()[i];
        jCol[i] = tr_->hessian_cols()[i];
      }
      return true;
    }
    const auto t = Clock::now();
    Eigen::Map<Eigen::VectorXd> v(values, nele_hess);
    static const double kNoMultipliers = 0.0;
    Eigen::Map<const Eigen::VectorXd> lam(m > 0 ? lambda : &kNoMultipliers, m);
    tr_->HessianValues(Eigen::Map<const Eigen::VectorXd>(x, n), obj_factor, lam, v);
    eval_s_ += Seconds(t);
    return Finite(v.allFinite());
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number* g, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    z_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    if (z_L) result_.bound_lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    if (z_U) result_.bound_upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    if (m > 0 && lambda) result_.constraints = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    objective_ = obj_value;
    violation_ = 0.0;
    for (Index i = 0; i < m && g; ++i) {
      const double below = c_lower_(i) - g[i], above = g[i] - c_upper_(i);
      violation_ = std::max(violation_, std::max(below, above));
      if (std::isnan(g[i])) violation_ = NAN;
    }
    if (!g && m > 0) violation_ = NAN;
    bound_violation_ = 0.0;
    for (Index i = 0; i < n; ++i) {
      const double below = z_lower_(i) - x[i], above = x[i] - z_upper_(i);
      bound_violation_ = std::max(bound_violation_, std::max(below, above));
      if (std::isnan(x[i])) bound_violation_ = NAN;
    }
    finalized_ = true;
  }

  // Once per iteration (also in the restoration phase): the per-solve limits.
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (cpu_limit_ < kNoCpuLimit && ProcessCpuSeconds() - cpu_start_ > cpu_limit_) {
      stopped_by_ = Stop::kCpu;
      return false;
    }
    if (wall_limit_ > 0.0 && Seconds(wall_start_) > wall_limit_) {
      stopped_by_ = Stop::kWall;
      return false;
    }
    return true;
  }

 private:
  bool Finite(bool finite) {
    if (!finite) ++nonfinite_evaluations_;
    return finite;
  }
  static double Seconds(Clock::time_point since) {
    return std::chrono::duration<double>(Clock::now() - since).count();
  }
  Transcription* tr_;
  int n_ = 0, m_ = 0;
  Eigen::VectorXd c_lower_, c_upper_, z_lower_, z_upper_;
};

// One IpoptSolver's Ipopt objects (reference counted; they live as long as
// the IpoptSolver).
class ModuleSolver final : public ipopt_module::Solver {
 public:
  ModuleSolver(const Ipopt::SmartPtr<TranscriptionTnlp>& tnlp,
               const Ipopt::SmartPtr<Ipopt::IpoptApplication>& app, double cpu_limit,
               double wall_limit)
      : tnlp_(tnlp), app_(app), cpu_limit_(cpu_limit), wall_limit_(wall_limit) {}

  IpoptSolver::Summary Solve(const Eigen::VectorXd& z0,
                             const IpoptSolver::Multipliers* warm) override {
    IpoptSolver::Summary summary;
    TranscriptionTnlp& impl = *tnlp_;
    impl.start_ = z0;
    impl.warm_ = warm;
    impl.eval_s_ = 0.0;
    impl.nonfinite_evaluations_ = 0;
    impl.finalized_ = false;
    impl.cpu_limit_ = cpu_limit_;
    impl.wall_limit_ = wall_limit_;
    impl.stopped_by_ = TranscriptionTnlp::Stop::kNone;
    Ipopt::IpoptApplication& app = *app_;
    app.Options()->SetStringValue("warm_start_init_point", warm ? "yes" : "no");
    const Ipopt::SmartPtr<Ipopt::TNLP> tnlp = Ipopt::GetRawPtr(tnlp_);
    const auto start = Clock::now();
    impl.wall_start_ = start;
    if (impl.cpu_limit_ < kNoCpuLimit) impl.cpu_start_ = ProcessCpuSeconds();
    Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
    bool done = false;
    if (optimized_once_) {
      try {
        status = app.ReOptimizeTNLP(tnlp);
        done = true;
      } catch (...) {
        done = false;  // e.g. the previous attempt never built the algorithm
      }
    }
    if (!done) {
      status = app.OptimizeTNLP(tnlp);
      optimized_once_ = true;
    }
    summary.solve_wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    summary.eval_wall_s = impl.eval_s_;
    summary.nonfinite_evaluations = impl.nonfinite_evaluations_;
    summary.status = StatusName(status);
    if (status == Ipopt::User_Requested_Stop && impl.stopped_by_ == TranscriptionTnlp::Stop::kCpu)
      summary.status = "Maximum_CpuTime_Exceeded";
    if (status == Ipopt::User_Requested_Stop && impl.stopped_by_ == TranscriptionTnlp::Stop::kWall)
      summary.status = "Maximum_WallTime_Exceeded";
    summary.success =
        status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
    summary.warm_started = warm != nullptr;
    Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app.Statistics();
    if (Ipopt::IsValid(stats)) summary.iterations = stats->IterationCount();
    summary.has_iterate = impl.finalized_ && impl.z_.allFinite();  // never a NaN iterate
    // A solution with a non-finite entry is never a success (and never
    // applied): the caller falls back as for any failed solve.
    if (summary.success && (!impl.finalized_ || !impl.z_.allFinite())) {
      summary.success = false;
      summary.status = StatusName(Ipopt::Invalid_Number_Detected);
    }
    if (impl.finalized_) {
      summary.objective = impl.objective_;
      summary.constraint_violation = impl.violation_;
      summary.bound_violation = impl.bound_violation_;
    } else {
      impl.z_ = z0;
      summary.objective = NAN;
      summary.constraint_violation = NAN;
      summary.bound_violation = NAN;
    }
    impl.warm_ = nullptr;
    return summary;
  }

  const Eigen::VectorXd& solution() const override { return tnlp_->z_; }
  const IpoptSolver::Multipliers& multipliers() const override { return tnlp_->result_; }

 private:
  Ipopt::SmartPtr<TranscriptionTnlp> tnlp_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  bool optimized_once_ = false;
  double cpu_limit_ = kNoCpuLimit, wall_limit_ = 0.0;
};

// One silent application whose registry answers option checks.
Ipopt::IpoptApplication* RegistryApplication() {
  static Ipopt::SmartPtr<Ipopt::IpoptApplication> app = [] {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> a = new Ipopt::IpoptApplication(false);
    a->Initialize("");
    return a;
  }();
  return Ipopt::GetRawPtr(app);
}
std::mutex registry_mutex;

bool CheckOption(const std::string& name, const IpoptOptionValue& value, std::string* error) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  Ipopt::IpoptApplication* app = RegistryApplication();
  std::string message;
  if (SetIpoptOption(app, name, value, &message)) return true;
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app->RegOptions()->GetOption(name);
  if (Ipopt::IsValid(reg) && reg->Type() == Ipopt::OT_String) {
    std::string valid;
    for (const auto& entry : reg->GetValidStrings())
      if (entry.value_ != "*") valid += (valid.empty() ? "" : " | ") + entry.value_;
    if (!valid.empty()) message += "; expected " + valid;
  }
  if (error) *error = message;
  return false;
}

std::vector<std::string> OptionNames() {
  std::lock_guard<std::mutex> lock(registry_mutex);
  std::vector<std::string> names;
  for (const auto& [name, option] : RegistryApplication()->RegOptions()->RegisteredOptionsList())
    names.push_back(name);
  return names;
}

bool ApplicationAccepts(const IpoptSolver::Options& options, std::string* error) {
  std::string message;
  if (Ipopt::IsValid(MakeApplication(options, &message))) return true;
  if (error) *error = message.empty() ? "Ipopt rejected the options" : message;
  return false;
}

ipopt_module::Solver* MakeSolver(Transcription* transcription, const Eigen::VectorXd& c_lower,
                                 const Eigen::VectorXd& c_upper,
                                 const IpoptSolver::Options& options, std::string* error) {
  std::string message;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = MakeApplication(options, &message);
  if (!Ipopt::IsValid(app)) {
    if (error) *error = message;
    return nullptr;
  }
  Ipopt::SmartPtr<TranscriptionTnlp> tnlp = new TranscriptionTnlp(transcription, c_lower, c_upper);
  return new ModuleSolver(tnlp, app, CpuLimit(options), options.max_wall_time);
}

const ipopt_module::Api kApi = {
    ipopt_module::kAbiVersion,
    sizeof(IpoptSolver::Options),
    sizeof(IpoptSolver::Summary),
    sizeof(IpoptSolver::Multipliers),
    &ApplicationAccepts,
    &ipopt_module::ProbeLinearSolver,
    &CheckOption,
    &OptionNames,
    &MakeSolver,
};

}  // namespace
}  // namespace nmpc

// The module's one exported symbol (the build gives everything else hidden
// visibility).
extern "C" __attribute__((visibility("default"))) const nmpc::ipopt_module::Api*
nmpc_sim_ipopt_module_api() {
  return &nmpc::kApi;
}
