// Uses nmpc-sim as a library: a pendulum stabilised by direct-transcription NMPC,
// built from C++ objects rather than a scenario file. Prints the final state
// and a solve summary; exits non-zero if the loop did not settle.
#include <cmath>
#include <cstdio>
#include <memory>

#include "nmpc_sim/controllers/nmpc_controller.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/references/constant_reference.h"
#include "nmpc_sim/simulation/simulator.h"

int main() {
  auto plant = nmpc::MakePlant("pendulum");
  nmpc::OptimalControlProblem problem;
  problem.plant = plant.get();
  problem.N = 10;
  problem.dt = 0.1;
  problem.Q = Eigen::MatrixXd::Identity(2, 2);
  problem.QN = problem.Q;
  problem.R = 0.1 * Eigen::MatrixXd::Identity(1, 1);
  problem.u_lower = Eigen::VectorXd::Constant(1, -10.0);
  problem.u_upper = Eigen::VectorXd::Constant(1, 10.0);
  nmpc::NmpcControllerOptions options;
  options.method = "direct_transcription";
  problem.nh = 2;
  auto reference = std::make_shared<nmpc::ConstantReference>(2, 1, Eigen::VectorXd::Zero(2),
                                                             Eigen::VectorXd::Zero(1));
  nmpc::NmpcController controller(problem, reference, options);

  nmpc::SimulatorOptions sim;
  sim.t_end = 4.0;
  Eigen::VectorXd x0(2);
  x0 << 1.0, 0.0;
  const nmpc::SimulationResult result = nmpc::Simulate(*plant, controller, x0, sim);
  const Eigen::VectorXd& x = result.states.back();
  int failures = 0;
  for (const auto& s : *controller.solve_records()) failures += s.success ? 0 : 1;
  std::printf("pendulum NMPC: %s, x(%.1f) = [%.3g, %.3g], %zu solves, %d failed\n",
              result.ok ? "ok" : result.message.c_str(), result.times.back(), x(0), x(1),
              controller.solve_records()->size(), failures);
  return result.ok && failures == 0 && x.cwiseAbs().maxCoeff() < 1e-2 ? 0 : 1;
}
