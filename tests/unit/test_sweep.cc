// Sweeps: the --grid syntax, element paths of overrides, the --force rule
// for sweep directories, --emit-jobs from any directory, --collect of
// missing points, and the sweep's status per point and exit code.
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <pwd.h>
#include <signal.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "nmpc_sim/io/atomic_output.h"
#include "nmpc_sim/runner/sweep.h"
#include "nmpc_sim/scenario/scenario_io.h"

namespace fs = std::filesystem;
using Values = std::vector<std::string>;

namespace {
const fs::path kSource = NMPC_SIM_SOURCE_DIR;
const std::string kAcrobot = (kSource / "scenarios/acrobot_free_swing.yaml").string();

fs::path FreshDir(const std::string& name) {
  // Per process: test cases may run at once (ctest -j, other checkouts).
  fs::path p =
      fs::temp_directory_path() / ("nmpc_sim_sweep_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return fs::canonical(p);
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// Every entry under `dir` (relative path -> contents, "<dir>" for folders).
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out[fs::relative(e.path(), dir).string()] = e.is_directory() ? "<dir>" : ReadText(e.path());
  return out;
}

std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

struct Outcome {
  int exit_code = -1;
  std::string output;
};

// Runs nmpc-sim with `args` in `cwd` (HOME set to `home` if given).
Outcome Sim(const std::string& args, const fs::path& cwd, const std::string& home = "") {
  const fs::path log =
      fs::temp_directory_path() / ("nmpc_sim_sweep_output_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = "cd '" + cwd.string() + "' && " +
                          (home.empty() ? "" : "HOME='" + home + "' ") + NMPC_SIM_BINARY + " " +
                          args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadText(log)};
}

// The rows of a CSV (naive split; the sweeps here have no quoted fields).
std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::string cell;
    std::stringstream ss(s);
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!s.empty() && s.back() == ',') cells.push_back("");
    return cells;
  };
  const auto header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

const std::string kOurSweepJson =
    "{\"nmpc_sim_version\": \"0\", \"scenario\": \"x.yaml\", \"grids\": [], \"points\": []}\n";
}  // namespace

// ------------------------------------------------------------------ grid syntax

TEST_CASE("sweep grid: comma lists, semicolon lists of vectors, flow lists and @files", "[sweep]") {
  CHECK(nmpc::ParseSweepGrid("controller.N=5,10,20").values == Values{"5", "10", "20"});
  const nmpc::SweepGrid x0 = nmpc::ParseSweepGrid("plant.x0=[1,0];[0.5, 0]");
  CHECK(x0.path == "plant.x0");
  CHECK(x0.values == Values{"[1,0]", "[0.5, 0]"});
  CHECK(nmpc::ParseSweepGrid("controller.N=[5, 10, 20]").values == Values{"5", "10", "20"});
  CHECK(nmpc::ParseSweepGrid("plant.x0=[[1, 0], [0.5, 0]]").values == Values{"[1, 0]", "[0.5, 0]"});
  CHECK(nmpc::ParseSweepGrid("controller.method=direct_transcription;hermite_simpson").values ==
        Values{"direct_transcription", "hermite_simpson"});
  const fs::path dir = FreshDir("grid_file");
  WriteText(dir / "values.yaml", "- [1, 0]\n- {a: 1}\n- 'yes'\n- 0.5\n");
  CHECK(nmpc::ParseSweepGrid("controller.Q=@" + (dir / "values.yaml").string()).values ==
        Values{"[1, 0]", "{a: 1}", "'yes'", "0.5"});
  // An element path keeps its index.
  CHECK(nmpc::ParseSweepGrid("plant.x0[0]=0.1,0.2").path == "plant.x0[0]");
}

TEST_CASE("sweep grid: ranges are start:step:stop, inclusive, in exact decimals", "[sweep]") {
  CHECK(nmpc::ParseSweepGrid("controller.N=5:5:40").values ==
        Values{"5", "10", "15", "20", "25", "30", "35", "40"});
  CHECK(nmpc::ParseSweepGrid("a.b=0.1:0.1:0.5").values ==
        Values{"0.1", "0.2", "0.3", "0.4", "0.5"});
  CHECK(nmpc::ParseSweepGrid("a.b=0.5:0.25:1").values == Values{"0.5", "0.75", "1.0"});
  CHECK(nmpc::ParseSweepGrid("a.b=1:-0.5:0").values == Values{"1.0", "0.5", "0.0"});
  CHECK(nmpc::ParseSweepGrid("a.b=-0.3:0.1:0").values == Values{"-0.3", "-0.2", "-0.1", "0.0"});
  CHECK(nmpc::ParseSweepGrid("a.b=1e-3:1e-3:3e-3").values == Values{"0.001", "0.002", "0.003"});
  CHECK(nmpc::ParseSweepGrid("a.b=5:5:42").values.back() ==
        "40");  // stop included only when reached
  CHECK(nmpc::ParseSweepGrid("a.b=3:1:3").values == Values{"3"});
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("a.b=1:0:5"), Catch::Contains("must not be 0"));
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("a.b=1:-1:5"), Catch::Contains("points away"));
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("a.b=0:1:10000"), Catch::Contains("10001 values"));
  CHECK(nmpc::ParseSweepGrid("a.b=1:1:10000").values.size() == 10000);
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("a.b=0:x:1"), Catch::Contains("three numbers"));
  CHECK_THROWS_WITH(
      nmpc::ParseSweepGrid("a.b=1e100:1:2e100"),
      Catch::StartsWith("--grid a.b=1e100:1:2e100: ") && Catch::Contains("too many digits"));
  CHECK_THROWS_WITH(
      nmpc::ParseSweepGrid("a.b=0:1e-30:1"),
      Catch::StartsWith("--grid a.b=0:1e-30:1: ") && Catch::Contains("too many digits"));
}

TEST_CASE("sweep grid: malformed values are errors naming the argument", "[sweep]") {
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("plant.x0=[1,0],[0.5,0]"),
                    Catch::Contains("separated by ';'"));
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("plant.x0=[1,0] ,[0.5,0]"),
                    Catch::Contains("separated by ';'"));
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("plant.x0=['a]',0],[0.5,0]"),
                    Catch::Contains("separated by ';'"));
  CHECK(nmpc::ParseSweepGrid("plant.x0=['a]', 'b'] ").values == Values{"'a]'", "'b'"});
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("controller.N=5,,10"), Catch::Contains("empty value"));
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("controller.N=5;"), Catch::Contains("empty value"));
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("controller.N=[]"), Catch::Contains("empty list"));
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("controller.N=[5, 10"),
                    Catch::Contains("controller.N=[5, 10"));
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("controller.N=@/nonexistent/v.yaml"),
                    Catch::Contains("not a readable file"));
  const fs::path dir = FreshDir("grid_file_bad");
  WriteText(dir / "map.yaml", "a: 1\n");
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("controller.N=@" + (dir / "map.yaml").string()),
                    Catch::Contains("must hold a YAML list"));
  WriteText(dir / "syntax.yaml", "- 1\n- [2\n");
  CHECK_THROWS_WITH(nmpc::ParseSweepGrid("controller.N=@" + (dir / "syntax.yaml").string()),
                    Catch::Contains("syntax.yaml:"));
  CHECK_THROWS_AS(nmpc::ParseSweepGrid("controller..N=5"), std::invalid_argument);
}

TEST_CASE("sweep grid: an empty --set value is an error", "[sweep]") {
  CHECK_THROWS_WITH(nmpc::ParseOverride("controller.N="), Catch::Contains("empty value"));
  CHECK_THROWS_WITH(nmpc::ParseOverride("controller.N=  "), Catch::Contains("empty value"));
  CHECK(nmpc::ParseOverride("name=''").value == "''");
}

TEST_CASE("sweep: the same key in two grids, or in a grid and a --set, is an error", "[sweep]") {
  using nmpc::ParseSweepGrid;
  CHECK_THROWS_WITH(
      nmpc::MakeSweepPlan(
          kAcrobot, "unused",
          {ParseSweepGrid("simulation.t_end=1,2"), ParseSweepGrid("simulation.t_end=3")}, {}),
      Catch::Contains("sweep the same key"));
  CHECK_THROWS_WITH(
      nmpc::MakeSweepPlan(
          kAcrobot, "unused",
          {ParseSweepGrid("plant.x0=[[0,0,0,0]]"), ParseSweepGrid("plant.x0[1]=0.1")}, {}),
      Catch::Contains("sweep the same key"));
  CHECK_THROWS_WITH(
      nmpc::MakeSweepPlan(kAcrobot, "unused", {ParseSweepGrid("simulation.t_end=1,2")},
                          {nmpc::ParseOverride("simulation.t_end=3")}),
      Catch::Contains("set the same key"));
  // Different keys that share a prefix are fine.
  CHECK(nmpc::MakeSweepPlan(kAcrobot, "unused", {ParseSweepGrid("plant.x0[0]=0.1,0.2")},
                            {nmpc::ParseOverride("plant.x0[1]=0.3")})
            .points.size() == 2);
}

// --------------------------------------------------------------- element paths

TEST_CASE("overrides: plant.x0[i] sets one element, with located errors", "[sweep]") {
  const nmpc::Scenario s = nmpc::LoadScenario(kAcrobot, {nmpc::ParseOverride("plant.x0[2]=0.5")});
  REQUIRE(s.plant.x0.values.size() == 4);
  CHECK(s.plant.x0.values(2) == 0.5);
  CHECK(s.plant.x0.values(0) == 0.19634954084936207);
  auto message = [](const std::string& set) {
    try {
      nmpc::LoadScenario(kAcrobot, {nmpc::ParseOverride(set)});
    } catch (const nmpc::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string range = message("plant.x0[4]=1");
  CHECK_THAT(range,
             Catch::Contains("index [4] is out of range: 'plant.x0' (line 7:7) has 4 elements"));
  CHECK_THAT(range, Catch::Contains("(from --set plant.x0[4]=1)"));
  CHECK_THAT(message("plant.params[0]=1"),
             Catch::Contains("'plant.params' is not a list (line 6:11)"));
  CHECK_THAT(message("plant.x0[0][1]=1"), Catch::Contains("'plant.x0[0]' is not a list"));
  CHECK_THAT(message("controller.Q[0]=1"),
             Catch::Contains("'controller.Q' is not set in the scenario"));
  CHECK_THAT(message("plant.x0[a]=1"), Catch::Contains("malformed key path"));
  CHECK_THAT(message("plant.x0[0=1"), Catch::Contains("malformed key path"));
  CHECK_THAT(message("plant.x0[0]=abc"), Catch::Contains("from --set plant.x0[0]=abc"));
}

// -------------------------------------------------------------- output safety

TEST_CASE("sweep --force: never a folder nmpc-sim did not write, and it is left untouched",
          "[sweep]") {
  const fs::path root = FreshDir("force_foreign");
  const fs::path dir = root / "mine";
  WriteText(dir / "thesis.tex", "\\section{Results}\n");
  WriteText(dir / "data" / "raw.csv", "1,2,3\n");
  WriteText(dir / "summary.json",
            "{\"nmpc_sim_version\": \"0\", \"status\": \"ok\"}\n");  // a run's, not a sweep's
  const auto before = Snapshot(dir);
  const std::string sweep = "sweep " + kAcrobot + " --grid simulation.t_end=0.1 -q -o mine --force";
  Outcome o = Sim(sweep, root);
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("is not a previous sweep directory (no sweep.json)"));
  CHECK(Snapshot(dir) == before);
  // A sweep.json that is not ours is no licence either.
  WriteText(dir / "sweep.json", "{\"my\": \"notes\"}\n");
  const auto before2 = Snapshot(dir);
  o = Sim(sweep, root);
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("sweep.json is not one nmpc-sim wrote"));
  CHECK(Snapshot(dir) == before2);
  CHECK(Entries(root) == std::vector<std::string>{"mine"});  // no staging folder left
  // Without --force an existing folder is refused too.
  o = Sim("sweep " + kAcrobot + " --grid simulation.t_end=0.1 -q -o mine", root);
  CHECK(o.exit_code == 2);
  CHECK(Snapshot(dir) == before2);
}

TEST_CASE("sweep --force: never '.', '..', '/', the home directory or one holding the cwd",
          "[sweep]") {
  const fs::path root = FreshDir("force_guard");
  const fs::path work = root / "home" / "work";
  // Each folder holds a sweep.json that looks like ours: only the guard stops --force.
  for (const fs::path& d : {root, root / "home", work}) WriteText(d / "sweep.json", kOurSweepJson);
  WriteText(work / "precious.txt", "keep me\n");
  fs::create_symlink(work, root / "link");
  const auto before = Snapshot(root);
  const std::string home = (root / "home").string();
  const std::string sweep = "sweep " + kAcrobot + " --grid simulation.t_end=0.1 -q --force -o ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {".", "is not allowed"},
      {"..", "is not allowed"},
      {"/", "is not allowed"},
      {"./", "is not allowed"},
      {"../work", "is the working directory"},
      {"'" + work.string() + "'", "is the working directory"},
      {"'" + home + "'", "contains the working directory"},
      {"'" + root.string() + "'", "contains the working directory"},
      {"'" + (root / "link").string() + "'", "is a symbolic link"},
  };
  for (const auto& [target, why] : cases) {
    INFO(target);
    const Outcome o = Sim(sweep + target, work, home);
    INFO(o.output);
    CHECK(o.exit_code == 2);
    CHECK_THAT(o.output, Catch::Contains(why));
    CHECK(Snapshot(root) == before);
  }
  // $HOME refused even from elsewhere (the working directory is not in it).
  const fs::path elsewhere = FreshDir("force_guard_elsewhere");
  for (const std::string& target : {home, home + "/", home + "/../home"}) {
    INFO(target);
    const Outcome o = Sim(sweep + "'" + target + "'", elsewhere, home);
    INFO(o.output);
    CHECK(o.exit_code == 2);
    CHECK_THAT(o.output, Catch::Contains("is the home directory"));
    CHECK(Snapshot(root) == before);
  }
  // A folder holding the home directory, from elsewhere.
  {
    const Outcome o = Sim(sweep + "'" + home + "/..'", elsewhere, home);
    INFO(o.output);
    CHECK(o.exit_code == 2);
    CHECK_THAT(o.output, Catch::Contains("contains the home directory"));
    CHECK(Snapshot(root) == before);
  }
  // Without $HOME, the account's home directory (from the password database).
  if (const passwd* pw = getpwuid(getuid()); pw && pw->pw_dir && fs::is_directory(pw->pw_dir)) {
    const std::string cmd = "cd '" + elsewhere.string() + "' && env -u HOME " + NMPC_SIM_BINARY +
                            " sweep " + kAcrobot + " --grid simulation.t_end=0.1 -q --force -o '" +
                            pw->pw_dir + "' > '" + (elsewhere / "nohome.txt").string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    CHECK(WEXITSTATUS(status) == 2);
    CHECK_THAT(ReadText(elsewhere / "nohome.txt"), Catch::Contains("home directory"));
  }
  // The run's --force follows the same rule (one implementation).
  WriteText(work / "summary.json", "{\"nmpc_sim_version\": \"0\", \"status\": \"ok\"}\n");
  const Outcome run =
      Sim("run " + kAcrobot + " -q --force -o '" + work.string() + "'", elsewhere, work.string());
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.output, Catch::Contains("is the home directory"));
  CHECK(fs::exists(work / "precious.txt"));
}

TEST_CASE("sweep --force replaces a previous sweep directory as a whole", "[sweep][e2e]") {
  const fs::path root = FreshDir("force_replace");
  const std::string sweep =
      "sweep " + kAcrobot +
      " --set simulation.t_end=0.2 --grid 'plant.x0[0]=0.1,0.2' -q -j 2 -o out";
  REQUIRE(Sim(sweep, root).exit_code == 0);
  REQUIRE(fs::exists(root / "out" / "sweep.json"));
  WriteText(root / "out" / "stale.txt", "from before\n");
  Outcome o = Sim(sweep, root);
  CHECK(o.exit_code == 2);  // not without --force
  CHECK_THAT(o.output, Catch::Contains("use --force"));
  CHECK(fs::exists(root / "out" / "stale.txt"));
  o = Sim(sweep + " --force", root);
  INFO(o.output);
  REQUIRE(o.exit_code == 0);
  CHECK(!fs::exists(root / "out" / "stale.txt"));
  CHECK(Entries(root) == std::vector<std::string>{"out"});  // no staging or old folder
  const auto rows = ReadCsv(root / "out" / "sweep.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].at("plant.x0[0]") == "0.1");
  CHECK(rows[1].at("plant.x0[0]") == "0.2");
  for (const auto& r : rows) {
    CHECK(r.at("status") == "ok");
    CHECK(r.at("exit_code") == "0");
  }
  // Each point ran with its element set.
  const std::string resolved = ReadText(root / "out" / "p001_x0_0_-0.2" / "scenario.resolved.yaml");
  CHECK_THAT(resolved, Catch::Contains("0.2"));
  CHECK(Entries(root / "out") == std::vector<std::string>{"logs", "p000_x0_0_-0.1",
                                                          "p001_x0_0_-0.2", "sweep.csv",
                                                          "sweep.json"});
}

// ------------------------------------------------------------------ rejection

TEST_CASE("sweep: a rejected command exits 2 and leaves nothing behind", "[sweep]") {
  const fs::path root = FreshDir("rejected");
  const std::string base = "sweep " + kAcrobot + " -q ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"-o out --grid simulation.t_end=1,-1", "[sweep point p001_t_end--1]"},
      {"-o out --grid simulation.t_end=1,-1", "(from --grid simulation.t_end=1,-1, value -1)"},
      {"-o out --grid simulation.t_end=-1 --grid output.dt=0.1",
       "(from --grid simulation.t_end=-1, value -1)"},
      {"-o out --grid 'simulation..t_end=1'", "--grid simulation..t_end=1: malformed key path"},
      {"-o out --grid 'plant.x0=[1,0],[0.5,0]'",
       "--grid plant.x0=[1,0],[0.5,0]: values that are lists"},
      {"-o out --grid simulation.t_end=1 -j 0", "-j 0"},
      {"-o out --grid simulation.t_end=1 -j -3", "-j -3"},
      {"-o out --grid simulation.t_end=1 --grid simulation.t_end=2", "sweep the same key"},
      {"-o out --grid simulation.t_end=1 --set output.dt=", "empty value"},
      {"-o out --grid 'plant.x0[9]=1'", "plant.x0[9]: index [9] is out of range"},
      {"-o out --grid simulation.t_end=0:0:1", "must not be 0"},
      {"--grid simulation.t_end=1 -o \"$(printf 'a\\nb')\"", "control character"},
  };
  for (const auto& [args, why] : cases) {
    INFO(args);
    const Outcome o = Sim(base + args, root);
    INFO(o.output);
    CHECK(o.exit_code == 2);
    CHECK_THAT(o.output, Catch::Contains(why));
    CHECK(Entries(root).empty());
  }
}

// -------------------------------------------------------- emit-jobs, collect

TEST_CASE("sweep --emit-jobs: commands that work from any directory, then --collect",
          "[sweep][e2e]") {
  const fs::path root = FreshDir("emit");
  fs::copy_file(kAcrobot, root / "acro.yaml");
  const fs::path other = FreshDir("emit_elsewhere");
  Outcome o =
      Sim("sweep acro.yaml --set simulation.t_end=0.2 --grid simulation.t_end=0.1,0.2 -q "
          "-o sw --emit-jobs jobs.txt",
          root);
  REQUIRE(o.exit_code == 2);  // simulation.t_end in a grid and a --set
  CHECK(Entries(root) == std::vector<std::string>{"acro.yaml"});
  o = Sim("sweep acro.yaml --grid simulation.t_end=0.1,0.2 -q -o sw --emit-jobs jobs.txt", root);
  INFO(o.output);
  REQUIRE(o.exit_code == 0);
  CHECK(Entries(root / "sw") == std::vector<std::string>{"logs", "sweep.json"});
  // Nothing run yet: both points missing, the sweep is not ok.
  o = Sim("sweep --collect sw", root);
  CHECK(o.exit_code == 1);
  CHECK_THAT(o.output, Catch::Contains("2 points: 0 ok, 0 degraded, 2 failed (2 missing)"));
  auto rows = ReadCsv(root / "sw" / "sweep.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].at("status") == "missing");
  CHECK(rows[0].at("exit_code").empty());
  // Run the jobs from another directory, with sh (as parallel or a Slurm array would).
  const std::string jobs = ReadText(root / "jobs.txt");
  CHECK(jobs.find(root.string() + "/acro.yaml") != std::string::npos);
  CHECK(jobs.find(root.string() + "/sw/p000_t_end-0.1") != std::string::npos);
  const int status = std::system(
      ("cd '" + other.string() + "' && sh '" + (root / "jobs.txt").string() + "' > /dev/null 2>&1")
          .c_str());
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(Entries(other).empty());
  o = Sim("sweep --collect '" + (root / "sw").string() + "'", other);
  INFO(o.output);
  CHECK(o.exit_code == 0);
  CHECK_THAT(o.output, Catch::Contains("2 points: 2 ok, 0 degraded, 0 failed"));
  rows = ReadCsv(root / "sw" / "sweep.csv");
  REQUIRE(rows.size() == 2);
  for (const auto& r : rows) {
    CHECK(r.at("status") == "ok");
    CHECK(r.at("exit_code") == "0");
  }
  // A point that ran and wrote nothing: missing, with its exit code.
  fs::remove_all(root / "sw" / "p001_t_end-0.2");
  WriteText(root / "sw" / "logs" / "p001_t_end-0.2.exit_code", "134\n");
  CHECK(Sim("sweep --collect sw -q", root).exit_code == 1);
  rows = ReadCsv(root / "sw" / "sweep.csv");
  CHECK(rows[1].at("status") == "missing");
  CHECK(rows[1].at("exit_code") == "134");
}

TEST_CASE("sweep --emit-jobs never overwrites a file nmpc-sim did not write", "[sweep]") {
  const fs::path root = FreshDir("emit_overwrite");
  WriteText(root / "notes.txt", "my notes\n");
  const std::string emit =
      "sweep " + kAcrobot + " --grid simulation.t_end=0.1 -q --emit-jobs notes.txt -o sw";
  Outcome o = Sim(emit, root);
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("exists"));
  o = Sim(emit + " --force", root);
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("not a jobs file nmpc-sim wrote"));
  CHECK(ReadText(root / "notes.txt") == "my notes\n");
  CHECK(Entries(root) == std::vector<std::string>{"notes.txt"});
  // Its own jobs file (and sweep directory) it replaces with --force; inside the sweep directory
  // too.
  const std::string own =
      "sweep " + kAcrobot + " --grid simulation.t_end=0.1 -q --emit-jobs sw/jobs.txt -o sw";
  REQUIRE(Sim(own, root).exit_code == 0);
  CHECK(Sim(own, root).exit_code == 2);
  REQUIRE(Sim(own + " --force", root).exit_code == 0);
  CHECK(Entries(root / "sw") == std::vector<std::string>{"jobs.txt", "logs", "sweep.json"});
  CHECK(Entries(root) == std::vector<std::string>{"notes.txt", "sw"});
}

TEST_CASE("sweep --collect: a directory that is not a sweep is exit 2, clearly", "[sweep]") {
  const fs::path root = FreshDir("collect_not");
  WriteText(root / "d" / "x.txt", "x\n");
  Outcome o = Sim("sweep --collect d", root);
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("'d' is not a sweep directory (no sweep.json)"));
  o = Sim("sweep --collect nowhere", root);
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("'nowhere' is not a sweep directory"));
  o = Sim("sweep --collect d -o elsewhere", root);
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("--collect DIR takes no scenario, --grid, --set, -o"));
  WriteText(root / "d" / "sweep.json", "[1, 2]\n");
  o = Sim("sweep --collect d", root);
  CHECK(o.exit_code == 2);
  CHECK_THAT(o.output, Catch::Contains("not a JSON object"));
  CHECK(!fs::exists(root / "d" / "sweep.csv"));
}

TEST_CASE("sweep status: ok, degraded and failed per point decide the exit code", "[sweep]") {
  const fs::path dir = FreshDir("status");
  auto point = [&](const std::string& label, const std::string& status, const std::string& code) {
    if (!status.empty())
      WriteText(dir / label / "summary.json", "{\"status\": \"" + status + "\", \"samples\": 3}\n");
    if (!code.empty()) WriteText(dir / "logs" / (label + ".exit_code"), code + "\n");
  };
  auto plan = [&](const std::vector<std::string>& labels) {
    std::string points;
    for (const auto& l : labels)
      points += std::string(points.empty() ? "" : ",") + "{\"label\": \"" + l +
                "\", \"values\": [\"" + l + "\"]}";
    WriteText(dir / "sweep.json",
              "{\"scenario\": \"s.yaml\", \"grids\": [{\"path\": \"k\"}], \"points\": [" + points +
                  "]}\n");
  };
  point("a", "ok", "0");
  point("b", "degraded", "3");
  point("c", "ok", "3");  // the worse of the two counts
  point("d", "", "1");    // ran, wrote nothing
  plan({"a", "b", "c", "d"});
  nmpc::SweepTally t = nmpc::CollectSweep(dir.string());
  CHECK(t.points == 4);
  CHECK(t.ok == 1);
  CHECK(t.degraded == 2);
  CHECK(t.failed == 1);
  CHECK(t.missing == 1);
  CHECK(nmpc::SweepExitCode(t) == 1);
  CHECK(nmpc::SweepTallyText(t) == "4 points: 1 ok, 2 degraded, 1 failed (1 missing)");
  const auto rows = ReadCsv(dir / "sweep.csv");
  REQUIRE(rows.size() == 4);
  CHECK(rows[1].at("status") == "degraded");
  CHECK(rows[1].at("exit_code") == "3");
  CHECK(rows[3].at("status") == "missing");
  CHECK(rows[3].at("exit_code") == "1");
  plan({"a", "b", "c"});
  t = nmpc::CollectSweep(dir.string());
  CHECK(nmpc::SweepExitCode(t) == 3);
  plan({"a"});
  CHECK(nmpc::SweepExitCode(nmpc::CollectSweep(dir.string())) == 0);
  point("e", "failed", "");
  plan({"a", "e"});
  CHECK(nmpc::SweepExitCode(nmpc::CollectSweep(dir.string())) == 1);
}

TEST_CASE("output marker: MarkerProblem checks the file's content, not only its name", "[sweep]") {
  const fs::path dir = FreshDir("marker");
  CHECK(nmpc::MarkerProblem(dir.string(), nmpc::SweepMarker()) == "no sweep.json");
  WriteText(dir / "sweep.json", "not json");
  CHECK_THAT(nmpc::MarkerProblem(dir.string(), nmpc::SweepMarker()),
             Catch::Contains("not a JSON object"));
  WriteText(dir / "sweep.json", "{\"scenario\": 1, \"grids\": []}");
  CHECK_THAT(nmpc::MarkerProblem(dir.string(), nmpc::SweepMarker()),
             Catch::Contains("no 'points'"));
  WriteText(dir / "sweep.json", kOurSweepJson);
  CHECK(nmpc::MarkerProblem(dir.string(), nmpc::SweepMarker()).empty());
  CHECK(nmpc::MarkerProblem(dir.string(), nmpc::ResultsMarker()) == "no summary.json");
}

TEST_CASE("sweep.csv: position RMSE in metres only with a position, one rmse_ column per state",
          "[sweep]") {
  const fs::path dir = FreshDir("csv_columns");
  WriteText(
      dir / "sweep.json",
      "{\"scenario\": \"s.yaml\", \"grids\": [{\"path\": \"k\"}], \"points\": ["
      "{\"label\": \"quad\", \"values\": [\"1\"]}, {\"label\": \"pend\", \"values\": [\"2\"]}]}\n");
  WriteText(dir / "quad" / "summary.json",
            R"({"status": "degraded", "samples": 26, "t_reached": 2.5,
                "degradation": {"failed_solves": 2, "first_failed_solve_t": 0.1, "fallbacks": 1,
                                "first_fallback_t": 0.2, "state_bound_violation_rows": 4,
                                "first_state_bound_violation_t": 0.3},
                "solves": {"count": 26, "failures": 2,
                           "solve_wall_s": {"median": 0.002, "p95": 0.004, "max": 0.005, "total": 0.06}},
                "final_state": {"x": 0, "y": 0, "z": 1},
                "tracking_rmse": {"x": 0.3, "y": 0.4, "z": 1.2, "position": 1.3}})");
  WriteText(dir / "logs" / "quad.exit_code", "3\n");
  WriteText(dir / "pend" / "summary.json",
            R"({"status": "ok", "samples": 3,
                "degradation": {"failed_solves": 0, "first_failed_solve_t": null, "fallbacks": 0,
                                "first_fallback_t": null, "state_bound_violation_rows": 0,
                                "first_state_bound_violation_t": null},
                "final_state": {"theta": 0.1, "omega": 0},
                "tracking_rmse": {"theta": 0.5, "omega": 2.0},
                "tracking_rmse_units": {"theta": "rad", "omega": "rad/s"}})");
  const nmpc::SweepTally t = nmpc::CollectSweep(dir.string());
  CHECK(nmpc::SweepExitCode(t) == 3);
  CHECK(nmpc::SweepExitCode(t, /*allow_degraded=*/true) == 0);
  const std::string header =
      ReadText(dir / "sweep.csv").substr(0, ReadText(dir / "sweep.csv").find('\n'));
  CHECK(
      header ==
      "point,k,status,exit_code,samples,t_reached,solves,failures,first_failed_solve_t,fallbacks,"
      "first_fallback_t,state_bound_violation_rows,first_state_bound_violation_t,solve_median_s,"
      "solve_p95_s,solve_max_s,solve_total_s,iterations_mean,position_rmse_m,rmse_x,rmse_y,rmse_z,"
      "rmse_theta,rmse_omega,wall_s");
  const auto rows = ReadCsv(dir / "sweep.csv");
  REQUIRE(rows.size() == 2);
  const auto& quad = rows[0];
  CHECK(quad.at("status") == "degraded");
  CHECK(quad.at("position_rmse_m") == "1.3");
  CHECK(quad.at("rmse_z") == "1.2");
  CHECK(quad.at("rmse_theta").empty());
  CHECK(quad.at("failures") == "2");
  CHECK(quad.at("first_failed_solve_t") == "0.1");
  CHECK(quad.at("fallbacks") == "1");
  CHECK(quad.at("first_fallback_t") == "0.2");
  CHECK(quad.at("state_bound_violation_rows") == "4");
  CHECK(quad.at("first_state_bound_violation_t") == "0.3");
  CHECK(quad.at("solve_median_s") == "0.002");
  CHECK(quad.at("solve_p95_s") == "0.004");
  CHECK(quad.at("solve_max_s") == "0.005");
  CHECK(quad.at("solve_total_s") == "0.06");
  const auto& pend = rows[1];
  CHECK(pend.at("position_rmse_m").empty());  // no position: never a mean over theta and omega
  CHECK(pend.at("rmse_theta") == "0.5");
  CHECK(pend.at("rmse_omega") == "2");
  CHECK(pend.at("failures") == "0");
  CHECK(pend.at("first_failed_solve_t").empty());
  // sweep.json: each point's status and exit code, and the counts.
  std::ifstream in(dir / "sweep.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["status"] == "degraded");
  CHECK(j["counts"] ==
        nlohmann::json{{"points", 2}, {"ok", 1}, {"degraded", 1}, {"failed", 0}, {"missing", 0}});
  CHECK(j["points"][0]["status"] == "degraded");
  CHECK(j["points"][0]["exit_code"] == 3);
  CHECK(j["points"][1]["status"] == "ok");
  CHECK(j["points"][1]["exit_code"].is_null());
  CHECK(j["rmse_units"] == nlohmann::json{{"rmse_theta", "rad"}, {"rmse_omega", "rad/s"}});
  CHECK(j["scenario"] == "s.yaml");  // the plan is kept
  CHECK(Entries(dir) ==
        std::vector<std::string>{"logs", "pend", "quad", "sweep.csv", "sweep.json"});
}

TEST_CASE("sweep: a degraded point makes the sweep exit 3, 0 with --allow-degraded",
          "[sweep][e2e]") {
  const fs::path root = FreshDir("degraded");
  const std::string pendulum = (kSource / "scenarios/pendulum_nmpc_dt.yaml").string();
  // One Ipopt iteration cannot converge: every solve fails and falls back.
  const std::string sweep =
      "sweep " + pendulum + " --grid controller.ipopt.max_iter=1,100 -j 1 -o sw";
  Outcome o = Sim(sweep, root);
  INFO(o.output);
  CHECK(o.exit_code == 3);
  CHECK_THAT(o.output, Catch::Contains("2 points: 1 ok, 1 degraded, 0 failed"));
  const auto rows = ReadCsv(root / "sw" / "sweep.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].at("status") == "degraded");
  CHECK(rows[0].at("exit_code") == "3");
  CHECK(rows[0].at("failures") == rows[0].at("solves"));
  CHECK(std::stoi(rows[0].at("fallbacks")) > 0);
  CHECK(rows[1].at("status") == "ok");
  CHECK(rows[1].at("failures") == "0");
  for (const auto& r : rows) {
    CHECK(r.at("position_rmse_m").empty());  // a pendulum has no position
    CHECK(!r.at("rmse_theta").empty());
    CHECK(!r.at("rmse_omega").empty());
  }
  CHECK(Sim(sweep + " --force --allow-degraded -q", root).exit_code == 0);
  CHECK(Sim("sweep --collect sw -q", root).exit_code == 3);
  CHECK(Sim("sweep --collect sw -q --allow-degraded", root).exit_code == 0);
  // A failed point is not excused by --allow-degraded.
  fs::remove_all(root / "sw" / "p001_max_iter-100");
  CHECK(Sim("sweep --collect sw -q --allow-degraded", root).exit_code == 1);
}

TEST_CASE("run -o LINK: a symbolic link is never replaced, even to an empty folder", "[sweep]") {
  const fs::path root = FreshDir("run_link");
  fs::create_directories(root / "mine");
  fs::create_symlink(root / "mine", root / "link");
  for (const std::string& flags : {"", " --force"}) {
    INFO(flags);
    const Outcome o =
        Sim("run " + kAcrobot + " -q --set simulation.t_end=0.1 -o link" + flags, root);
    INFO(o.output);
    CHECK(o.exit_code == 2);
    CHECK_THAT(o.output, Catch::Contains("is a symbolic link"));
    CHECK(fs::is_symlink(root / "link"));
    CHECK(Entries(root / "mine").empty());
    CHECK(Entries(root) == std::vector<std::string>{"link", "mine"});
  }
}

TEST_CASE("run --force: a summary.json nmpc-sim did not write is no licence", "[sweep]") {
  const fs::path root = FreshDir("run_foreign_summary");
  WriteText(root / "mine" / "summary.json", "{\"my\": \"own summary\"}\n");
  WriteText(root / "mine" / "notes.txt", "keep\n");
  const auto before = Snapshot(root / "mine");
  const Outcome o = Sim("run " + kAcrobot + " -q --set simulation.t_end=0.1 --force -o mine", root);
  INFO(o.output);
  CHECK(o.exit_code == 2);
  CHECK_THAT(
      o.output,
      Catch::Contains("summary.json is not one nmpc-sim wrote (it has no 'nmpc_sim_version')"));
  CHECK(Snapshot(root / "mine") == before);
  CHECK(Entries(root) == std::vector<std::string>{"mine"});
  // One nmpc-sim wrote is replaced as a whole.
  fs::remove_all(root / "mine");
  REQUIRE(Sim("run " + kAcrobot + " -q --set simulation.t_end=0.1 -o mine", root).exit_code == 0);
  WriteText(root / "mine" / "stale.txt", "old\n");
  CHECK(Sim("run " + kAcrobot + " -q --set simulation.t_end=0.1 --force -o mine", root).exit_code ==
        0);
  CHECK(!fs::exists(root / "mine" / "stale.txt"));
  CHECK(fs::exists(root / "mine" / "summary.json"));
  CHECK(Entries(root) == std::vector<std::string>{"mine"});
}

TEST_CASE(
    "sweep: a folder that appears at -o while the points run is not replaced, and the results are "
    "kept",
    "[sweep]") {
  const fs::path root = FreshDir("appeared");
  const fs::path out = root / "out";
  // A stand-in for nmpc-sim run: writes its summary into -o (argument 6 of
  // run SCENARIO -q --force -o DIR) and, meanwhile, someone creates the
  // sweep's target folder.
  const fs::path fake = root / "fake-nmpc-sim";
  WriteText(fake,
            "#!/bin/sh\nmkdir -p \"$6\" && echo '{\"status\": \"ok\"}' > \"$6/summary.json\"\n"
            "mkdir -p '" +
                out.string() + "' && echo mine > '" + out.string() + "/user.txt'\n");
  fs::permissions(fake, fs::perms::owner_all);
  const nmpc::SweepPlan plan = nmpc::MakeSweepPlan(
      kAcrobot, out.string(), {nmpc::ParseSweepGrid("simulation.t_end=0.1,0.2")}, {});
  std::string message;
  try {
    nmpc::RunSweep(fake.string(), plan, 1, /*force=*/false);
  } catch (const nmpc::SweepNotPlaced& e) {
    message = e.what();
  }
  CHECK_THAT(message, Catch::Contains("appeared meanwhile"));
  CHECK_THAT(message, Catch::Contains("the sweep's results are kept in"));
  CHECK(Entries(out) == std::vector<std::string>{"user.txt"});
  CHECK(ReadText(out / "user.txt") == "mine\n");
  // The staging folder holds the complete sweep.
  std::vector<fs::path> staging;
  for (const auto& e : fs::directory_iterator(root))
    if (e.path().filename().string().rfind(".out.staging-", 0) == 0) staging.push_back(e.path());
  REQUIRE(staging.size() == 1);
  CHECK(fs::exists(staging[0] / "sweep.csv"));
  CHECK(fs::exists(staging[0] / "p001_t_end-0.2" / "summary.json"));
  fs::remove_all(staging[0]);
}

TEST_CASE("sweep --force never replaces a sweep directory holding its own scenario or values file",
          "[sweep][e2e]") {
  const fs::path root = FreshDir("inputs_inside");
  const std::string grid = " --set simulation.t_end=0.1 --grid 'plant.x0[0]=0.1' -q -o out";
  REQUIRE(Sim("sweep " + kAcrobot + grid, root).exit_code == 0);
  fs::copy_file(kAcrobot, root / "out" / "acro.yaml");
  WriteText(root / "out" / "values.yaml", "- 0.1\n- 0.2\n");
  const auto before = Snapshot(root / "out");
  for (const std::string& args :
       {"sweep out/acro.yaml" + grid + " --force",
        "sweep out/acro.yaml" + grid + " --force --emit-jobs j.txt",
        "sweep " + kAcrobot + " --grid plant.x0[1]=@out/values.yaml -q -o out --force"}) {
    INFO(args);
    const Outcome o = Sim(args, root);
    INFO(o.output);
    CHECK(o.exit_code == 2);
    CHECK_THAT(o.output, Catch::Contains("lies inside the sweep directory 'out'"));
    CHECK(Snapshot(root / "out") == before);
    CHECK(Entries(root) == std::vector<std::string>{"out"});
  }
}

namespace {
volatile std::sig_atomic_t g_test_stop = 0;
extern "C" void OnTestStop(int) { g_test_stop = 1; }
}  // namespace

TEST_CASE("sweep: interrupted, it ends its points and leaves the previous sweep as it was",
          "[sweep]") {
  const fs::path root = FreshDir("interrupted");
  const fs::path out = root / "out";
  WriteText(out / "sweep.json", kOurSweepJson);
  WriteText(out / "old.txt", "previous sweep\n");
  const auto before = Snapshot(out);
  // A point that never ends by itself and keeps asking its parent to stop
  // (SIGUSR1, caught below without SA_RESTART, as the application does). It
  // writes nothing itself: an external command of it (mkdir) would outlive
  // the SIGTERM that ends the shell and could write after the clean-up.
  const fs::path fake = root / "fake-nmpc-sim";
  WriteText(fake, "#!/bin/sh\nwhile :; do kill -USR1 $PPID; sleep 0.1; done\n");
  fs::permissions(fake, fs::perms::owner_all);
  struct sigaction action {
  }, previous{};
  action.sa_handler = OnTestStop;
  sigemptyset(&action.sa_mask);
  sigaction(SIGUSR1, &action, &previous);
  g_test_stop = 0;
  const nmpc::SweepPlan plan = nmpc::MakeSweepPlan(
      kAcrobot, out.string(), {nmpc::ParseSweepGrid("simulation.t_end=0.1,0.2,0.3")}, {});
  std::string message;
  try {
    nmpc::RunSweep(fake.string(), plan, 2, /*force=*/true, nullptr,
                   [] { return g_test_stop != 0; });
  } catch (const nmpc::SweepInterrupted& e) {
    message = e.what();
  }
  sigaction(SIGUSR1, &previous, nullptr);
  CHECK_THAT(message, Catch::Contains("interrupted after 0 of 3 points"));
  CHECK(Snapshot(out) == before);
  CHECK(Entries(root) == std::vector<std::string>{"fake-nmpc-sim", "out"});  // no staging folder
}
