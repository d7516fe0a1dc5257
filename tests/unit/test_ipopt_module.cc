// The Ipopt module (nmpc_sim/solvers/ipopt_module.h): loaded only when
// something uses Ipopt, and a module that cannot be loaded is a located
// error, never a crash. The CLI cases run the nmpc-sim executable with
// NMPC_SIM_IPOPT_MODULE set (the module is loaded once per process, so the
// failures cannot be provoked in this one).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "nmpc_sim/solvers/ipopt_module.h"
#include "nmpc_sim/solvers/ipopt_options.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = NMPC_SIM_SOURCE_DIR;

using Outcome = nmpc_test::CliOutcome;

Outcome Run(const std::string& env, const std::string& args) {
  return nmpc_test::RunBinaryCaptured(args, env + " ");
}

std::string Scenario(const std::string& name) { return (kSource / "scenarios" / name).string(); }

}  // namespace

TEST_CASE("the Ipopt module loads in the build tree and answers option checks", "[ipopt][module]") {
  std::string error;
  const nmpc::ipopt_module::Api* api = nmpc::ipopt_module::Load(&error);
  REQUIRE(api != nullptr);
  CHECK(api->abi_version == nmpc::ipopt_module::kAbiVersion);
  CHECK(nmpc::CheckIpoptOption("tol", 1e-8, &error));
  CHECK_FALSE(nmpc::CheckIpoptOption("no_such_option", 1, &error));
  CHECK_THAT(error, Catch::Contains("unknown Ipopt option 'no_such_option'"));
}

TEST_CASE("a missing Ipopt module is a located error for solver ipopt only",
          "[ipopt][module][cli]") {
  const std::string missing = "NMPC_SIM_IPOPT_MODULE=/nonexistent/libnmpc_sim_ipopt.so";
  const Outcome ipopt = Run(missing, "validate " + Scenario("quad_lemniscate_dt.yaml"));
  CHECK(ipopt.exit_code == 2);
  CHECK_THAT(ipopt.output, Catch::Contains("controller.ipopt"));
  CHECK_THAT(ipopt.output, Catch::Contains("Ipopt is not available"));
  CHECK_THAT(ipopt.output, Catch::Contains("/nonexistent/libnmpc_sim_ipopt.so"));
  // Solver sqp never needs the module: validation and a short run succeed.
  CHECK(Run(missing, "validate " + Scenario("quad_lemniscate_dt_sqp.yaml")).exit_code == 0);
  const fs::path out =
      fs::temp_directory_path() / ("nmpc_sim_ipopt_module_run_" + std::to_string(::getpid()));
  const Outcome sqp = Run(missing, "run " + Scenario("quad_lemniscate_dt_sqp.yaml") + " -q -o " +
                                       out.string() + " --force --set simulation.t_end=0.2");
  CHECK(sqp.exit_code == 0);
  CHECK(fs::exists(out / "trajectory.csv"));
  fs::remove_all(out);
}

TEST_CASE("a file that is not the Ipopt module is refused with the loader's reason",
          "[ipopt][module][cli]") {
  // A YAML file is no shared library: dlopen refuses it.
  const std::string bogus = "NMPC_SIM_IPOPT_MODULE=" + Scenario("quad_lemniscate_dt.yaml");
  const Outcome o = Run(bogus, "validate " + Scenario("quad_lemniscate_dt.yaml"));
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("cannot load the Ipopt module"));
}

TEST_CASE("solver sqp does not load Ipopt", "[ipopt][module][cli]") {
  // glibc's loader names every object it loads under LD_DEBUG=files.
  const Outcome sqp = Run("LD_DEBUG=files", "validate " + Scenario("quad_lemniscate_dt_sqp.yaml"));
  CHECK(sqp.exit_code == 0);
  CHECK_THAT(sqp.output, !Catch::Contains("libipopt") && !Catch::Contains("libnmpc_sim_ipopt"));
  const Outcome ipopt = Run("LD_DEBUG=files", "validate " + Scenario("quad_lemniscate_dt.yaml"));
  CHECK(ipopt.exit_code == 0);
  CHECK_THAT(ipopt.output, Catch::Contains("libnmpc_sim_ipopt.so") && Catch::Contains("libipopt"));
}
