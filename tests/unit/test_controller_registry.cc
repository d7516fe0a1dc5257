// A controller registered from this file alone (one spec, one registration
// call) is read, written, documented, validated, built and run like the
// built-in ones: the registry is the only place that knows which
// controllers exist (scenario/controller_registry.h).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "nmpc_sim/controllers/controller.h"
#include "nmpc_sim/models/plant.h"
#include "nmpc_sim/references/table_reference.h"
#include "nmpc_sim/runner/controllers/built_in_controllers.h"
#include "nmpc_sim/runner/run_scenario.h"
#include "nmpc_sim/scenario/controller_registry.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

// ---- the dummy controller: u(t) = u, computed every dt seconds ----------

struct ZeroOrderDummySpec {
  nmpc::VectorSpec u;  ///< required
  double dt = 0.25;    ///< s
};

class ZeroOrderDummy final : public nmpc::Controller {
 public:
  ZeroOrderDummy(Eigen::VectorXd u, double dt) : u_(std::move(u)), dt_(dt) {}
  const std::string& type_name() const override {
    static const std::string name = "zero_order_dummy";
    return name;
  }
  int num_controls() const override { return static_cast<int>(u_.size()); }
  double sample_period() const override { return dt_; }
  void Compute(double, const Eigen::VectorXd&, Eigen::VectorXd* u) override { *u = u_; }

 private:
  Eigen::VectorXd u_;
  double dt_;
};

nmpc::ControllerType<ZeroOrderDummySpec> DummyType() {
  nmpc::ControllerType<ZeroOrderDummySpec> t;
  t.name = "zero_order_dummy";
  t.description = "a constant control, sampled";
  t.sample_period = [](const ZeroOrderDummySpec& s) { return std::optional<double>(s.dt); };
  t.serialize = [](nmpc::SpecArchive* a, ZeroOrderDummySpec* s) {
    a->Field("u", &s->u, "the dummy's control: scalar, vector or {control: value}", true);
    a->Field("dt", &s->dt, "the dummy's sample period [s]");
  };
  t.resolve_names = [](ZeroOrderDummySpec* s, nmpc::NamedVectors* v) {
    v->Controls("controller.u", &s->u, std::nullopt);
  };
  t.validate = [](const ZeroOrderDummySpec& s, nmpc::ControllerChecks* c) {
    c->Positive("controller.dt", s.dt);
    c->FiniteVector("controller.u", s.u, c->nu(), "control");
  };
  t.make = [](const ZeroOrderDummySpec& s, const nmpc::ControllerBuildContext& ctx) {
    return std::unique_ptr<nmpc::Controller>(
        std::make_unique<ZeroOrderDummy>(s.u.Resolve(ctx.model.num_controls(), 0.0), s.dt));
  };
  return t;
}

// Registered for one test case: the registry is process-wide, and the
// other tests (docs/scenarios.md, the bad corpus's choice lists) expect the
// built-in controllers only.
struct ScopedDummy {
  ScopedDummy() { nmpc::RegisterController(DummyType()); }
  ~ScopedDummy() { nmpc::UnregisterController("zero_order_dummy"); }
};

const char* kScenario = R"(name: dummy
plant: {type: pendulum, x0: [0.5, 0]}
controller:
  type: zero_order_dummy
  u: {tau: 0.3}
  delay: 1
simulation: {t_end: 1}
)";

}  // namespace

TEST_CASE("a controller registered by one call is read, documented, validated and run",
          "[scenario][registry]") {
  const ScopedDummy dummy;
  const auto names = nmpc::ControllerTypeNames();
  REQUIRE(std::find(names.begin(), names.end(), "zero_order_dummy") != names.end());

  // Read: its own keys (u by name), and the shared keys of a sampled type.
  const nmpc::Scenario s = nmpc::LoadScenarioFromString(kScenario, "dummy.yaml");
  REQUIRE(s.controller);
  const auto& spec = s.controller->As<ZeroOrderDummySpec>();
  CHECK(spec.u.values.size() == 1);
  CHECK(spec.u.values(0) == 0.3);
  CHECK(spec.dt == 0.25);
  CHECK(s.controller->delay == 1);

  // Written back (the resolved scenario) and read again: the same keys.
  const std::string yaml = nmpc::WriteScenarioYaml(s);
  CHECK(yaml.find("zero_order_dummy") != std::string::npos);
  const nmpc::Scenario again = nmpc::LoadScenarioFromString(yaml, "again.yaml");
  CHECK(again.controller->As<ZeroOrderDummySpec>().u.values(0) == 0.3);
  CHECK(again.controller->As<ZeroOrderDummySpec>().dt == 0.25);

  // Validated by its own checks, located; no model key (it has none).
  CHECK_THROWS_WITH(nmpc::LoadScenarioFromString(kScenario, "dummy.yaml",
                                                 {nmpc::ParseOverride("controller.dt=-1")}),
                    Catch::Contains("controller.dt: expected a number > 0, found -1"));
  CHECK_THROWS_WITH(nmpc::LoadScenarioFromString(kScenario, "dummy.yaml",
                                                 {nmpc::ParseOverride("controller.model={}")}),
                    Catch::Contains("controller.model: unknown key 'model'"));
  CHECK_THROWS_WITH(nmpc::LoadScenarioFromString(kScenario, "dummy.yaml",
                                                 {nmpc::ParseOverride("controller.u={omega: 1}")}),
                    Catch::Contains("'omega' is a state, not a control"));

  // Documented: `nmpc-sim keys` and docs/scenarios.md come from the same walk.
  bool u_doc = false, dt_doc = false, delay_doc = false, type_doc = false;
  for (const auto& k : nmpc::DescribeScenarioKeys()) {
    u_doc |= k.path == "controller.u (when controller.type = zero_order_dummy)" && k.required;
    dt_doc |= k.path == "controller.dt (when controller.type = zero_order_dummy)" &&
              k.default_value == "0.25";
    delay_doc |= k.path == "controller.delay (when controller.type = zero_order_dummy)";
    type_doc |= k.path == "controller.type" && k.type.find("zero_order_dummy") != std::string::npos;
  }
  CHECK(u_doc);
  CHECK(dt_doc);
  CHECK(delay_doc);
  CHECK(type_doc);
  CHECK(nmpc::ScenarioKeysMarkdown().find("zero_order_dummy") != std::string::npos);

  // Built and run by the library's run path: u held, sampled every dt.
  const fs::path dir = nmpc_test::FreshDir("nmpc_sim_registry_", "dummy");
  const nmpc::RunReport report = nmpc::RunScenario(s, {dir.string(), false, {}});
  REQUIRE(report.ok);
  const nmpc::CsvTable table = nmpc::ReadCsvTable((dir / "trajectory.csv").string());
  const auto tau = std::find(table.header.begin(), table.header.end(), "tau");
  REQUIRE(tau != table.header.end());
  const auto col = static_cast<Eigen::Index>(tau - table.header.begin());
  REQUIRE(table.rows.rows() > 1);
  for (Eigen::Index i = 0; i < table.rows.rows(); ++i) CHECK(table.rows(i, col) == 0.3);
  std::ifstream summary(dir / "summary.json");
  std::stringstream text;
  text << summary.rdbuf();
  CHECK(text.str().find("\"type\": \"zero_order_dummy\"") != std::string::npos);
}

TEST_CASE("an unregistered controller type is an unknown choice", "[scenario][registry]") {
  CHECK_THROWS_WITH(nmpc::LoadScenarioFromString(kScenario, "dummy.yaml"),
                    Catch::Contains("controller.type: expected one of constant | open_loop | nmpc "
                                    "| lqr | finite_horizon_lqr, found 'zero_order_dummy'"));
  CHECK_THROWS_AS(nmpc::UnregisterController("nmpc"), std::invalid_argument);
  const ScopedDummy dummy;
  CHECK_THROWS_AS(nmpc::RegisterController(DummyType()), std::invalid_argument);  // taken
}

TEST_CASE("the built-in controllers are set once, from the runner", "[scenario][registry]") {
  // The tests' main registered them (runner/controllers/built_in_controllers.h).
  const std::vector<std::string> names = nmpc::ControllerTypeNames();
  nmpc::RegisterBuiltInControllers();  // a second call does nothing
  CHECK(nmpc::ControllerTypeNames() == names);
  CHECK_THROWS_AS(nmpc::SetBuiltInControllers({}), std::logic_error);
  const ScopedDummy dummy;  // listed after the built-in ones
  CHECK(nmpc::ControllerTypeNames().back() == "zero_order_dummy");
}
