#include "nmpc_sim/solvers/linear_solver_probe.h"

#include <map>
#include <mutex>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <fmt/format.h>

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
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l,
                       Number* g_u) override {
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

// Ipopt's status for the probe with `name` (silent: no journal).
Ipopt::ApplicationReturnStatus Probe(const std::string& name) {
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

std::mutex cache_mutex;
std::map<std::string, Ipopt::ApplicationReturnStatus>& Cache() {
  static std::map<std::string, Ipopt::ApplicationReturnStatus> cache;
  return cache;
}

bool LoadsLocked(const std::string& name) {
  auto& cache = Cache();
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, Probe(name)).first;
  return it->second == Ipopt::Solve_Succeeded;
}

}  // namespace

bool LinearSolverLoads(const std::string& name, std::string* error) {
  std::lock_guard<std::mutex> lock(cache_mutex);
  if (LoadsLocked(name)) return true;
  if (error) {
    std::string usable;
    for (const char* known : {"mumps", "ma27", "ma57", "ma77", "ma86", "ma97", "pardiso", "wsmp"})
      if (known != name && LoadsLocked(known)) usable += (usable.empty() ? "" : " | ") + std::string(known);
    *error = fmt::format("Ipopt cannot load linear solver '{}' in this build (a trial solve "
                         "with it fails); expected {}",
                         name, usable.empty() ? "a linear solver Ipopt can load" : usable);
  }
  return false;
}

}  // namespace nmpc
