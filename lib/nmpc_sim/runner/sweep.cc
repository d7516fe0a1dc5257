#include "nmpc_sim/runner/sweep.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "nmpc_sim/io/result_writers.h"

extern char** environ;

namespace nmpc {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

SweepGrid ParseSweepGrid(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument("--grid expects key.path=v1,v2,..., found '" + text + "'");
  SweepGrid g;
  g.path = text.substr(0, eq);
  std::stringstream ss(text.substr(eq + 1));
  for (std::string v; std::getline(ss, v, ',');) {
    if (v.empty()) throw std::invalid_argument("--grid " + g.path + ": empty value in '" + text + "'");
    g.values.push_back(v);
  }
  return g;
}

namespace {

std::string Sanitize(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return out;
}

std::string LastKey(const std::string& path) {
  const auto dot = path.find_last_of('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

}  // namespace

SweepPlan MakeSweepPlan(const std::string& scenario_path, const std::string& output_dir,
                        const std::vector<SweepGrid>& grids,
                        const std::vector<ScenarioOverride>& base_overrides) {
  if (grids.empty()) throw std::invalid_argument("a sweep needs at least one --grid");
  SweepPlan plan{scenario_path, output_dir, grids, base_overrides, {}};
  size_t total = 1;
  for (const auto& g : grids) total *= g.values.size();
  if (total > 100000) throw std::invalid_argument(fmt::format("{} sweep points exceed the limit of 100000", total));
  std::vector<size_t> index(grids.size(), 0);
  for (size_t p = 0; p < total; ++p) {
    SweepPoint point;
    point.overrides = base_overrides;
    point.label = fmt::format("p{:03d}", p);
    for (size_t g = 0; g < grids.size(); ++g) {
      const std::string& v = grids[g].values[index[g]];
      point.values.push_back(v);
      point.overrides.push_back({grids[g].path, v});
      point.label += "_" + Sanitize(LastKey(grids[g].path)) + "-" + Sanitize(v);
    }
    // Validate up front: a sweep never starts with a bad point.
    try {
      LoadScenario(scenario_path, point.overrides);
    } catch (const ScenarioError& e) {
      std::vector<ScenarioIssue> issues = e.issues();
      for (auto& i : issues) i.message += " [sweep point " + point.label + "]";
      throw ScenarioError(issues);
    }
    plan.points.push_back(point);
    for (size_t g = grids.size(); g-- > 0;) {
      if (++index[g] < grids[g].values.size()) break;
      index[g] = 0;
    }
  }
  return plan;
}

std::vector<std::string> PointCommand(const std::string& executable, const SweepPlan& plan,
                                      const SweepPoint& point) {
  std::vector<std::string> argv = {executable, "run", plan.scenario_path, "-q", "-o",
                                   (fs::path(plan.output_dir) / point.label).string()};
  for (const auto& o : point.overrides) {
    argv.push_back("--set");
    argv.push_back(o.path + "=" + o.value);
  }
  return argv;
}

std::string ShellJoin(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    bool plain = !a.empty();
    for (char c : a)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || std::string("-_./=:,+").find(c) != std::string::npos))
        plain = false;
    if (plain) {
      out += a;
    } else {
      out += '\'';
      for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
      out += '\'';
    }
  }
  return out;
}

void WriteSweepPlanFile(const SweepPlan& plan) {
  Json j;
  j["scenario"] = plan.scenario_path;
  j["grids"] = Json::array();
  for (const auto& g : plan.grids) j["grids"].push_back({{"path", g.path}, {"values", g.values}});
  j["points"] = Json::array();
  for (const auto& p : plan.points) j["points"].push_back({{"label", p.label}, {"values", p.values}});
  fs::create_directories(plan.output_dir);
  const fs::path tmp = fs::path(plan.output_dir) / ".sweep.json.tmp";
  std::ofstream(tmp) << j.dump(2) << "\n";
  fs::rename(tmp, fs::path(plan.output_dir) / "sweep.json");
}

int RunSweep(const std::string& executable, const SweepPlan& plan, int jobs,
             const std::function<void(const SweepProgress&)>& progress) {
  WriteSweepPlanFile(plan);
  const fs::path logs = fs::path(plan.output_dir) / "logs";
  fs::create_directories(logs);
  std::map<pid_t, size_t> running;
  size_t next = 0;
  SweepProgress state{0, static_cast<int>(plan.points.size()), 0};
  std::vector<int> exit_codes(plan.points.size(), -1);
  while (next < plan.points.size() || !running.empty()) {
    while (next < plan.points.size() && static_cast<int>(running.size()) < std::max(1, jobs)) {
      const SweepPoint& point = plan.points[next];
      const std::vector<std::string> argv_s = PointCommand(executable, plan, point);
      std::vector<char*> argv;
      for (const auto& a : argv_s) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      const std::string log = (logs / (point.label + ".log")).string();
      posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
      pid_t pid = 0;
      const int rc = posix_spawn(&pid, executable.c_str(), &actions, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&actions);
      if (rc != 0) throw std::runtime_error(fmt::format("cannot start '{}': {}", executable, std::strerror(rc)));
      running[pid] = next++;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    auto it = running.find(pid);
    if (it == running.end()) continue;
    exit_codes[it->second] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (exit_codes[it->second] != 0) ++state.failed;
    ++state.done;
    running.erase(it);
    if (progress) progress(state);
  }
  // Record exit codes beside the plan for the collector.
  Json codes = Json::object();
  for (size_t i = 0; i < plan.points.size(); ++i) codes[plan.points[i].label] = exit_codes[i];
  std::ofstream(fs::path(plan.output_dir) / "logs" / "exit_codes.json") << codes.dump(2) << "\n";
  CollectSweep(plan.output_dir);
  return state.failed;
}

int CollectSweep(const std::string& output_dir) {
  const fs::path dir(output_dir);
  std::ifstream plan_in(dir / "sweep.json");
  if (!plan_in) throw std::runtime_error(output_dir + ": no sweep.json (not a sweep directory)");
  const Json plan = Json::parse(plan_in);
  Json codes = Json::object();
  if (std::ifstream codes_in(dir / "logs" / "exit_codes.json"); codes_in) codes = Json::parse(codes_in);
  std::string csv = "point";
  for (const auto& g : plan["grids"]) csv += "," + g["path"].get<std::string>();
  csv += ",status,exit_code,samples,solves,failures,solve_median_s,solve_p95_s,iterations_mean,"
         "tracking_rmse,wall_s\n";
  int rows = 0;
  for (const auto& p : plan["points"]) {
    const std::string label = p["label"];
    csv += label;
    for (const auto& v : p["values"]) csv += "," + v.get<std::string>();
    std::ifstream in(dir / label / "summary.json");
    const std::string code = codes.contains(label) ? std::to_string(codes[label].get<int>()) : "";
    if (!in) {
      csv += ",missing," + code + ",,,,,,,,\n";
      ++rows;
      continue;
    }
    const Json s = Json::parse(in);
    auto num = [](const Json& j) { return j.is_number() ? FormatNumber(j.get<double>()) : std::string(); };
    csv += "," + s.value("status", std::string("unknown")) + "," + code + "," + num(s["samples"]);
    if (s.contains("solves")) {
      const Json& so = s["solves"];
      csv += "," + num(so["count"]) + "," + num(so["failures"]) + "," + num(so["solve_wall_s"]["median"]) +
             "," + num(so["solve_wall_s"]["p95"]) + "," + num(so["iterations"]["mean"]);
    } else {
      csv += ",,,,,";
    }
    std::string rmse;
    if (s.contains("tracking_rmse")) {
      const Json& r = s["tracking_rmse"];
      if (r.contains("position")) {
        rmse = num(r["position"]);
      } else {
        double sum = 0.0;
        int n = 0;
        for (const auto& [k, v] : r.items()) {
          sum += v.get<double>() * v.get<double>();
          ++n;
        }
        if (n) rmse = FormatNumber(std::sqrt(sum / n));
      }
    }
    csv += "," + rmse + "," + num(s["wall_s"]) + "\n";
    ++rows;
  }
  const fs::path tmp = dir / ".sweep.csv.tmp";
  std::ofstream(tmp, std::ios::binary) << csv;
  fs::rename(tmp, dir / "sweep.csv");
  return rows;
}

}  // namespace nmpc
