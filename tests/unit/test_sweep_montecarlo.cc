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
  const std::string cmd =
      "cd '" + cwd.string() + "' && " + NMPC_SIM_BINARY + " " + args + " > '" + log.string() + "' 2>&1";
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

TEST_CASE("--vary: normal(mean, std) and uniform(a, b) over a key path", "[sweep][montecarlo]") {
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
  // Degenerate distributions are constants, not errors.
  CHECK_NOTHROW(nmpc::ParseSweepVary("a.b=normal(1, 0)"));
  CHECK_NOTHROW(nmpc::ParseSweepVary("a.b=uniform(1, 1)"));
}

TEST_CASE("--vary: malformed distributions are errors naming the argument", "[sweep][montecarlo]") {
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
  CHECK(message("a.b=normal()") == "--vary 'a.b=normal()': expected normal(mean, std), found 0 arguments");
  CHECK(message("a.b=normal(2,-0.1)") == "--vary 'a.b=normal(2,-0.1)': the standard deviation -0.1 must be >= 0");
  CHECK(message("a.b=uniform(1,0)") == "--vary 'a.b=uniform(1,0)': uniform(a, b) needs b >= a, found a = 1, b = 0");
  CHECK(message("a.b=gauss(1,2)") ==
        "--vary 'a.b=gauss(1,2)': unknown distribution 'gauss' (expected KEY=normal(mean, std) or "
        "KEY=uniform(a, b))");
  CHECK(message("a.b=normal(1,x)") == "--vary 'a.b=normal(1,x)': expected normal(mean, std) with finite numbers, found 'x'");
  CHECK_THAT(message("a.b=normal(nan,1)"), Contains("with finite numbers, found 'nan'"));
  CHECK_THAT(message("a.b=normal(1e999,1)"), Contains("with finite numbers, found '1e999'"));
  CHECK_THAT(message("a.b=normal(0x10,1)"), Contains("found '0x10'"));
  CHECK_THAT(message("a.b=normal(1,2"), Contains("expected KEY=normal(mean, std) or KEY=uniform(a, b)"));
  CHECK_THAT(message("a.b"), Contains("--vary 'a.b': expected KEY="));
  CHECK_THAT(message("=normal(1,2)"), Contains("expected KEY="));
  CHECK_THAT(message("a..b=normal(1,2)"), Contains("malformed key path 'a..b'"));
}

// ------------------------------------------------------------------ draws

TEST_CASE("--vary draws: per (seed, sample, key), inside their range, with their moments",
          "[sweep][montecarlo]") {
  const nmpc::SweepVary n = nmpc::ParseSweepVary("plant.params.m=normal(2,0.1)");
  const nmpc::SweepVary u = nmpc::ParseSweepVary("plant.x0[0]=uniform(-0.5,0.5)");
  // The stream is the documented one.
  CHECK(nmpc::DrawSweepValue(n, 1, 7) == nmpc::RandomStream(1, "sample 7: plant.params.m").Normal(2, 0.1));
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
  // Degenerate distributions: the constant.
  CHECK(nmpc::DrawSweepValue(nmpc::ParseSweepVary("a.b=normal(1.5,0)"), 1, 0) == 1.5);
  CHECK(nmpc::DrawSweepValue(nmpc::ParseSweepVary("a.b=uniform(3,3)"), 1, 0) == 3.0);
}

TEST_CASE("ExactDecimal: the shortest text that reads back as the same double", "[sweep][montecarlo]") {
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
  const nmpc::SweepPlan fixed =
      nmpc::MakeSweepPlan(kAcrobot, "unused", {}, {nmpc::ParseOverride("simulation.seed=9")}, sampling);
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
  CHECK_THAT(plan_message({"plant.x0[0]=normal(0,0.1)"}, 2, {"plant.x0=[[0,0,0,0]]"}),
             Contains("--vary 'plant.x0[0]=normal(0,0.1)' and --grid plant.x0=[[0,0,0,0]] set the same key"));
  CHECK_THAT(plan_message({"plant.params.m1=normal(1,0.1)"}, 2, {}, {"plant.params.m1=2"}),
             Contains("and --set plant.params.m1=2 set the same key"));
  CHECK_THAT(plan_message({"simulation.seed=uniform(0,9)"}, 2), Contains("simulation.seed is derived"));
  CHECK_THAT(plan_message({}, 100001), Contains("--samples 100001: expected 1 to 100000"));
  CHECK_THAT(plan_message({}, 60000, {"simulation.t_end=1,2"}), Contains("more than 100000 sweep points"));
  // The centre or a uniform's end outside the valid range: refused up front.
  CHECK_THAT(plan_message({"plant.params.m1=uniform(-1,2)"}, 2),
             Contains("plant.params.m1:") && Contains("found -1") &&
                 Contains("(from --vary 'plant.params.m1=uniform(-1,2)', its low end -1"));
  CHECK_THAT(plan_message({"plant.params.m1=normal(-1,0.1)"}, 2), Contains("its centre -1"));
  // ... also when the issue is another key's (output rows at t_end = 15000 s, dt 0.01 s).
  CHECK_THAT(plan_message({"simulation.t_end=uniform(1,15000)"}, 2),
             Contains("output.dt") && Contains("[with --vary 'simulation.t_end=uniform(1,15000)' at its high end 15000"));
  // An integer key cannot take real draws.
  nmpc::SweepSampling n_sampling;
  n_sampling.samples = 2;
  n_sampling.varies = {nmpc::ParseSweepVary("controller.N=normal(5,1)")};
  const std::string pendulum = (kSource / "scenarios/pendulum_nmpc_dt.yaml").string();
  CHECK_THROWS_WITH(nmpc::MakeSweepPlan(pendulum, "unused", {}, {}, n_sampling),
                    "--vary 'controller.N=normal(5,1)': controller.N takes integers, and "
                    "normal/uniform draw real numbers: sweep it with --grid instead");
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
      CHECK_THAT(p.invalid, Contains("plant.params.m1") && Contains("drawn by --vary 'plant.params.m1=normal(0.1,0.1)'"));
    }
  }
  CHECK(invalid > 0);
  CHECK(invalid < 40);
}
