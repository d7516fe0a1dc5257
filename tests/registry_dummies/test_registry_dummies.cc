// The registries' acceptance test: a dummy plant (dummy_plant.h) and a dummy
// transcription (dummy_transcription.h), each one file plus the one
// registration line below. This program also compiles the generic tests
// (tests/unit/test_models.cc, test_lqr.cc, test_transcriptions.cc), which
// enumerate the registries, so the dummies go through them without an edit
// there; the cases here check what only the dummies can show: the
// documentation lists them, the scenario path reads, validates and solves
// them, and the registration's capabilities are what is enforced.
//
// The registrations run during static initialisation, before Catch2's main:
// every test sees them (the registries are function-local statics, so the
// order of initialisation across files does not matter).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "../unit/test_support.h"
#include "dummy_plant.h"
#include "dummy_transcription.h"
#include "nmpc_sim/models/plant_factory.h"
#include "nmpc_sim/models/plant_registry.h"
#include "nmpc_sim/ocp/transcription_registry.h"
#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/runner/run_trajopt.h"
#include "nmpc_sim/scenario/scenario_io.h"

namespace {

// The two registration lines.
const bool kPlantRegistered = (nmpc::RegisterPlant(nmpc::CompiledPlant<dummies::DuffingModel>(
                                   "dummy: forced Duffing oscillator")),
                               true);
const bool kMethodRegistered =
    (nmpc::RegisterTranscription(nmpc::TranscriptionClass<dummies::RenamedDirectTranscription>(
         "dummy: direct transcription renamed",
         dummies::RenamedDirectTranscription::Capabilities())),
     true);

namespace fs = std::filesystem;
const fs::path kSource = NMPC_SIM_SOURCE_DIR;

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// The lines of `text` that contain `key`.
std::string LinesWith(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.find(key) != std::string::npos) out += line + "\n";
  return out;
}

// A CSV's text without its measured-time columns (names containing "wall").
std::string CsvWithoutTimes(const fs::path& path) {
  std::ifstream in(path);
  std::string line, out;
  std::vector<bool> keep;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (header) {
      for (const std::string& c : cells) keep.push_back(c.find("wall") == std::string::npos);
      header = false;
    }
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i >= keep.size() || keep[i]) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

std::string ScenarioErrors(const std::string& path, const std::vector<std::string>& sets) {
  std::vector<nmpc::ScenarioOverride> overrides;
  for (const std::string& s : sets) overrides.push_back(nmpc::ParseOverride(s));
  try {
    nmpc::LoadScenario(path, overrides);
  } catch (const nmpc::ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the dummies are registered and documented by nmpc-sim keys", "[dummies]") {
  REQUIRE(kPlantRegistered);
  REQUIRE(kMethodRegistered);
  CHECK(Contains(nmpc::PlantTypeNames(), "dummy_duffing"));
  CHECK(Contains(nmpc::ScenarioPlantTypes(), "dummy_duffing"));
  CHECK(Contains(nmpc::TranscriptionMethodNames(), "dummy_direct"));
  const std::string keys = nmpc::ScenarioKeysMarkdown();
  // The choice lists of plant.type and of both method keys.
  CHECK(LinesWith(keys, "| `plant.type` |").find("dummy_duffing") != std::string::npos);
  CHECK(LinesWith(keys, "| `controller.method`").find("dummy_direct") != std::string::npos);
  CHECK(LinesWith(keys, "| `trajopt.method` |").find("dummy_direct") != std::string::npos);
  // The plant tables: states and controls with units, every parameter.
  CHECK(keys.find("| dummy_duffing | `p` [m], `v` [m/s] | `f` [N] |") != std::string::npos);
  for (const char* p : {"m", "k", "beta", "c"})
    CHECK(keys.find(std::string("| dummy_duffing | `") + p + "` |") != std::string::npos);
}

TEST_CASE(
    "the factory builds the dummy transcription and enforces its registration's "
    "capabilities, not its class's",
    "[dummies]") {
  auto plant = nmpc::MakePlant("dummy_duffing", {{"beta", 0.5}});
  CHECK(plant->type_name() == "dummy_duffing");
  nmpc::OptimalControlProblem p;
  p.plant = plant.get();
  p.N = 6;
  p.dt = 0.1;
  p.Q = Eigen::MatrixXd::Identity(2, 2);
  p.QN = p.Q;
  p.R = Eigen::MatrixXd::Identity(1, 1);
  auto dummy = nmpc::MakeTranscription("dummy_direct", p);
  auto base = nmpc::MakeTranscription("direct_transcription", p);
  CHECK(std::string(dummy->method_name()) == "dummy_direct");
  CHECK(dummy->num_variables() == base->num_variables());
  CHECK(dummy->num_constraints() == base->num_constraints());
  // The class (direct transcription) takes initial_state: bounds; the
  // registration does not claim it, so the factory refuses it.
  p.initial_state = nmpc::OptimalControlProblem::InitialState::kBounds;
  CHECK_NOTHROW(nmpc::MakeTranscription("direct_transcription", p));
  CHECK_THROWS_WITH(nmpc::MakeTranscription("dummy_direct", p),
                    "dummy_direct does not support initial_state bounds");
  CHECK(nmpc::MethodsWith(&nmpc::TranscriptionCapabilities::threads).find("dummy_direct") ==
        std::string::npos);
  CHECK(nmpc::MethodsWith(&nmpc::TranscriptionCapabilities::state_bounds).find("dummy_direct") !=
        std::string::npos);
  // A second registration under a taken name is refused.
  CHECK_THROWS_WITH(nmpc::RegisterTranscription(
                        nmpc::TranscriptionClass<dummies::RenamedDirectTranscription>("again", {})),
                    Catch::Contains("registered already"));
}

TEST_CASE("the scenario path validates the dummy transcription by its registration", "[dummies]") {
  const std::string dt = (kSource / "scenarios/pendulum_nmpc_dt.yaml").string();
  CHECK(ScenarioErrors(dt, {"controller.method=dummy_direct"}).empty());
  const std::string threads =
      ScenarioErrors(dt, {"controller.method=dummy_direct", "controller.threads=2"});
  CHECK(threads.find("controller.threads") != std::string::npos);
  CHECK(threads.find("dummy_direct evaluates on one thread") != std::string::npos);
  const std::string sqp =
      ScenarioErrors(dt, {"controller.method=dummy_direct", "controller.solver=sqp"});
  CHECK(sqp.find("found method dummy_direct") != std::string::npos);
  const std::string bounds =
      ScenarioErrors(dt, {"controller.method=dummy_direct", "controller.initial_state=bounds"});
  CHECK(bounds.find("controller.initial_state") != std::string::npos);
}

TEST_CASE("the dummy transcription closes the loop as the method it renames", "[dummies]") {
  const std::string path = (kSource / "scenarios/pendulum_nmpc_dt.yaml").string();
  const nmpc::Scenario dt = nmpc::LoadScenario(path);
  const nmpc::Scenario dummy =
      nmpc::LoadScenario(path, {nmpc::ParseOverride("controller.method=dummy_direct")});
  const fs::path a = nmpc_test::FreshDir("nmpc_sim_dummies_", "dt");
  const fs::path b = nmpc_test::FreshDir("nmpc_sim_dummies_", "dummy");
  const nmpc::RunReport ra = nmpc::RunScenario(dt, {a.string(), false, {}});
  const nmpc::RunReport rb = nmpc::RunScenario(dummy, {b.string(), false, {}});
  REQUIRE(ra.ok);
  REQUIRE(rb.ok);
  CHECK(rb.status == nmpc::RunStatus::kOk);
  const std::string ta = CsvWithoutTimes(a / "trajectory.csv");
  CHECK(ta.size() > 100);
  CHECK(ta == CsvWithoutTimes(b / "trajectory.csv"));
  CHECK(nmpc_test::ReadText(b / "scenario.resolved.yaml").find("method: dummy_direct") !=
        std::string::npos);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("a trajopt scenario plans the dummy plant with the dummy transcription", "[dummies]") {
  const std::string text =
      "name: dummies\n"
      "plant: {type: dummy_duffing, x0: [1.0, 0.0], params: {beta: 0.5}}\n"
      "trajopt:\n"
      "  method: dummy_direct\n"
      "  N: 20\n"
      "  tf: 2.0\n"
      "  Q: 1\n"
      "  R: 0.1\n"
      "  u_lower: -5\n"
      "  u_upper: 5\n"
      "  terminal_state_constraint: true\n"
      "replay: {lqr: {Q: 1, R: 0.1}}\n";
  const nmpc::Scenario s = nmpc::LoadScenarioFromString(text, "dummies.yaml");
  const fs::path out = nmpc_test::FreshDir("nmpc_sim_dummies_", "trajopt");
  const nmpc::RunReport r = nmpc::RunTrajopt(s, {out.string(), false, {}});
  INFO(r.message << " " << r.brief);
  REQUIRE(r.ok);
  CHECK(r.status == nmpc::RunStatus::kOk);
  const std::string plan = nmpc_test::ReadText(out / "plan.csv");
  CHECK(plan.substr(0, plan.find('\n')).find("p,v,f") != std::string::npos);
  fs::remove_all(out);
}
