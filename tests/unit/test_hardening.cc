// Hostile input: sizes refused before they are allocated, inputs that would
// block or never end, silent acceptance (duplicates, second documents, bad
// bytes, empty --set values), messages that stay short and located, and no
// debris from a killed run. The file-based cases are in tests/data/bad (each
// names its expected message, checked by test_scenario.cc); these are the
// cases that need a generated input, a FIFO, a process or an override.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>

#include <catch2/catch.hpp>

#include "nmpc_sim/common/regular_file.h"
#include "nmpc_sim/io/atomic_output.h"
#include "nmpc_sim/references/table_reference.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/scenario/scenario_validate.h"
#include "test_support.h"

using namespace nmpc;
namespace fs = std::filesystem;

namespace {

const std::string kPendulum =
    "name: x\n"
    "plant: {type: pendulum, x0: [1.0, 0.0]}\n"
    "controller: {type: constant, u: 0}\n"
    "simulation: {t_end: 1.0}\n";

// The message of the ScenarioError that loading throws ("" if accepted).
std::string Rejection(const std::string& yaml,
                      const std::vector<ScenarioOverride>& overrides = {}) {
  try {
    LoadScenarioFromString(yaml, "mem.yaml", overrides);
  } catch (const ScenarioError& e) {
    REQUIRE(!e.issues().empty());
    return e.what();
  }
  return "";
}

fs::path FreshDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("nmpc_sim_harden_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// A process id that existed and no longer does.
pid_t DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

}  // namespace

TEST_CASE("hardening: a 200,000-row weight matrix is refused before it is allocated", "[harden]") {
  std::string rows = "[";
  for (int i = 0; i < 200000; ++i) rows += i ? ",[0]" : "[0]";
  rows += "]";
  const std::string yaml =
      "name: x\nplant: {type: pendulum, x0: [1.0, 0.0]}\n"
      "controller:\n  type: lqr\n  R: 1\n  Q: " +
      rows + "\nsimulation: {t_end: 1.0}\n";
  std::string message;
  REQUIRE_NOTHROW(message = Rejection(yaml));  // never std::bad_alloc
  CHECK_THAT(message,
             Catch::Contains("mem.yaml:6:6: controller.Q: expected a list of at most 1000 items, "
                             "found 200000"));
}

TEST_CASE("hardening: a list longer than the limit is refused with its size", "[harden]") {
  std::string list = "[";
  for (long i = 0; i <= ScenarioLimits::kMaxListLength; ++i) list += i ? ",0" : "0";
  list += "]";
  const std::string yaml = "name: x\nplant: {type: pendulum, x0: " + list +
                           "}\ncontroller: {type: constant, u: 0}\nsimulation: {t_end: 1.0}\n";
  CHECK_THAT(Rejection(yaml),
             Catch::Contains("plant.x0: expected a list of at most 100000 items, found 100001"));
}

TEST_CASE("hardening: a scenario larger than 1 MiB is refused unread", "[harden]") {
  const std::string yaml = kPendulum + "# " + std::string(ScenarioLimits::kMaxFileBytes, 'x');
  CHECK_THAT(Rejection(yaml),
             Catch::Contains("mem.yaml: (file): the scenario has " + std::to_string(yaml.size()) +
                             " bytes, more than the limit of 1 MiB"));
}

TEST_CASE("hardening: a megabyte-long key is named in a short message, without a suggestion",
          "[harden]") {
  // YAML limits plain keys to 1024 characters; an explicit key ("? key")
  // has no limit. The did-you-mean search is |key| x |candidate| per
  // candidate (some 300 Ipopt option names): bounded by never searching for
  // a word longer than any real key.
  const std::string key((1 << 20) - 1000, 'k');  // under the file limit
  const std::string head = "name: x\nplant: {type: pendulum, x0: [1.0, 0.0]}\n";
  for (const std::string& yaml :
       {head + "controller: {type: constant, u: 0}\nsimulation:\n  t_end: 1.0\n  ? " + key +
            "\n  : 1\n",
        head +
            "controller:\n  type: nmpc\n  method: direct_shooting\n  Q: 1\n  R: 1\n"
            "  ipopt:\n    options:\n      ? " +
            key + "\n      : 1\nsimulation: {t_end: 1.0}\n",
        "name: x\nplant: {type: " + key +
            ", x0: [1.0, 0.0]}\n"
            "controller: {type: constant, u: 0}\nsimulation: {t_end: 1.0}\n"}) {
    const std::string message = Rejection(yaml);
    INFO(message.substr(0, 300));
    CHECK(message.size() < 1000);
    CHECK_THAT(message, Catch::Contains(std::string(64, 'k') + "... (" +
                                        std::to_string(key.size()) + " bytes)"));
    CHECK_THAT(message, !Catch::Contains("did you mean"));
  }
}

TEST_CASE("hardening: at most 100 errors are listed, then how many more", "[harden]") {
  std::string yaml = kPendulum + "output:\n";
  for (int i = 0; i < 250; ++i) yaml += "  unknown" + std::to_string(i) + ": 1\n";
  try {
    LoadScenarioFromString(yaml, "mem.yaml");
    FAIL("accepted");
  } catch (const ScenarioError& e) {
    REQUIRE(e.issues().size() == ScenarioLimits::kMaxIssues + 1);
    CHECK(e.issues().back().ToString() == "mem.yaml: (more): 150 more errors not shown");
  }
}

TEST_CASE("hardening: an empty or unprintable --set value is refused, naming the argument",
          "[harden]") {
  // The command line refuses an empty value when it parses the argument;
  // an override built in code is checked as it is applied.
  CHECK_THROWS_WITH(ParseOverride("simulation.t_end="), Catch::Contains("empty value"));
  CHECK_THAT(Rejection(kPendulum, {ScenarioOverride{"simulation.t_end", ""}}),
             Catch::Contains("mem.yaml: simulation.t_end: expected a value after '=' (to restore "
                             "the default, remove the --set) (from --set simulation.t_end=)"));
  CHECK_THAT(Rejection(kPendulum, {ScenarioOverride{"name", "  "}}),
             Catch::Contains("name: expected a value after '='"));
  CHECK_THAT(Rejection(kPendulum, {ParseOverride("name=a\nb")}),
             Catch::Contains("name: expected printable text, found the control character \\x0a"));
  CHECK_THAT(Rejection(kPendulum, {ParseOverride("name=\xff")}),
             Catch::Contains("name: expected UTF-8 text"));
  // A quoted empty string is a value: the reader then says what it needs.
  CHECK_THAT(Rejection(kPendulum, {ParseOverride("name=''")}),
             Catch::Contains("name: expected a non-empty string, found '' (from --set name='')"));
}

TEST_CASE("hardening: duplicate keys are found in overridden files too, and good text passes",
          "[harden]") {
  const std::string dup = kPendulum + "output: {dt: 0.1, dt: 0.2}\n";
  CHECK_THAT(Rejection(dup, {ParseOverride("simulation.t_end=2")}),
             Catch::Contains("mem.yaml:5:19: output.dt: duplicate key 'dt' (first written at "
                             "line 5, column 10)"));
  // Multi-byte UTF-8, tabs and a multi-line description are text, not errors.
  const std::string good =
      "name: \"Gr\xc3\xb6\xc3\x9f"
      "e \xe2\x9c\x93 \xf0\x9f\x98\x80\"\n"
      "description: \"line one\\nline two\\tcolumn\"\n" +
      kPendulum.substr(kPendulum.find('\n') + 1);
  CHECK(Rejection(good).empty());
  const Scenario s = LoadScenarioFromString(good, "mem.yaml");
  CHECK(Rejection(WriteScenarioYaml(s)).empty());  // and its resolved form reads back
}

TEST_CASE("hardening: a FIFO, a device or a directory is never read as a table or scenario",
          "[harden]") {
  const fs::path dir = FreshDir("fifo");
  const fs::path fifo = dir / "table.csv";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // Opening a FIFO for reading blocks until a writer comes: the check must
  // come before the open.
  CHECK_THROWS_WITH(
      ReadCsvTable(fifo.string()),
      Catch::Contains("table.csv: expected a regular file, found a FIFO (named pipe)"));
  CHECK_THROWS_WITH(
      ReadCsvTable("/dev/zero"),
      Catch::Contains("/dev/zero: expected a regular file, found a character device"));
  CHECK_THROWS_WITH(ReadCsvTable(dir.string()),
                    Catch::Contains("expected a regular file, found a directory"));
  try {
    LoadScenario(fifo.string());
    FAIL("accepted");
  } catch (const ScenarioError& e) {
    CHECK_THAT(e.what(), Catch::Contains("(file): expected a regular file (the scenario), found a "
                                         "FIFO (named pipe)"));
  }
  try {
    LoadScenario(dir.string());
    FAIL("accepted");
  } catch (const ScenarioError& e) {
    CHECK_THAT(e.what(), Catch::Contains("found a directory"));
  }
  fs::remove_all(dir);
}

TEST_CASE("hardening: ReadRegularFile reads at most its limit", "[harden]") {
  const fs::path dir = FreshDir("limit");
  WriteText(dir / "f", std::string(100, 'a'));
  CHECK(ReadRegularFile((dir / "f").string(), 100) == std::string(100, 'a'));
  CHECK_THROWS_WITH(ReadRegularFile((dir / "f").string(), 99),
                    Catch::Contains("the file has 100 bytes, more than the limit of 99 bytes"));
  CHECK_THROWS_WITH(ReadRegularFile((dir / "missing").string(), 99),
                    Catch::Contains("missing: cannot open file"));
  fs::remove_all(dir);
}

TEST_CASE("hardening: a table with a repeated, unnamed or missing column is refused", "[harden]") {
  const fs::path dir = FreshDir("table");
  WriteText(dir / "dup.csv", "t,theta,omega,theta\n0,1,2,3\n");
  CHECK_THROWS_WITH(ReadCsvTable((dir / "dup.csv").string()),
                    Catch::Contains("dup.csv:1: column 'theta' appears twice (columns 2 and 4)"));
  WriteText(dir / "trailing.csv", "t,theta,\n0,1,\n");
  CHECK_THROWS_WITH(ReadCsvTable((dir / "trailing.csv").string()),
                    Catch::Contains("trailing.csv:1: column 3 has no name"));
  // A reference table with one of the two state columns: refused by the
  // validator (and never read as an uninitialised column).
  WriteText(dir / "half.csv", "t,theta\n0,1\n10,1\n");
  const std::string yaml =
      "name: x\nplant: {type: pendulum, x0: [1.0, 0.0]}\n"
      "reference: {type: table, file: " +
      (dir / "half.csv").string() +
      "}\ncontroller: {type: constant, u: 0}\nsimulation: {t_end: 1.0}\n";
  CHECK_THAT(Rejection(yaml), Catch::Contains("expected all 2 state columns or none, found 1"));
  fs::remove_all(dir);
}

TEST_CASE("hardening: an output path with a newline or control character is refused unwritten",
          "[harden][output]") {
  const fs::path dir = FreshDir("ctrl");
  for (const std::string name : {"out\nx", "out\tx", "out\x1b[31m"}) {
    const std::string target = (dir / name).string();
    CHECK_THROWS_WITH(AtomicOutputDirectory(target, false),
                      Catch::Contains("holds a control character"));
  }
  CHECK(fs::is_empty(dir));
  fs::remove_all(dir);
}

std::string Host() {
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  return name;
}

TEST_CASE("hardening: staging folders of killed runs are removed by the next run",
          "[harden][output]") {
  const fs::path dir = FreshDir("stale");
  const pid_t dead = DeadPid();
  const std::string host = Host();
  const fs::path stale = dir / (".res.staging-" + host + "-" + std::to_string(dead));
  const fs::path alive = dir / (".res.staging-" + host + "-" + std::to_string(::getppid()));
  const fs::path other_host = dir / (".res.staging-elsewhere.example-" + std::to_string(dead));
  const fs::path other = dir / (".other.staging-" + host + "-" + std::to_string(dead));
  const fs::path not_pid = dir / (".res.staging-" + host + "-notes");
  for (const auto& p : {stale, alive, other_host, other, not_pid}) {
    fs::create_directory(p);
    WriteText(p / "trajectory.csv", "t\n");
  }
  {
    AtomicOutputDirectory out((dir / "res").string(), false);
    out.WriteFile("summary.json", "{}");
    out.Commit();
  }
  CHECK(!fs::exists(stale));
  CHECK(fs::exists(alive));       // its process still runs
  CHECK(fs::exists(other_host));  // a process id of another host means nothing here
  CHECK(fs::exists(other));       // another target's
  CHECK(fs::exists(not_pid));     // not a staging name
  CHECK(fs::exists(dir / "res" / "summary.json"));
  fs::remove_all(dir);
}

TEST_CASE(
    "hardening: previous results moved aside by a killed --force run are moved back, never "
    "deleted",
    "[harden][output]") {
  const fs::path dir = FreshDir("old");
  const pid_t dead = DeadPid();
  const std::string stem = ".res.staging-" + Host() + "-" + std::to_string(dead);
  // Killed between its two renames: the target is gone, the previous
  // results are in <staging>.old, the new ones in <staging>.
  fs::create_directory(dir / (stem + ".old"));
  WriteText(dir / (stem + ".old") / "summary.json",
            "{\"nmpc_sim_version\": \"0\", \"status\": \"ok\", \"previous\": true}");
  fs::create_directory(dir / stem);
  WriteText(dir / stem / "summary.json", "{}");
  // The next run without --force: the previous results are back in place,
  // so it is refused (the folder is not empty) and changes nothing more.
  CHECK_THROWS_WITH(AtomicOutputDirectory((dir / "res").string(), false),
                    Catch::Contains("exists and is not empty"));
  std::ifstream in(dir / "res" / "summary.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text == "{\"nmpc_sim_version\": \"0\", \"status\": \"ok\", \"previous\": true}");
  CHECK(!fs::exists(dir / (stem + ".old")));
  CHECK(!fs::exists(dir / stem));
  // Killed after both renames: the target holds the new results; the .old
  // folder is then debris.
  fs::create_directory(dir / (stem + ".old"));
  WriteText(dir / (stem + ".old") / "summary.json", "{}");
  { AtomicOutputDirectory out((dir / "other").string(), false); }
  CHECK(fs::exists(dir / (stem + ".old")));  // another target's run: untouched
  {
    AtomicOutputDirectory out((dir / "res").string(), true);
    out.WriteFile("summary.json", "{\"new\": true}");
    out.Commit();
  }
  CHECK(!fs::exists(dir / (stem + ".old")));
  fs::remove_all(dir);
}

namespace {

// Runs the nmpc-sim binary (bounded by `timeout`); the exit code and output.
std::pair<int, std::string> RunCli(const std::string& args) {
  nmpc_test::CliOutcome o = nmpc_test::RunBinaryCaptured(args, "timeout 300 ");
  return {o.exit_code, std::move(o.output)};
}

}  // namespace

TEST_CASE(
    "hardening: dynamics that overflow end the run with its failed solve recorded, not in "
    "the linear solver",
    "[harden][nmpc]") {
  // L = 1e-300 m is inside the parameter range but g / L overflows: every
  // evaluation is Inf. Before the callbacks checked their outputs, MUMPS
  // looped on it forever.
  const fs::path dir = FreshDir("overflow");
  const std::string scenario =
      std::string(NMPC_SIM_SOURCE_DIR) + "/scenarios/pendulum_nmpc_dt.yaml";
  const auto [code, output] =
      RunCli("run " + scenario + " --set plant.params.L=1e-300 -q -o " + (dir / "out").string());
  INFO(output);
  CHECK(code == 1);  // failed (not 0, not a signal, not the timeout's 124)
  std::ifstream in(dir / "out" / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string summary = ss.str();
  CHECK_THAT(summary, Catch::Contains("\"status\": \"failed\""));
  CHECK_THAT(summary, Catch::Contains("\"failures\": 1"));
  CHECK_THAT(summary, Catch::Contains("non-finite"));
  fs::remove_all(dir);
}

TEST_CASE("hardening: sweep -j 0 or -1 is refused, nothing written", "[harden]") {
  const fs::path dir = FreshDir("jobs");
  WriteText(dir / "s.yaml", kPendulum);
  for (const std::string j : {"0", "-1"}) {
    const auto [code, output] =
        RunCli("sweep " + (dir / "s.yaml").string() + " --grid simulation.t_end=0.1,0.2 -q -j " +
               j + " -o " + (dir / "sweep").string());
    INFO(output);
    CHECK(code == 2);
    CHECK_THAT(output,
               Catch::Contains("-j " + j + ": the number of points run at once must be 1 or more"));
    CHECK(!fs::exists(dir / "sweep"));
  }
  fs::remove_all(dir);
}
