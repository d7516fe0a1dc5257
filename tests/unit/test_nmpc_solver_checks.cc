// NmpcControllerOptions::IsValid checks the options of the solver that runs:
// Ipopt's in full (registry, linear-solver probe) for solver ipopt, only the
// field SQP takes from them (max_wall_time) for solver sqp — an SQP run
// builds no Ipopt application.
#include <string>

#include <catch2/catch.hpp>

#include "nmpc_sim/controllers/nmpc_controller.h"

using nmpc::NmpcControllerOptions;

TEST_CASE("NMPC options: solver sqp is not checked against Ipopt's linear solvers", "[nmpc][sqp]") {
  NmpcControllerOptions options;
  options.ipopt.linear_solver = "no_such_solver";  // Ipopt's registry refuses it
  std::string error;
  options.solver = NmpcControllerOptions::Solver::kIpopt;
  CHECK_FALSE(options.IsValid(&error));
  CHECK_THAT(error, Catch::Contains("ipopt"));
  options.solver = NmpcControllerOptions::Solver::kSqp;
  error.clear();
  CHECK(options.IsValid(&error));
  CHECK(error.empty());
}

TEST_CASE("NMPC options: solver sqp still checks the budget it takes from ipopt", "[nmpc][sqp]") {
  NmpcControllerOptions options;
  options.solver = NmpcControllerOptions::Solver::kSqp;
  options.ipopt.max_wall_time = -1.0;
  std::string error;
  CHECK_FALSE(options.IsValid(&error));
  CHECK_THAT(error, Catch::Contains("max_wall_time"));
  options.ipopt.max_wall_time = 0.5;
  options.sqp.tol = 0.0;  // and SQP's own options
  CHECK_FALSE(options.IsValid(&error));
  CHECK_THAT(error, Catch::Contains("sqp"));
}
