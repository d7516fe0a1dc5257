// A plant of one's own from C++: the ball and beam (ball_and_beam.h) is
// registered with one line, after which scenarios name it like a built-in
// plant (validation, parameter ranges, `--set plant.params.m=...`, every
// NMPC method, trajopt, the LQR controllers). This program runs a
// direct-transcription NMPC that moves the ball from r = 0.2 m to the
// beam's centre, writes the usual results folder, and exits non-zero unless
// the run's status is ok (every solve converged, no bound left).
//
//   custom_plant [OUTPUT_DIR]     (default: ./custom_plant_results)
#include <cmath>
#include <cstdio>
#include <string>

#include "ball_and_beam.h"
#include "nmpc_sim/models/plant_registry.h"
#include "nmpc_sim/runner/controllers/built_in_controllers.h"
#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/scenario/scenario_io.h"

namespace {

const char* kScenario = R"(
name: ball_and_beam_nmpc
description: the ball moved from r = 0.2 m to the centre of the beam
plant:
  type: ball_and_beam
  x0: [0.2, 0.0, 0.0, 0.0]
reference:
  type: constant
  state: {r: 0, dr: 0, a: 0, da: 0}
  control: 0
controller:
  type: nmpc
  method: direct_transcription
  N: 20
  dt: 0.05
  Q: {r: 100, dr: 1, a: 10, da: 0.1}
  R: 10
  u_lower: -0.5
  u_upper: 0.5
  x_lower: {a: -0.5}
  x_upper: {a: 0.5}
simulation:
  t_end: 4.0
)";

}  // namespace

int main(int argc, char** argv) {
  nmpc::RegisterBuiltInControllers();  // before any scenario is read
  nmpc::RegisterPlant(nmpc::CompiledPlant<BallAndBeamModel>("ball and beam (Hauser et al. 1992)"));

  const std::string out = argc > 1 ? argv[1] : "custom_plant_results";
  try {
    const nmpc::Scenario scenario = nmpc::LoadScenarioFromString(kScenario, "ball_and_beam.yaml");
    nmpc::RunOptions options;
    options.output_dir = out;
    options.force = true;  // replaces only a folder nmpc-sim wrote before
    const nmpc::RunReport report = nmpc::RunScenario(scenario, options);
    std::printf("%s\n", report.brief.c_str());
    return report.status == nmpc::RunStatus::kOk ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_plant: %s\n", e.what());
    return 2;
  }
}
