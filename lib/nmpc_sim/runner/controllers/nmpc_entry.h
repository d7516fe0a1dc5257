#pragma once
// controller.type nmpc: a nonlinear MPC re-solving a transcribed optimal
// control problem every sample (controllers/nmpc_controller.h). Its keys
// share their meaning with trajopt's (scenario_serialize.h).

#include <optional>
#include <string>
#include <vector>

#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/scenario.h"

namespace nmpc {

struct NmpcSpec {
  std::string method;   ///< direct_transcription | direct_shooting | hermite_simpson
  int N = 10;           ///< horizon intervals
  double dt = 0.1;      ///< s, horizon step and sample period
  int nh = 2;           ///< RK4 substeps per interval (DT, DS)
  MatrixSpec Q, QN, R;  ///< QN defaults to Q
  MatrixSpec R_du;      ///< control-rate weight (default none)
  VectorSpec x_lower, x_upper, u_lower, u_upper;  ///< default unbounded
  std::optional<SoftSpec> x_bounds_soft;          ///< the state bounds as soft constraints
  std::vector<ConstraintSpec> constraints;        ///< path constraints
  bool terminal_state_constraint = false;
  bool terminal_control_constraint = false;
  bool dt_weighted = false;                  ///< cost.dt_weighted
  std::string control_hold = "linear";       ///< hermite_simpson: linear | zero_order
  std::string initial_state = "constraint";  ///< direct_transcription: constraint | bounds
  std::string warm_start = "shift";          ///< shift | none
  int threads = 1;                           ///< derivative threads (DT, DS; HS uses one)
  double max_solve_time = 0.0;               ///< s of wall time per solve, 0 = none
  std::string on_failure = "fallback";       ///< fallback | use_iterate
  double iterate_tolerance = 1e-6;           ///< use_iterate: max constraint/bound violation
  std::string solver = "ipopt";  ///< ipopt | sqp (direct_transcription, hermite_simpson)
  SqpSpec sqp;                   ///< solver: sqp
  IpoptSpec ipopt;
};

ControllerRegistration NmpcControllerEntry();

}  // namespace nmpc
