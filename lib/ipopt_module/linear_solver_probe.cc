// The probe behind LinearSolverLoads (nmpc_sim/solvers/linear_solver_probe.h).
#include "linear_solver_probe.h"

#include <HSLLoader.h>
#include <fmt/format.h>
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

namespace nmpc {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// min z0^2 + z1^2  s.t.  z0 + z1 = 1 (solution z = (1/2, 1/2)).
class ProbeTnlp final : public Ipopt::TNLP {
 public:
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 2;
    m = 1;
    nnz_jac_g = 2;
    nnz_h_lag = 2;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    x_l[0] = x_l[1] = -1e20;
    x_u[0] = x_u[1] = 1e20;
    g_l[0] = g_u[0] = 1.0;
    return true;
  }
  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    x[0] = x[1] = 0.0;
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = x[0] * x[0] + x[1] * x[1];
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    g[0] = 2 * x[0];
    g[1] = 2 * x[1];
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    g[0] = x[0] + x[1];
    return true;
  }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      iRow[0] = iRow[1] = 0;
      jCol[0] = 0;
      jCol[1] = 1;
    } else {
      values[0] = values[1] = 1.0;
    }
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      iRow[0] = jCol[0] = 0;
      iRow[1] = jCol[1] = 1;
    } else {
      values[0] = values[1] = 2 * obj_factor;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number*, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {}
};

bool IsHsl(const std::string& name) {
  return name == "ma27" || name == "ma57" || name == "ma77" || name == "ma86" || name == "ma97";
}

// Whether the HSL library provides `name`, loading it first as Ipopt would
// (LSL_loadHSL with Ipopt 3.11's fixed name libhsl.so, found through the
// dynamic loader's search path). Ipopt 3.11
// checks this itself only for some of the HSL solvers: with ma97 and no HSL
// library its stub prints a message and ends the process (exit 1), so the
// trial solve must not run before this check.
bool HslProvides(const std::string& name, std::string* why) {
  if (!LSL_isHSLLoaded()) {
    char message[512] = {0};
    if (LSL_loadHSL(nullptr, message, sizeof message) != 0) {
      *why = message;
      return false;
    }
  }
  const bool available = name == "ma27"   ? LSL_isMA27available()
                         : name == "ma57" ? LSL_isMA57available()
                         : name == "ma77" ? LSL_isMA77available()
                         : name == "ma86" ? LSL_isMA86available()
                                          : LSL_isMA97available();
  if (!available) *why = fmt::format("the HSL library {} has no {}", LSL_HSLLibraryName(), name);
  return available;
}

// Ipopt's status for the probe problem solved with `name` (silent: no
// journal).
Ipopt::ApplicationReturnStatus TrialSolve(const std::string& name) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
  app->Options()->SetIntegerValue("print_level", 0);
  if (app->Initialize("") != Ipopt::Solve_Succeeded) return Ipopt::Internal_Error;
  if (!app->Options()->SetStringValue("linear_solver", name)) return Ipopt::Invalid_Option;
  try {
    return app->OptimizeTNLP(new ProbeTnlp());
  } catch (...) {
    return Ipopt::NonIpopt_Exception_Thrown;
  }
}

bool Loads(const std::string& name, std::string* why) {
  if (IsHsl(name) && !HslProvides(name, why)) return false;
  const Ipopt::ApplicationReturnStatus status = TrialSolve(name);
  if (status == Ipopt::Solve_Succeeded) return true;
  *why = status == Ipopt::Invalid_Option
             ? std::string("a trial solve with it ends with Invalid_Option")
             : fmt::format("a trial solve with it ends with Ipopt status {}",
                           static_cast<int>(status));
  return false;
}

}  // namespace

bool ipopt_module::ProbeLinearSolver(const std::string& name, std::string* error) {
  std::string why;
  if (Loads(name, &why)) return true;
  if (error) {
    std::string usable, ignored;
    for (const char* known : {"mumps", "ma27", "ma57", "ma77", "ma86", "ma97", "pardiso", "wsmp"})
      if (known != name && Loads(known, &ignored))
        usable += (usable.empty() ? "" : " | ") + std::string(known);
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ' || why.back() == '.'))
      why.pop_back();
    *error = fmt::format("Ipopt cannot load linear solver '{}' in this build ({}); expected {}",
                         name, why, usable.empty() ? "a linear solver Ipopt can load" : usable);
  }
  return false;
}

}  // namespace nmpc
