// Monte Carlo sweeps: the --vary distribution parser, the draws (per sample
// and key, reproducible, inside their ranges, with the stated moments), the
// statistics (type-7 percentiles), the plan (grid x samples, derived seeds,
// refused distributions, invalid draws), and end to end: sweep.csv's
// columns, -j 1 and -j 2 giving the same table, and sweep.json's statistics
// against a recomputation from sweep.csv.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "nmpc_sim/runner/sweep.h"
#include "nmpc_sim/runner/sweep_sampling.h"
#include "nmpc_sim/runner/sweep_statistics.h"
#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/simulation/random_stream.h"

namespace fs = std::filesystem;
using Catch::Contains;

namespace {
const fs::path kSource = NMPC_SIM_SOURCE_DIR;
const std::string kQuadMc = (kSource / "scenarios/quad_montecarlo.yaml").string();
const std::string kAcrobot = (kSource / "scenarios/acrobot_free_swing.yaml").string();

fs::path FreshDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() /
               ("nmpc_sim_montecarlo_" + std::to_string(::getpid()) + "_" + name);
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

struct Outcome {
  int exit_code = -1;
  std::string output;
};

Outcome Sim(const std::string& args, const fs::path& cwd) {
  const fs::path log = cwd / "nmpc_sim_output.txt";
  const std::string cmd = "cd '" + cwd.string() + "' && " + NMPC_SIM_BINARY + " " + args + " > '" +
                          log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadText(log)};
}

std::vector<std::string> SplitCsvLine(const std::string& s) {  // no quoted fields here
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream ss(s);
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!s.empty() && s.back() == ',') cells.push_back("");
  return cells;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string at(size_t r, const std::string& col) const {
    const auto it = std::find(header.begin(), header.end(), col);
    REQUIRE(it != header.end());
    return rows[r][static_cast<size_t>(it - header.begin())];
  }
};

Csv ReadCsv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  csv.header = SplitCsvLine(line);
  while (std::getline(in, line)) csv.rows.push_back(SplitCsvLine(line));
  return csv;
}

// The table without the columns that are wall-clock times.
std::string WithoutTimings(const Csv& csv) {
  const std::set<std::string> timing = {"solve_median_s", "solve_p95_s", "solve_max_s",
                                        "solve_total_s", "wall_s"};
  std::string out;
  auto emit = [&](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i)
      if (!timing.count(csv.header[i])) out += cells[i] + ",";
    out += "\n";
  };
  emit(csv.header);
  for (const auto& r : csv.rows) emit(r);
  return out;
}

// Independent of the library: the sorted values, position p (n - 1), linear.
double Type7(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(h);
  if (lo + 1 >= v.size()) return v.back();
  return v[lo] + (h - lo) * (v[lo + 1] - v[lo]);
}
}  // namespace

// ------------------------------------------------------------------ parser

TEST_CASE("sweep --vary: normal(mean, std) and uniform(a, b) over a key path",
          "[sweep][montecarlo]") {
  const nmpc::SweepVary n = nmpc::ParseSweepVary("plant.params.m=normal(2,0.1)");
  CHECK(n.path == "plant.params.m");
  CHECK(n.kind == nmpc::SweepVary::Kind::kNormal);
  CHECK(n.p1 == 2.0);
  CHECK(n.p2 == 0.1);
  CHECK(n.Centre() == 2.0);
  CHECK(n.DistributionText() == "normal(2, 0.1)");
  const nmpc::SweepVary u = nmpc::ParseSweepVary("plant.x0[0]= uniform( -0.5 , 5e-1 ) ");
  CHECK(u.path == "plant.x0[0]");
  CHECK(u.kind == nmpc::SweepVary::Kind::kUniform);
  CHECK(u.p1 == -0.5);
  CHECK(u.p2 == 0.5);
  CHECK(u.Centre() == 0.0);
  CHECK(u.argument == "plant.x0[0]= uniform( -0.5 , 5e-1 ) ");
  const nmpc::SweepVary c = nmpc::ParseSweepVary("controller.N=choice(5, 10,20)");
  CHECK(c.kind == nmpc::SweepVary::Kind::kChoice);
  CHECK(c.choices == std::vector<double>{5, 10, 20});
  CHECK(c.Centre() == 5);
  CHECK(c.DistributionText() == "choice(5, 10, 20)");
  // Degenerate distributions are constants, not errors.
  CHECK_NOTHROW(nmpc::ParseSweepVary("a.b=normal(1, 0)"));
  CHECK_NOTHROW(nmpc::ParseSweepVary("a.b=uniform(1, 1)"));
}

TEST_CASE("sweep --vary: malformed distributions are errors naming the argument",
          "[sweep][montecarlo]") {
  auto message = [](const std::string& text) {
    try {
      nmpc::ParseSweepVary(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK(message("plant.params.m=normal(2)") ==
        "--vary 'plant.params.m=normal(2)': expected normal(mean, std), found 1 argument");
  CHECK(message("plant.params.m=uniform(1,2,3)") ==
        "--vary 'plant.params.m=uniform(1,2,3)': expected uniform(a, b), found 3 arguments");
  CHECK(message("a.b=normal()") ==
        "--vary 'a.b=normal()': expected normal(mean, std), found 0 arguments");
  CHECK(message("a.b=normal(2,-0.1)") ==
        "--vary 'a.b=normal(2,-0.1)': the standard deviation -0.1 must be >= 0");
  CHECK(message("a.b=uniform(1,0)") ==
        "--vary 'a.b=uniform(1,0)': uniform(a, b) needs b >= a, found a = 1, b = 0");
  CHECK(message("a.b=gauss(1,2)") ==
        "--vary 'a.b=gauss(1,2)': unknown distribution 'gauss' (expected KEY=normal(mean, std), "
        "KEY=uniform(a, b) or KEY=choice(v1, v2, ...))");
  CHECK(message("a.b=choice()") ==
        "--vary 'a.b=choice()': expected choice(v1, v2, ...) with 1 to 10000 values, found 0");
  CHECK(message("a.b=choice(1,,2)") ==
        "--vary 'a.b=choice(1,,2)': expected choice(v1, v2, ...) with finite numbers, found ''");
  CHECK(message("a.b=normal(1,x)") ==
        "--vary 'a.b=normal(1,x)': expected normal(mean, std) with finite numbers, found 'x'");
  CHECK_THAT(message("a.b=normal(nan,1)"), Contains("with finite numbers, found 'nan'"));
  CHECK_THAT(message("a.b=normal(1e999,1)"), Contains("with finite numbers, found '1e999'"));
  CHECK_THAT(message("a.b=normal(0x10,1)"), Contains("found '0x10'"));
  CHECK_THAT(
      message("a.b=normal(1,2"),
      Contains("expected KEY=normal(mean, std), KEY=uniform(a, b) or KEY=choice(v1, v2, ...)"));
  CHECK_THAT(message("a.b"), Contains("--vary 'a.b': expected KEY="));
  CHECK_THAT(message("=normal(1,2)"), Contains("expected KEY="));
  CHECK_THAT(message("a..b=normal(1,2)"), Contains("malformed key path 'a..b'"));
}

// ------------------------------------------------------------------ draws

TEST_CASE("sweep --vary draws: per (seed, sample, key), inside their range, with their moments",
          "[sweep][montecarlo]") {
  const nmpc::SweepVary n = nmpc::ParseSweepVary("plant.params.m=normal(2,0.1)");
  const nmpc::SweepVary u = nmpc::ParseSweepVary("plant.x0[0]=uniform(-0.5,0.5)");
  // The stream is the documented one.
  CHECK(nmpc::DrawSweepValue(n, 1, 7) ==
        nmpc::RandomStream(1, "sample 7: plant.params.m").Normal(2, 0.1));
  CHECK(nmpc::DrawSweepValue(u, 1, 7) ==
        nmpc::RandomStream(1, "sample 7: plant.x0[0]").Uniform(-0.5, 0.5));
  CHECK(nmpc::SampleSeed(1, 7) ==
        static_cast<int>(nmpc::RandomStream(1, "sample 7: simulation.seed").NextBits() >> 33));
  // Reproducible; different seeds or samples give different values.
  CHECK(nmpc::DrawSweepValue(n, 1, 3) == nmpc::DrawSweepValue(n, 1, 3));
  CHECK(nmpc::DrawSweepValue(n, 1, 3) != nmpc::DrawSweepValue(n, 2, 3));
  CHECK(nmpc::DrawSweepValue(n, 1, 3) != nmpc::DrawSweepValue(n, 1, 4));
  CHECK(nmpc::SampleSeed(1, 3) != nmpc::SampleSeed(1, 4));
  // The same distribution over another key draws other numbers.
  nmpc::SweepVary n2 = n;
  n2.path = "plant.params.g";
  CHECK(nmpc::DrawSweepValue(n, 1, 3) != nmpc::DrawSweepValue(n2, 1, 3));

  const int count = 4000;
  double sum = 0, sq = 0, usum = 0, umin = 1, umax = -1;
  for (int i = 0; i < count; ++i) {
    const double x = nmpc::DrawSweepValue(n, 1, i);
    sum += x;
    sq += x * x;
    const double y = nmpc::DrawSweepValue(u, 1, i);
    CHECK((y >= -0.5 && y < 0.5));
    usum += y;
    umin = std::min(umin, y);
    umax = std::max(umax, y);
    const int seed = nmpc::SampleSeed(1, i);
    CHECK((seed >= 0 && seed <= 2147483647));
  }
  const double mean = sum / count, sd = std::sqrt((sq - count * mean * mean) / (count - 1));
  CHECK(std::abs(mean - 2.0) < 4 * 0.1 / std::sqrt(count));  // 4 standard errors
  CHECK(std::abs(sd - 0.1) < 0.05 * 0.1);
  CHECK(std::abs(usum / count) < 4 * std::sqrt(1.0 / 12) / std::sqrt(count));
  CHECK(umin < -0.49);
  CHECK(umax > 0.49);
  // choice: every listed value, each about 1/k of the time.
  const nmpc::SweepVary c = nmpc::ParseSweepVary("a.b=choice(1, 2, 4)");
  std::map<double, int> counts;
  for (int i = 0; i < 3000; ++i) ++counts[nmpc::DrawSweepValue(c, 1, i)];
  CHECK(counts.size() == 3);
  for (double v : {1.0, 2.0, 4.0})
    CHECK(std::abs(counts[v] - 1000) < 4 * std::sqrt(3000 * (1.0 / 3) * (2.0 / 3)));
  CHECK(nmpc::DrawSweepValue(c, 1, 9) ==
        c.choices[static_cast<size_t>(3 * nmpc::RandomStream(1, "sample 9: a.b").Uniform())]);
  // Degenerate distributions: the constant.
  CHECK(nmpc::DrawSweepValue(nmpc::ParseSweepVary("a.b=normal(1.5,0)"), 1, 0) == 1.5);
  CHECK(nmpc::DrawSweepValue(nmpc::ParseSweepVary("a.b=uniform(3,3)"), 1, 0) == 3.0);
}

TEST_CASE("ExactDecimal: the shortest text that reads back as the same double",
          "[sweep][montecarlo]") {
  for (double v : {0.1, 1.0 / 3.0, 2.0, -0.5, 1e-7, 123456789.123, 1.9561456735053504}) {
    const std::string t = nmpc::ExactDecimal(v);
    CHECK(std::strtod(t.c_str(), nullptr) == v);
  }
  CHECK(nmpc::ExactDecimal(0.1) == "0.1");
  CHECK(nmpc::ExactDecimal(2.0) == "2");
  CHECK(nmpc::ExactDecimal(-0.0) == "0");
}

// ------------------------------------------------------------------ statistics

TEST_CASE("sweep statistics: mean, sample std, type-7 percentiles", "[sweep][montecarlo]") {
  // 1, 2, 3, 4: mean 2.5, std sqrt(5/3); p5 at h = 0.15 -> 1.15, p95 at 2.85 -> 3.85.
  const nmpc::SampleStatistics s = nmpc::Describe({4, 1, 3, 2});
  CHECK(s.n == 4);
  CHECK(s.mean == 2.5);
  CHECK(s.std == Approx(std::sqrt(5.0 / 3.0)).epsilon(1e-15));
  CHECK(s.min == 1);
  CHECK(s.max == 4);
  CHECK(s.p5 == Approx(1.15).epsilon(1e-15));
  CHECK(s.p50 == 2.5);
  CHECK(s.p95 == Approx(3.85).epsilon(1e-15));
  // Odd count: the median is the middle value.
  CHECK(nmpc::Describe({5, 1, 3}).p50 == 3);
  CHECK(nmpc::SortedQuantile({10, 20}, 0.25) == 12.5);
  const nmpc::SampleStatistics one = nmpc::Describe({7});
  CHECK(one.n == 1);
  CHECK(one.mean == 7);
  CHECK(one.p5 == 7);
  CHECK(one.p95 == 7);
  CHECK(std::isnan(one.std));  // undefined for n < 2
  const nmpc::SampleStatistics none = nmpc::Describe({});
  CHECK(none.n == 0);
  CHECK(std::isnan(none.mean));
  CHECK(std::isnan(none.p50));
}

// ------------------------------------------------------------------ plan

TEST_CASE("sweep plan: samples, grid x samples, derived seeds", "[sweep][montecarlo]") {
  nmpc::SweepSampling sampling;
  sampling.samples = 3;
  sampling.seed = 5;
  sampling.varies = {nmpc::ParseSweepVary("plant.params.m1=normal(1,0.05)"),
                     nmpc::ParseSweepVary("plant.x0[0]=uniform(0.1,0.3)")};
  const nmpc::SweepPlan plan = nmpc::MakeSweepPlan(kAcrobot, "unused", {}, {}, sampling);
  REQUIRE(plan.points.size() == 3);
  for (int i = 0; i < 3; ++i) {
    const nmpc::SweepPoint& p = plan.points[i];
    CHECK(p.label == "p00" + std::to_string(i));
    CHECK(p.sample == i);
    CHECK(p.invalid.empty());
    REQUIRE(p.drawn.size() == 2);
    CHECK(p.drawn[0] == nmpc::ExactDecimal(nmpc::DrawSweepValue(sampling.varies[0], 5, i)));
    CHECK(p.drawn[1] == nmpc::ExactDecimal(nmpc::DrawSweepValue(sampling.varies[1], 5, i)));
    CHECK(p.seed == std::to_string(nmpc::SampleSeed(5, i)));
    // The run reads exactly these values.
    const nmpc::Scenario s = nmpc::LoadScenario(kAcrobot, p.overrides);
    CHECK(s.plant.x0.values(0) == std::strtod(p.drawn[1].c_str(), nullptr));
    CHECK(std::to_string(s.simulation.seed) == p.seed);
  }
  // With a grid: grid x samples, the same draws at every grid point.
  const nmpc::SweepPlan both = nmpc::MakeSweepPlan(
      kAcrobot, "unused", {nmpc::ParseSweepGrid("simulation.t_end=1,2")}, {}, sampling);
  REQUIRE(both.points.size() == 6);
  CHECK(both.points[0].label == "p000_t_end-1_s000");
  CHECK(both.points[4].label == "p004_t_end-2_s001");
  for (int i = 0; i < 3; ++i) {
    CHECK(both.points[i].drawn == plan.points[i].drawn);
    CHECK(both.points[3 + i].drawn == plan.points[i].drawn);
    CHECK(both.points[3 + i].seed == plan.points[i].seed);
    CHECK(both.points[3 + i].values == std::vector<std::string>{"2"});
  }
  // A seed the user gives is not replaced.
  const nmpc::SweepPlan fixed = nmpc::MakeSweepPlan(
      kAcrobot, "unused", {}, {nmpc::ParseOverride("simulation.seed=9")}, sampling);
  CHECK(fixed.points[0].seed.empty());
  CHECK(nmpc::LoadScenario(kAcrobot, fixed.points[0].overrides).simulation.seed == 9);
  // The order of the --vary options does not change the draws.
  nmpc::SweepSampling swapped = sampling;
  std::swap(swapped.varies[0], swapped.varies[1]);
  const nmpc::SweepPlan other = nmpc::MakeSweepPlan(kAcrobot, "unused", {}, {}, swapped);
  CHECK(other.points[2].drawn[0] == plan.points[2].drawn[1]);
  CHECK(other.points[2].drawn[1] == plan.points[2].drawn[0]);
}

TEST_CASE("sweep plan: refused samplings, with the argument named", "[sweep][montecarlo]") {
  auto plan_message = [](std::vector<std::string> varies, int samples,
                         std::vector<std::string> grids = {}, std::vector<std::string> sets = {}) {
    nmpc::SweepSampling sampling;
    sampling.samples = samples;
    for (const auto& v : varies) sampling.varies.push_back(nmpc::ParseSweepVary(v));
    std::vector<nmpc::SweepGrid> g;
    for (const auto& t : grids) g.push_back(nmpc::ParseSweepGrid(t));
    std::vector<nmpc::ScenarioOverride> o;
    for (const auto& t : sets) o.push_back(nmpc::ParseOverride(t));
    try {
      nmpc::MakeSweepPlan(kAcrobot, "unused", g, o, sampling);
    } catch (const nmpc::ScenarioError& e) {
      return e.issues().front().ToString();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  CHECK(plan_message({"plant.params.m1=normal(1,0.1)"}, 0) ==
        "--vary 'plant.params.m1=normal(1,0.1)' needs --samples N (how many points to draw)");
  CHECK_THAT(plan_message({"plant.params.m1=normal(1,0.1)", "plant.params.m1=uniform(1,2)"}, 2),
             Contains("vary the same key"));
  CHECK_THAT(
      plan_message({"plant.x0[0]=normal(0,0.1)"}, 2, {"plant.x0=[[0,0,0,0]]"}),
      Contains(
          "--vary 'plant.x0[0]=normal(0,0.1)' and --grid plant.x0=[[0,0,0,0]] set the same key"));
  CHECK_THAT(plan_message({"plant.params.m1=normal(1,0.1)"}, 2, {}, {"plant.params.m1=2"}),
             Contains("and --set plant.params.m1=2 set the same key"));
  CHECK_THAT(plan_message({"simulation.seed=uniform(0,9)"}, 2),
             Contains("simulation.seed is derived"));
  CHECK_THAT(plan_message({}, 100001), Contains("--samples 100001: expected 1 to 100000"));
  CHECK_THAT(plan_message({}, 60000, {"simulation.t_end=1,2"}),
             Contains("more than 100000 sweep points"));
  // The centre or a uniform's end outside the valid range: refused up front.
  CHECK_THAT(plan_message({"plant.params.m1=uniform(-1,2)"}, 2),
             Contains("plant.params.m1:") && Contains("found -1") &&
                 Contains("(from --vary 'plant.params.m1=uniform(-1,2)', its low end -1"));
  CHECK_THAT(plan_message({"plant.params.m1=normal(-1,0.1)"}, 2), Contains("its centre -1"));
  // ... also when the issue is another key's (output rows at t_end = 15000 s, dt 0.01 s).
  CHECK_THAT(
      plan_message({"simulation.t_end=uniform(1,15000)"}, 2),
      Contains("output.dt") &&
          Contains("[with --vary 'simulation.t_end=uniform(1,15000)' at its high end 15000"));
  // An integer key cannot take real draws.
  nmpc::SweepSampling n_sampling;
  n_sampling.samples = 2;
  n_sampling.varies = {nmpc::ParseSweepVary("controller.N=normal(5,1)")};
  const std::string pendulum = (kSource / "scenarios/pendulum_nmpc_dt.yaml").string();
  CHECK_THROWS_WITH(nmpc::MakeSweepPlan(pendulum, "unused", {}, {}, n_sampling),
                    "--vary 'controller.N=normal(5,1)': controller.N takes integers, and "
                    "normal/uniform draw real numbers: use choice(...) or --grid instead");
  // choice(...) of integers suits an integer key; every listed value is checked.
  n_sampling.varies = {nmpc::ParseSweepVary("controller.N=choice(5, 10)")};
  CHECK(nmpc::MakeSweepPlan(pendulum, "unused", {}, {}, n_sampling).points.size() == 2);
  n_sampling.varies = {nmpc::ParseSweepVary("controller.N=choice(5, 0)")};
  CHECK_THROWS_WITH(nmpc::MakeSweepPlan(pendulum, "unused", {}, {}, n_sampling),
                    Contains("controller.N") && Contains("its value 2 0"));
  CHECK_THAT(plan_message({"plant.x0[9]=normal(0,1)"}, 2), Contains("out of range"));
}

TEST_CASE("sweep plan: a normal draw outside the valid range is an invalid point, not a refusal",
          "[sweep][montecarlo]") {
  nmpc::SweepSampling sampling;
  sampling.samples = 40;
  sampling.seed = 1;
  sampling.varies = {nmpc::ParseSweepVary("plant.params.m1=normal(0.1,0.1)")};  // P(m1 <= 0) = 16 %
  const nmpc::SweepPlan plan = nmpc::MakeSweepPlan(kAcrobot, "unused", {}, {}, sampling);
  int invalid = 0;
  for (const auto& p : plan.points) {
    const double m = std::strtod(p.drawn[0].c_str(), nullptr);
    CHECK(p.invalid.empty() == (m > 0));
    if (!p.invalid.empty()) {
      ++invalid;
      CHECK_THAT(p.invalid, Contains("plant.params.m1") &&
                                Contains("drawn by --vary 'plant.params.m1=normal(0.1,0.1)'"));
    }
  }
  CHECK(invalid > 0);
  CHECK(invalid < 40);
}

// ------------------------------------------------------------------ end to end

TEST_CASE("sweep --samples: sweep.csv's drawn values, -j 1 = -j 2, sweep.json's statistics",
          "[sweep][montecarlo][e2e]") {
  const fs::path root = FreshDir("e2e");
  const std::string sweep = "sweep " + kQuadMc +
                            " --samples 6 --seed 1 --vary 'plant.params.m=normal(2,0.1)'"
                            " --vary 'plant.x0[0]=uniform(1.5,2.5)' -q";
  Outcome o1 = Sim(sweep + " -j 1 -o j1", root);
  INFO(o1.output);
  REQUIRE(o1.exit_code == 0);
  Outcome o2 = Sim(sweep + " -j 2 -o j2", root);
  INFO(o2.output);
  REQUIRE(o2.exit_code == 0);
  const Csv csv = ReadCsv(root / "j1" / "sweep.csv");
  REQUIRE(csv.rows.size() == 6);
  REQUIRE(csv.header.size() >= 6);
  CHECK(std::vector<std::string>(csv.header.begin(), csv.header.begin() + 6) ==
        std::vector<std::string>{"point", "sample", "plant.params.m", "plant.x0[0]",
                                 "simulation.seed", "status"});
  std::set<std::string> seeds;
  for (size_t r = 0; r < 6; ++r) {
    CHECK(csv.at(r, "point") == "p00" + std::to_string(r));
    CHECK(csv.at(r, "sample") == std::to_string(r));
    CHECK(csv.at(r, "status") == "ok");
    // The drawn values: exactly the documented streams' numbers, in range.
    const std::string m = csv.at(r, "plant.params.m"), x = csv.at(r, "plant.x0[0]");
    CHECK(std::strtod(m.c_str(), nullptr) ==
          nmpc::RandomStream(1, "sample " + std::to_string(r) + ": plant.params.m").Normal(2, 0.1));
    CHECK(std::abs(std::strtod(m.c_str(), nullptr) - 2.0) < 0.5);  // 5 sigma
    const double xv = std::strtod(x.c_str(), nullptr);
    CHECK((xv >= 1.5 && xv < 2.5));
    seeds.insert(csv.at(r, "simulation.seed"));
    // Each point ran with its drawn values and seed.
    const std::string resolved =
        ReadText(root / "j1" / csv.at(r, "point") / "scenario.resolved.yaml");
    CHECK_THAT(resolved, Contains(m));
    CHECK_THAT(resolved, Contains(x));
    CHECK_THAT(resolved, Contains("seed: " + csv.at(r, "simulation.seed")));
  }
  CHECK(seeds.size() == 6);
  // -j 1 and -j 2: the same table but for the wall-clock columns.
  CHECK(WithoutTimings(csv) == WithoutTimings(ReadCsv(root / "j2" / "sweep.csv")));
  // The trajectories themselves do not depend on -j.
  CHECK(ReadText(root / "j1" / "p003" / "trajectory.csv") ==
        ReadText(root / "j2" / "p003" / "trajectory.csv"));
  // Different points, different trajectories.
  CHECK(ReadText(root / "j1" / "p003" / "trajectory.csv") !=
        ReadText(root / "j1" / "p004" / "trajectory.csv"));

  // sweep.json: the sampling, and statistics recomputed from sweep.csv.
  std::ifstream in(root / "j1" / "sweep.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["sampling"]["samples"] == 6);
  CHECK(j["sampling"]["seed"] == 1);
  CHECK(j["sampling"]["varies"][1]["path"] == "plant.x0[0]");
  CHECK(j["counts"]["invalid"] == 0);
  const auto& st = j["statistics"];
  CHECK(st["points"] == 6);
  CHECK(st["failed"] == 0);
  CHECK(st["failure_rate"] == 0.0);
  for (const std::string col :
       {"position_rmse_m", "rmse_z", "solve_median_s", "solve_max_s", "solve_total_s", "wall_s"}) {
    INFO(col);
    std::vector<double> v;
    for (size_t r = 0; r < 6; ++r) v.push_back(std::strtod(csv.at(r, col).c_str(), nullptr));
    const auto& f = st["figures"][col];
    REQUIRE(f.is_object());
    CHECK(f["n"] == 6);
    double mean = 0;
    for (double x : v) mean += x / 6;
    double ss = 0;
    for (double x : v) ss += (x - mean) * (x - mean);
    CHECK(f["mean"].get<double>() == Approx(mean).epsilon(1e-12));
    CHECK(f["std"].get<double>() == Approx(std::sqrt(ss / 5)).epsilon(1e-12));
    CHECK(f["min"].get<double>() == *std::min_element(v.begin(), v.end()));
    CHECK(f["max"].get<double>() == *std::max_element(v.begin(), v.end()));
    CHECK(f["p5"].get<double>() == Approx(Type7(v, 0.05)).epsilon(1e-12));
    CHECK(f["p50"].get<double>() == Approx(Type7(v, 0.5)).epsilon(1e-12));
    CHECK(f["p95"].get<double>() == Approx(Type7(v, 0.95)).epsilon(1e-12));
  }
  CHECK(st["figures"]["position_rmse_m"]["unit"] == "m");
  CHECK(st["figures"]["solve_total_s"]["unit"] == "s");
  // What the study shows: the mass the controller does not know and the
  // initial offset make every sample track worse than the nominal loop.
  CHECK(st["figures"]["position_rmse_m"]["std"].get<double>() > 0);
  const Outcome nominal = Sim("run " + kQuadMc + " -q -o nominal", root);
  REQUIRE(nominal.exit_code == 0);
  std::ifstream nin(root / "nominal" / "summary.json");
  const double nominal_rmse = nlohmann::json::parse(nin)["tracking_rmse"]["position"].get<double>();
  CHECK(nominal_rmse < 0.05);
  CHECK(st["figures"]["position_rmse_m"]["min"].get<double>() > nominal_rmse);
}

TEST_CASE("sweep --samples: an invalid draw is recorded and not run; the others run",
          "[sweep][montecarlo][e2e]") {
  const fs::path root = FreshDir("invalid");
  // m1 ~ N(0.02, 0.1): seed 1 draws some m1 <= 0 among 8 samples.
  const std::string sweep = "sweep " + kAcrobot +
                            " --set simulation.t_end=0.1 --samples 8 --seed 1"
                            " --vary 'plant.params.m1=normal(0.02,0.1)' -q -j 2";
  const Outcome o = Sim(sweep + " -o out", root);
  INFO(o.output);
  CHECK(o.exit_code == 1);  // an invalid point is a failed point
  const Csv csv = ReadCsv(root / "out" / "sweep.csv");
  REQUIRE(csv.rows.size() == 8);
  int invalid = 0;
  for (size_t r = 0; r < 8; ++r) {
    const std::string label = csv.at(r, "point");
    const double m1 = std::strtod(csv.at(r, "plant.params.m1").c_str(), nullptr);
    if (m1 > 0) {
      CHECK(csv.at(r, "status") == "ok");
      CHECK(fs::exists(root / "out" / label / "summary.json"));
    } else {
      ++invalid;
      CHECK(csv.at(r, "status") == "invalid");
      CHECK(csv.at(r, "exit_code") == "2");
      CHECK(!fs::exists(root / "out" / label));
      CHECK_THAT(ReadText(root / "out" / "logs" / (label + ".log")), Contains("plant.params.m1"));
    }
  }
  REQUIRE(invalid > 0);
  std::ifstream in(root / "out" / "sweep.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["counts"]["invalid"] == invalid);
  CHECK(j["statistics"]["failed"] == invalid);
  CHECK(j["statistics"]["failure_rate"].get<double>() == Approx(invalid / 8.0));
  CHECK(j["statistics"]["figures"]["wall_s"]["n"] == 8 - invalid);
  // --emit-jobs: a command for every valid point only.
  const Outcome e = Sim(sweep + " -o emitted --emit-jobs jobs.txt", root);
  INFO(e.output);
  CHECK(e.exit_code == 0);
  const std::string jobs = ReadText(root / "jobs.txt");
  CHECK(std::count(jobs.begin(), jobs.end(), '\n') == 8 - invalid);
}

TEST_CASE("sweep --samples: bad sampling options exit 2 and write nothing", "[sweep][montecarlo]") {
  const fs::path root = FreshDir("bad_cli");
  const std::string base = "sweep " + kAcrobot + " -q -o out ";
  auto check = [&](const std::string& args, const std::string& message) {
    const Outcome o = Sim(base + args, root);
    INFO(args);
    CHECK(o.exit_code == 2);
    CHECK_THAT(o.output, Contains(message));
    CHECK(!fs::exists(root / "out"));
  };
  check("--samples 0", "--samples 0: the number of random samples must be 1 or more");
  check("--seed 3 --grid simulation.t_end=0.1", "--seed needs --samples N");
  check("--vary 'plant.params.m1=normal(1,0.1)'", "needs --samples N");
  check("--samples 2 --vary 'plant.params.m1=normal(1)'",
        "--vary 'plant.params.m1=normal(1)': expected normal(mean, std), found 1 argument");
  check("--samples 2 --vary 'plant.params.m1=uniform(-1,3)'", "its low end -1");
  check("--samples 2 --seed -1", "--seed -1: expected an integer from 0 to 18446744073709551615");
  check("--samples 2 --seed 18446744073709551616",
        "--seed 18446744073709551616: expected an integer");
  check("--samples 2 --seed 1.5", "--seed 1.5: expected an integer");
  const Outcome c = Sim("sweep --collect out --samples 3", root);
  CHECK(c.exit_code == 2);
  CHECK_THAT(c.output, Contains("--collect DIR takes no scenario"));
}

TEST_CASE("sweep --grid x --samples: the same draws per grid point, statistics per grid point",
          "[sweep][montecarlo][e2e]") {
  const fs::path root = FreshDir("grid_samples");
  const Outcome o = Sim("sweep " + kAcrobot +
                            " --grid simulation.t_end=0.1,0.2 --samples 2 --seed 4"
                            " --vary 'plant.x0[0]=uniform(0.1,0.3)' -q -j 2 -o out",
                        root);
  INFO(o.output);
  REQUIRE(o.exit_code == 0);
  const Csv csv = ReadCsv(root / "out" / "sweep.csv");
  REQUIRE(csv.rows.size() == 4);
  CHECK(std::vector<std::string>(csv.header.begin(), csv.header.begin() + 6) ==
        std::vector<std::string>{"point", "simulation.t_end", "sample", "plant.x0[0]",
                                 "simulation.seed", "status"});
  CHECK(csv.at(0, "point") == "p000_t_end-0.1_s000");
  CHECK(csv.at(3, "point") == "p003_t_end-0.2_s001");
  for (size_t r = 0; r < 2; ++r) {
    CHECK(csv.at(r, "plant.x0[0]") == csv.at(r + 2, "plant.x0[0]"));  // common random numbers
    CHECK(csv.at(r, "simulation.seed") == csv.at(r + 2, "simulation.seed"));
    CHECK(csv.at(r, "sample") == csv.at(r + 2, "sample"));
  }
  CHECK(csv.at(0, "plant.x0[0]") != csv.at(1, "plant.x0[0]"));
  std::ifstream in(root / "out" / "sweep.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["statistics"]["points"] == 4);
  const auto& by = j["statistics_by_grid_point"];
  REQUIRE(by.size() == 2);
  CHECK(by[0]["values"] == nlohmann::json{{"simulation.t_end", "0.1"}});
  CHECK(by[1]["values"] == nlohmann::json{{"simulation.t_end", "0.2"}});
  for (size_t g = 0; g < 2; ++g) {
    CHECK(by[g]["statistics"]["points"] == 2);
    const double w0 = std::strtod(csv.at(2 * g, "wall_s").c_str(), nullptr);
    const double w1 = std::strtod(csv.at(2 * g + 1, "wall_s").c_str(), nullptr);
    CHECK(by[g]["statistics"]["figures"]["wall_s"]["n"] == 2);
    CHECK(by[g]["statistics"]["figures"]["wall_s"]["max"].get<double>() == std::max(w0, w1));
    CHECK(by[g]["statistics"]["figures"]["wall_s"]["mean"].get<double>() == Approx((w0 + w1) / 2));
  }
}
