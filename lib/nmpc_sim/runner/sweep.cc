#include "nmpc_sim/runner/sweep.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <cerrno>
#include <csignal>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "nmpc_sim/io/atomic_output.h"
#include "nmpc_sim/io/result_writers.h"
#include "nmpc_sim/runner/sweep_statistics.h"

// NOLINTNEXTLINE(readability-redundant-declaration): POSIX has the program declare it.
extern char** environ;

namespace nmpc {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr std::size_t kMaxGridFileBytes = 1 << 20;

// A node as one-line YAML text that reads back as the same value.
std::string FlowText(const YAML::Node& node) {
  if (node.IsScalar() && node.Tag() == "?") return node.Scalar();  // plain scalar
  if (node.IsScalar() && node.Tag() == "!") {  // a quoted scalar stays a string ('yes', '5')
    std::string out = "'";
    for (char c : node.Scalar()) out += c == '\'' ? std::string("''") : std::string(1, c);
    return out + "'";
  }
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

void CheckYamlValue(const std::string& value, const std::string& argument) {
  if (value.find_first_not_of(" \t") == std::string::npos)
    throw std::invalid_argument("--grid " + argument + ": empty value");
  try {
    const YAML::Node n = YAML::Load(value);
    if (!n.IsDefined() || n.IsNull())
      throw std::invalid_argument("--grid " + argument + ": value '" + value +
                                  "' is null (give a value)");
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("--grid " + argument + ": value '" + value +
                                "' is not valid YAML (" + e.msg + ")");
  }
}

// The length of the leading flow collection of `text` ([...] or {...}, with
// quoted strings skipped), or npos if it is not closed.
std::string::size_type FlowEnd(const std::string& text) {
  int depth = 0;
  for (std::string::size_type i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\'' || c == '"') {
      for (++i; i < text.size(); ++i) {
        if (text[i] == c && !(c == '\'' && i + 1 < text.size() && text[i + 1] == '\'')) break;
        // A \-escape in a double-quoted string, or '' inside a single-quoted one.
        if ((c == '"' && text[i] == '\\') || text[i] == c) ++i;
      }
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      if (--depth == 0) return i + 1;
    }
  }
  return std::string::npos;
}

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string::size_type begin = 0;
  for (;;) {
    const auto end = text.find(sep, begin);
    out.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) return out;
    begin = end + 1;
  }
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::vector<std::string> ValuesOfSequence(const YAML::Node& seq, const std::string& where,
                                          const std::string& argument) {
  std::vector<std::string> out;
  for (const auto& element : seq) {
    if (element.IsNull())
      throw std::invalid_argument(fmt::format("--grid {}: {}:{}:{}: null value in the list",
                                              argument, where, element.Mark().line + 1,
                                              element.Mark().column + 1));
    out.push_back(FlowText(element));
  }
  if (out.empty())
    throw std::invalid_argument("--grid " + argument + ": " + where + ": empty list");
  return out;
}

// A decimal literal: value = mantissa * 10^-scale, exactly.
struct Decimal {
  long long mantissa = 0;
  int scale = 0;
  bool integer = true;  // written without '.' or an exponent
};

std::optional<Decimal> ParseDecimal(const std::string& text) {
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  std::string digits;
  int scale = 0;
  bool integer = true, any = false;
  for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i)
    digits += text[i], any = true;
  if (i < text.size() && text[i] == '.') {
    integer = false;
    for (++i; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i)
      digits += text[i], ++scale, any = true;
  }
  if (!any) return std::nullopt;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    integer = false;
    ++i;
    bool neg_exp = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) neg_exp = text[i++] == '-';
    std::string exp;
    for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i)
      exp += text[i];
    if (exp.empty() || exp.size() > 3) return std::nullopt;
    scale += neg_exp ? std::stoi(exp) : -std::stoi(exp);
  }
  if (i != text.size()) return std::nullopt;
  digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size()));
  if (digits.size() > 17 || scale > 17 || scale < -17)
    throw std::invalid_argument("'" + text + "' has too many digits for an exact range");
  Decimal d{digits.empty() ? 0 : std::stoll(digits), scale, integer};
  for (; d.scale < 0; ++d.scale) {
    if (std::abs(d.mantissa) > std::numeric_limits<long long>::max() / 10)
      throw std::invalid_argument("'" + text + "' is too large for an exact range");
    d.mantissa *= 10;
  }
  if (negative) d.mantissa = -d.mantissa;
  return d;
}

// Rescales to `scale` (>= d.scale); throws on overflow.
long long Rescale(const Decimal& d, int scale, const std::string& what) {
  __int128 m = d.mantissa;
  for (int s = d.scale; s < scale; ++s) m *= 10;
  if (m > std::numeric_limits<long long>::max() / 4 ||
      m < -std::numeric_limits<long long>::max() / 4)
    throw std::invalid_argument(what + ": too many digits for an exact range");
  return static_cast<long long>(m);
}

std::string DecimalText(long long m, int scale, bool integer) {
  const bool negative = m < 0;
  std::string digits = std::to_string(negative ? -m : m);  // |m| < max/4 (Rescale)
  if (scale > 0) {
    if (static_cast<int>(digits.size()) <= scale) digits.insert(0, scale + 1 - digits.size(), '0');
    digits.insert(digits.size() - scale, ".");
    while (digits.back() == '0' && digits[digits.size() - 2] != '.') digits.pop_back();
  } else if (!integer) {
    digits += ".0";
  }
  return (negative ? "-" : "") + digits;
}

// One CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string LastKey(const std::string& path) {
  const auto dot = path.find_last_of('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

// A label part: safe in a file name, and short.
std::string Sanitize(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-';
    if (keep || out.empty() || out.back() != '_') out += keep ? c : '_';
  }
  if (out.size() > 24) out = out.substr(0, 24);
  return out;
}

// Two key paths touch the same value: equal, or one is inside the other.
bool Overlap(const std::string& a, const std::string& b) {
  const auto inside = [](const std::string& outer, const std::string& inner) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
           (inner[outer.size()] == '.' || inner[outer.size()] == '[');
  };
  return a == b || inside(a, b) || inside(b, a);
}

std::string Absolute(const std::string& path) {
  return fs::absolute(path).lexically_normal().string();
}

Json PlanJson(const SweepPlan& plan) {
  Json j;
  j["nmpc_sim_version"] = NMPC_SIM_VERSION;
  j["scenario"] = Absolute(plan.scenario_path);
  j["grids"] = Json::array();
  for (const auto& g : plan.grids)
    j["grids"].push_back({{"path", g.path}, {"argument", g.argument}, {"values", g.values}});
  j["set"] = Json::array();
  for (const auto& o : plan.base_overrides) j["set"].push_back(o.path + "=" + o.value);
  if (plan.sampling.samples > 0) {
    Json varies = Json::array();
    for (const auto& v : plan.sampling.varies)
      varies.push_back(
          {{"path", v.path}, {"argument", v.argument}, {"distribution", v.DistributionText()}});
    const bool derived = std::any_of(plan.points.begin(), plan.points.end(),
                                     [](const SweepPoint& p) { return !p.seed.empty(); });
    j["sampling"] = {
        {"samples", plan.sampling.samples},
        {"seed", plan.sampling.seed},
        {"varies", varies},
        {"draws",
         "sample i of KEY: the first number of RandomStream(seed, \"sample <i>: "
         "<KEY>\")"},
        {"simulation_seed", derived ? "derived: the top 31 bits of the first output of "
                                      "RandomStream(seed, \"sample <i>: simulation.seed\")"
                                    : "given by --set or --grid"}};
  }
  j["points"] = Json::array();
  for (const auto& p : plan.points) {
    Json point = {{"label", p.label}, {"values", p.values}};
    if (p.sample >= 0) {
      point["sample"] = p.sample;
      point["drawn"] = p.drawn;
      if (!p.seed.empty()) point["seed"] = p.seed;
      if (!p.invalid.empty()) point["invalid"] = p.invalid;
    }
    j["points"].push_back(point);
  }
  return j;
}

// "ok", "degraded" or "failed" from an exit code.
std::string ClassOfExitCode(int code) {
  return code == 0 ? "ok" : code == 3 ? "degraded" : "failed";
}

int Rank(const std::string& cls) { return cls == "ok" ? 0 : cls == "degraded" ? 1 : 2; }

void Count(SweepTally* tally, const std::string& cls) {
  if (cls == "ok") ++tally->ok;
  else if (cls == "degraded") ++tally->degraded;
  else ++tally->failed;
}

void WriteExitCode(const fs::path& logs, const std::string& label, int code) {
  const fs::path tmp = logs / ("." + label + ".exit_code.tmp");
  std::ofstream(tmp) << code << "\n";
  std::error_code ec;
  fs::rename(tmp, logs / (label + ".exit_code"), ec);
}

std::optional<int> ReadExitCode(const fs::path& logs, const std::string& label) {
  std::ifstream in(logs / (label + ".exit_code"));
  int code = 0;
  if (in >> code) return code;
  return std::nullopt;
}

// Waits until `child` has ended, through signals that interrupt the wait.
void WaitFor(pid_t child) {
  while (waitpid(child, nullptr, 0) < 0 && errno == EINTR) {
  }
}

// Writes dir/name through a temporary file and a rename.
void WriteFileAtomically(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path tmp = dir / ("." + name + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw std::runtime_error("cannot write '" + (dir / name).string() + "'");
    }
  }
  std::error_code ec;
  fs::rename(tmp, dir / name, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot write '" + (dir / name).string() + "': " + ec.message());
  }
}

// Replacing the sweep directory must not delete what the sweep reads: the
// scenario and the @FILE of a grid must lie outside it.
void CheckInputsOutside(const SweepPlan& plan) {
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(fs::absolute(plan.output_dir), ec);
  if (ec || !fs::exists(dir, ec)) return;
  auto check = [&](const std::string& file, const std::string& what) {
    const fs::path f = fs::weakly_canonical(fs::absolute(file), ec);
    if (!ec && std::mismatch(dir.begin(), dir.end(), f.begin(), f.end()).first == dir.end())
      throw std::invalid_argument(what + " '" + file + "' lies inside the sweep directory '" +
                                  plan.output_dir +
                                  "', which the sweep replaces: move it out first");
  };
  check(plan.scenario_path, "the scenario");
  for (const auto& g : plan.grids)
    if (const auto eq = g.argument.find('='); eq != std::string::npos && g.argument[eq + 1] == '@')
      check(g.argument.substr(eq + 2), "the values file of --grid " + g.argument + ",");
}

// A point whose drawn values failed validation: its messages as its log,
// exit code 2 (bad input), as if it had been run.
void WriteInvalidPoint(const fs::path& logs, const SweepPoint& point) {
  std::ofstream(logs / (point.label + ".log"))
      << point.invalid << "\nnot run: the drawn values are not a valid scenario\n";
  WriteExitCode(logs, point.label, 2);
}

// True if `path` holds nothing but lines of the form PointJobLine writes.
bool LooksLikeJobsFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(path, ec)) || fs::file_size(path, ec) > (64u << 20))
    return false;
  std::ifstream in(path, std::ios::binary);
  int lines = 0;
  for (std::string line; std::getline(in, line); ++lines)
    if (line.rfind("sh -c '", 0) != 0 || line.find(" run ") == std::string::npos) return false;
  return lines > 0;
}

}  // namespace

std::vector<std::string> ExpandRange(const std::string& start, const std::string& step,
                                     const std::string& stop, const std::string& what,
                                     std::size_t max_points) {
  const auto a = ParseDecimal(start), h = ParseDecimal(step), b = ParseDecimal(stop);
  if (!a || !h || !b)
    throw std::invalid_argument(what + ": a range is start:step:stop, three numbers");
  const int scale = std::max({a->scale, h->scale, b->scale});
  const bool integer = a->integer && h->integer && b->integer;
  const long long m0 = Rescale(*a, scale, what), dm = Rescale(*h, scale, what),
                  m1 = Rescale(*b, scale, what);
  if (dm == 0) throw std::invalid_argument(what + ": the step of a range must not be 0");
  if ((m1 - m0 > 0 && dm < 0) || (m1 - m0 < 0 && dm > 0))
    throw std::invalid_argument(what + ": the step " + step + " points away from the stop " + stop);
  const unsigned long long count = static_cast<unsigned long long>((m1 - m0) / dm) + 1;
  if (count > max_points)
    throw std::invalid_argument(fmt::format(
        "{}: the range has {} values, more than the limit of {}", what, count, max_points));
  std::vector<std::string> out;
  for (unsigned long long k = 0; k < count; ++k)
    out.push_back(DecimalText(m0 + static_cast<long long>(k) * dm, scale, integer));
  return out;
}

namespace {

SweepGrid ParseSweepGridUnchecked(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument(
        "--grid expects key.path=VALUES (v1,v2,... or start:step:stop or "
        "@file.yaml), found '" +
        text + "'");
  SweepGrid g;
  g.argument = text;
  // The key path follows --set's rules.
  try {
    g.path = ParseOverride(text.substr(0, eq) + "=0").path;
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("--grid " + text + ": malformed key path '" + text.substr(0, eq) +
                                "'");
  }
  const std::string values = text.substr(eq + 1);
  if (values.front() == '@') {
    const std::string file = values.substr(1);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw std::invalid_argument("--grid " + text + ": '" + file + "' is not a readable file");
    if (fs::file_size(file, ec) > kMaxGridFileBytes)
      throw std::invalid_argument(
          fmt::format("--grid {}: '{}' is larger than {} bytes", text, file, kMaxGridFileBytes));
    YAML::Node root;
    try {
      root = YAML::LoadFile(file);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument(fmt::format("--grid {}: {}:{}:{}: {}", text, file,
                                              e.mark.line + 1, e.mark.column + 1, e.msg));
    }
    if (!root.IsSequence())
      throw std::invalid_argument("--grid " + text + ": " + file +
                                  " must hold a YAML list of values (- 5, - 10, ...)");
    g.values = ValuesOfSequence(root, file, text);
  } else if (values.find(';') != std::string::npos) {
    for (const auto& v : Split(values, ';')) {
      CheckYamlValue(v, text);
      g.values.push_back(Trim(v));
    }
  } else if (values.front() == '[') {
    if (const auto end = FlowEnd(values);
        end != std::string::npos && !Trim(values.substr(end)).empty())
      throw std::invalid_argument("--grid " + text +
                                  ": values that are lists or maps are separated by ';' "
                                  "(e.g. plant.x0=[1,0];[0.5,0]) or given as one list of lists "
                                  "([[1,0],[0.5,0]]), not ','");
    YAML::Node seq;
    try {
      seq = YAML::Load(values);
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("--grid " + text + ": '" + values + "' is not a YAML list (" +
                                  e.msg + "); separate list values with ';'");
    }
    if (!seq.IsSequence())
      throw std::invalid_argument("--grid " + text + ": '" + values + "' is not a YAML list");
    g.values = ValuesOfSequence(seq, "the list", text);
  } else if (const auto parts = Split(values, ':');
             parts.size() == 3 && ParseDecimal(parts[0]) && ParseDecimal(parts[2])) {
    g.values = ExpandRange(parts[0], parts[1], parts[2], "--grid " + text);
  } else {
    if (values.find_first_of("[{") != std::string::npos)
      throw std::invalid_argument("--grid " + text +
                                  ": values that are lists or maps are separated by ';' "
                                  "(e.g. plant.x0=[1,0];[0.5,0]), not ','");
    for (const auto& v : Split(values, ',')) {
      CheckYamlValue(v, text);
      g.values.push_back(Trim(v));
    }
  }
  return g;
}

}  // namespace

SweepGrid ParseSweepGrid(const std::string& text) {
  try {
    return ParseSweepGridUnchecked(text);
  } catch (const std::invalid_argument& e) {
    // Every message names the argument it came from.
    if (std::string(e.what()).rfind("--grid", 0) == 0) throw;
    throw std::invalid_argument("--grid " + text + ": " + e.what());
  }
}

namespace {

// "(from --set KEY=VALUE)" in the issues of a point, said as where the value
// came from (a --grid, a --vary draw); `suffix` is added to every issue.
struct Origin {
  std::string path, value, text;
};

std::vector<ScenarioIssue> Attributed(std::vector<ScenarioIssue> issues,
                                      const std::vector<Origin>& origins,
                                      const std::string& suffix) {
  for (auto& i : issues) {
    for (const auto& o : origins) {
      const std::string from = "(from --set " + o.path + "=" + o.value + ")";
      if (const auto at = i.message.find(from); at != std::string::npos) {
        i.message.replace(at, from.size(), "(" + o.text + ")");
        if (i.message.rfind("--set: ", 0) == 0) i.message.erase(0, 7);
      }
    }
    i.message += suffix;
  }
  return issues;
}

// How a distribution's Centre() is named in messages.
std::string CentreWord(const SweepVary& v) {
  return v.kind == SweepVary::Kind::kChoice ? "its first value" : "its centre";
}

// The issues of the scenario with `overrides`, none if it is valid.
std::vector<ScenarioIssue> IssuesOf(const std::string& scenario_path,
                                    const std::vector<ScenarioOverride>& overrides) {
  try {
    LoadScenario(scenario_path, overrides);
  } catch (const ScenarioError& e) {
    return e.issues();
  }
  return {};
}

}  // namespace

SweepPlan MakeSweepPlan(const std::string& scenario_path, const std::string& output_dir,
                        const std::vector<SweepGrid>& grids,
                        const std::vector<ScenarioOverride>& base_overrides) {
  return MakeSweepPlan(scenario_path, output_dir, grids, base_overrides, SweepSampling{});
}

SweepPlan MakeSweepPlan(const std::string& scenario_path, const std::string& output_dir,
                        const std::vector<SweepGrid>& grids,
                        const std::vector<ScenarioOverride>& base_overrides,
                        const SweepSampling& sampling) {
  const bool sampled = sampling.samples > 0;
  if (!sampled && !sampling.varies.empty())
    throw std::invalid_argument("--vary '" + sampling.varies.front().argument +
                                "' needs --samples N (how many points to draw)");
  if (grids.empty() && !sampled)
    throw std::invalid_argument("a sweep needs at least one --grid, or --samples");
  if (sampling.samples < 0 || sampling.samples > 100000)
    throw std::invalid_argument(
        fmt::format("--samples {}: expected 1 to 100000", sampling.samples));
  for (size_t a = 0; a < grids.size(); ++a) {
    for (size_t b = a + 1; b < grids.size(); ++b)
      if (Overlap(grids[a].path, grids[b].path))
        throw std::invalid_argument("--grid " + grids[a].argument + " and --grid " +
                                    grids[b].argument + " sweep the same key");
    for (const auto& o : base_overrides)
      if (Overlap(grids[a].path, o.path))
        throw std::invalid_argument("--grid " + grids[a].argument + " and --set " + o.path + "=" +
                                    o.value + " set the same key");
  }
  const std::string kSeedKey = "simulation.seed";
  for (size_t a = 0; a < sampling.varies.size(); ++a) {
    const SweepVary& v = sampling.varies[a];
    const std::string arg = "--vary '" + v.argument + "'";
    if (Overlap(v.path, kSeedKey))
      throw std::invalid_argument(arg +
                                  ": simulation.seed is derived per sample from --seed; "
                                  "fix it for every point with --set simulation.seed=N instead");
    for (size_t b = a + 1; b < sampling.varies.size(); ++b)
      if (Overlap(v.path, sampling.varies[b].path))
        throw std::invalid_argument(arg + " and --vary '" + sampling.varies[b].argument +
                                    "' vary the same key");
    for (const auto& g : grids)
      if (Overlap(v.path, g.path))
        throw std::invalid_argument(arg + " and --grid " + g.argument + " set the same key");
    for (const auto& o : base_overrides)
      if (Overlap(v.path, o.path))
        throw std::invalid_argument(arg + " and --set " + o.path + "=" + o.value +
                                    " set the same key");
  }
  // The seed is derived unless the user gives it.
  bool seed_given = false;
  for (const auto& g : grids) seed_given = seed_given || Overlap(g.path, kSeedKey);
  for (const auto& o : base_overrides) seed_given = seed_given || Overlap(o.path, kSeedKey);
  const bool derive_seed = sampled && !seed_given;

  SweepPlan plan{scenario_path, output_dir, grids, base_overrides, {}, sampling};
  size_t grid_points = 1;
  for (const auto& g : grids) {
    grid_points *= g.values.size();
    if (grid_points > 100000)
      throw std::invalid_argument("the grids make more than 100000 sweep points");
  }
  const size_t per_grid_point = sampled ? static_cast<size_t>(sampling.samples) : 1;
  if (grid_points * per_grid_point > 100000)
    throw std::invalid_argument(
        fmt::format("{} grid points x {} samples make more than 100000 sweep points", grid_points,
                    per_grid_point));

  std::vector<size_t> index(grids.size(), 0);
  for (size_t p = 0; p < grid_points; ++p) {
    SweepPoint base;
    base.overrides = base_overrides;
    std::string grid_label;
    std::vector<Origin> origins;
    for (size_t g = 0; g < grids.size(); ++g) {
      const std::string& v = grids[g].values[index[g]];
      base.values.push_back(v);
      base.overrides.push_back({grids[g].path, v});
      grid_label += "_" + Sanitize(LastKey(grids[g].path)) + "-" + Sanitize(v);
      origins.push_back({grids[g].path, v, "from --grid " + grids[g].argument + ", value " + v});
    }
    const std::string grid_point_label = fmt::format("p{:03d}", p) + grid_label;
    // Validate up front: a sweep never starts with a bad point.
    if (!sampled) {
      base.label = grid_point_label;
      if (auto issues = IssuesOf(scenario_path, base.overrides); !issues.empty())
        throw ScenarioError(Attributed(issues, origins, " [sweep point " + base.label + "]"));
      plan.points.push_back(base);
    } else {
      // Each distribution at its centre (the others at theirs), and each
      // uniform at both ends: a distribution that leaves the valid range
      // from there is refused before anything runs.
      auto check = [&](size_t which, double value, const std::string& what) {
        std::vector<ScenarioOverride> o = base.overrides;
        std::vector<Origin> from = origins;
        for (size_t k = 0; k < sampling.varies.size(); ++k) {
          const SweepVary& v = sampling.varies[k];
          const std::string text = ExactDecimal(k == which ? value : v.Centre());
          o.push_back({v.path, text});
          from.push_back({v.path, text,
                          "from --vary '" + v.argument + "', " +
                              (k == which ? what : CentreWord(v)) + " " + text +
                              ": a distribution's centre, a uniform's ends and every choice must "
                              "be valid values"});
        }
        if (derive_seed) o.push_back({kSeedKey, std::to_string(SampleSeed(sampling.seed, 0))});
        if (auto issues = IssuesOf(scenario_path, o); !issues.empty()) {
          issues = Attributed(issues, from, "");
          // An issue of another key (output rows, a time window): say which
          // values of the distributions it was found at.
          std::string tried;
          for (size_t k = 0; k < sampling.varies.size(); ++k)
            tried += std::string(tried.empty() ? "" : ", ") + "--vary '" +
                     sampling.varies[k].argument + "' at " +
                     (k == which ? what : CentreWord(sampling.varies[k])) + " " +
                     ExactDecimal(k == which ? value : sampling.varies[k].Centre());
          for (auto& i : issues) {
            if (i.message.find("from --vary") == std::string::npos)
              i.message += " [with " + tried +
                           "; a distribution's centre, a uniform's ends "
                           "and every choice must be valid values]";
            if (!grids.empty()) i.message += " [grid point " + grid_point_label + "]";
          }
          throw ScenarioError(issues);
        }
      };
      check(sampling.varies.size(), 0.0, "");
      // The distributions draw real numbers: a key that takes integers only
      // (controller.N) would make every point invalid.
      for (size_t k = 0; k < sampling.varies.size(); ++k) {
        if (sampling.varies[k].kind == SweepVary::Kind::kChoice) continue;  // values checked above
        std::vector<ScenarioOverride> o = base.overrides;
        for (size_t j = 0; j < sampling.varies.size(); ++j)
          o.push_back({sampling.varies[j].path,
                       ExactDecimal(sampling.varies[j].Centre() + (j == k ? 0.5 : 0.0))});
        if (derive_seed) o.push_back({kSeedKey, std::to_string(SampleSeed(sampling.seed, 0))});
        for (const auto& issue : IssuesOf(scenario_path, o))
          if (issue.path == sampling.varies[k].path &&
              issue.message.find("expected an integer") != std::string::npos)
            throw std::invalid_argument("--vary '" + sampling.varies[k].argument +
                                        "': " + sampling.varies[k].path +
                                        " takes integers, and normal/uniform draw real numbers: "
                                        "use choice(...) or --grid instead");
      }
      for (size_t k = 0; k < sampling.varies.size(); ++k) {
        if (sampling.varies[k].kind == SweepVary::Kind::kUniform) {
          check(k, sampling.varies[k].p1, "its low end");
          check(k, sampling.varies[k].p2, "its high end");
        }
        if (sampling.varies[k].kind == SweepVary::Kind::kChoice)  // every listed value
          for (size_t c = 1; c < sampling.varies[k].choices.size(); ++c)
            check(k, sampling.varies[k].choices[c], fmt::format("its value {}", c + 1));
      }
      for (size_t i = 0; i < per_grid_point; ++i) {
        SweepPoint point = base;
        point.sample = static_cast<int>(i);
        point.label = grids.empty()
                          ? fmt::format("p{:03d}", i)
                          : fmt::format("p{:03d}{}_s{:03d}", p * per_grid_point + i, grid_label, i);
        std::vector<Origin> from = origins;
        for (const auto& v : sampling.varies) {
          const std::string text = ExactDecimal(DrawSweepValue(v, sampling.seed, i));
          point.drawn.push_back(text);
          point.overrides.push_back({v.path, text});
          from.push_back({v.path, text, "drawn by --vary '" + v.argument + "': " + text});
        }
        if (derive_seed) {
          point.seed = std::to_string(SampleSeed(sampling.seed, i));
          point.overrides.push_back({kSeedKey, point.seed});
        }
        // A draw outside the valid range (a normal's tail): recorded, not run.
        if (auto issues = IssuesOf(scenario_path, point.overrides); !issues.empty()) {
          for (const auto& issue : Attributed(issues, from, "")) {
            if (!point.invalid.empty()) point.invalid += "\n";
            point.invalid += issue.ToString();
          }
        }
        plan.points.push_back(point);
      }
    }
    for (size_t g = grids.size(); g-- > 0;) {
      if (++index[g] < grids[g].values.size()) break;
      index[g] = 0;
    }
  }
  return plan;
}

std::vector<std::string> PointCommand(const std::string& executable, const SweepPlan& plan,
                                      const SweepPoint& point, const std::string& root) {
  // --force: a rerun of an emitted job replaces that point's own results.
  std::vector<std::string> argv = {Absolute(executable),
                                   "run",
                                   Absolute(plan.scenario_path),
                                   "-q",
                                   "--force",
                                   "-o",
                                   Absolute((fs::path(root) / point.label).string())};
  for (const auto& o : point.overrides) {
    argv.push_back("--set");
    argv.push_back(o.path + "=" + o.value);
  }
  return argv;
}

std::string PointJobLine(const std::string& executable, const SweepPlan& plan,
                         const SweepPoint& point) {
  const fs::path logs = fs::path(Absolute(plan.output_dir)) / "logs";
  const std::string script =
      ShellJoin(PointCommand(executable, plan, point, plan.output_dir)) + " >" +
      ShellJoin({(logs / (point.label + ".log")).string()}) + " 2>&1; rc=$?; echo $rc >" +
      ShellJoin({(logs / (point.label + ".exit_code")).string()}) + "; exit $rc";
  return ShellJoin({"sh", "-c", script});
}

std::string ShellJoin(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    bool plain = !a.empty();
    for (char c : a)
      if (!(std::isalnum(static_cast<unsigned char>(c)) ||
            std::string("-_./=:,+").find(c) != std::string::npos))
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

int SweepExitCode(const SweepTally& tally, bool allow_degraded) {
  if (tally.failed > 0) return 1;
  return tally.degraded > 0 && !allow_degraded ? 3 : 0;
}

std::string SweepTallyText(const SweepTally& t) {
  std::string out = fmt::format("{} point{}: {} ok, {} degraded, {} failed", t.points,
                                t.points == 1 ? "" : "s", t.ok, t.degraded, t.failed);
  if (t.missing) out += fmt::format(" ({} missing)", t.missing);
  if (t.invalid) out += fmt::format(" ({} invalid)", t.invalid);
  return out;
}

SweepTally RunSweep(const std::string& executable, const SweepPlan& plan, int jobs, bool force,
                    const std::function<void(const SweepProgress&)>& progress,
                    const std::function<bool()>& stop_requested) {
  AtomicOutputDirectory out(plan.output_dir, force, SweepMarker());  // refuses first
  CheckInputsOutside(plan);
  out.WriteFile("sweep.json", PlanJson(plan).dump(2) + "\n");
  const fs::path logs = fs::path(out.staging()) / "logs";
  fs::create_directory(logs);
  std::map<pid_t, size_t> running;
  size_t next = 0;
  SweepProgress state;
  state.total = static_cast<int>(plan.points.size());
  // Interrupted: end the running points, and leave nothing behind (the
  // staging folder goes with `out`; the target is as it was).
  auto stop_if_requested = [&] {
    if (!stop_requested || !stop_requested()) return;
    for (const auto& [child, unused] : running) kill(child, SIGTERM);
    for (const auto& [child, unused] : running) WaitFor(child);
    throw SweepInterrupted(fmt::format("interrupted after {} of {} points; '{}' is as it was",
                                       state.done, state.total, plan.output_dir));
  };
  while (next < plan.points.size() || !running.empty()) {
    stop_if_requested();
    while (next < plan.points.size() && static_cast<int>(running.size()) < std::max(1, jobs)) {
      const SweepPoint& point = plan.points[next];
      if (!point.invalid.empty()) {  // a draw outside the valid range: recorded, not run
        WriteInvalidPoint(logs, point);
        ++state.failed;
        ++state.done;
        ++next;
        if (progress) progress(state);
        continue;
      }
      const std::vector<std::string> argv_s = PointCommand(executable, plan, point, out.staging());
      std::vector<char*> argv;
      argv.reserve(argv_s.size() + 1);
      for (const auto& a : argv_s) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      const std::string log = (logs / (point.label + ".log")).string();
      posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                       0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
      pid_t pid = 0;
      const int rc = posix_spawn(&pid, argv_s[0].c_str(), &actions, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&actions);
      if (rc != 0) {
        for (const auto& [child, unused] : running) WaitFor(child);
        throw std::runtime_error(
            fmt::format("cannot start '{}': {}", executable, std::strerror(rc)));
      }
      running[pid] = next++;
    }
    if (running.empty()) continue;  // only invalid points were left
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;  // a signal: stop_if_requested decides
      break;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    WriteExitCode(logs, plan.points[it->second].label, code);
    const std::string cls = ClassOfExitCode(code);
    ++(cls == "ok" ? state.ok : cls == "degraded" ? state.degraded : state.failed);
    ++state.done;
    running.erase(it);
    if (progress) progress(state);
  }
  // The points have run: whatever goes wrong now, their results are kept.
  try {
    const SweepTally tally = CollectSweep(out.staging());
    out.Commit();
    return tally;
  } catch (const std::exception& e) {
    out.Keep();
    throw SweepNotPlaced(std::string(e.what()) + "; the sweep's results are kept in '" +
                         out.staging() + "'");
  }
}

void EmitSweepJobs(const std::string& executable, const SweepPlan& plan, bool force,
                   const std::string& jobs_file) {
  std::error_code ec;
  const fs::path jobs = fs::absolute(jobs_file).lexically_normal();
  if (jobs_file.empty() || jobs.filename().empty() || jobs.filename() == "." ||
      jobs.filename() == "..")
    throw std::invalid_argument("--emit-jobs '" + jobs_file + "': name a file");
  if (fs::exists(fs::symlink_status(jobs, ec))) {
    if (!force)
      throw std::runtime_error("--emit-jobs: '" + jobs_file +
                               "' exists (use --force to replace a jobs file nmpc-sim wrote)");
    if (!LooksLikeJobsFile(jobs))
      throw std::runtime_error("--emit-jobs: '" + jobs_file +
                               "' is not a jobs file nmpc-sim wrote; --force replaces only those: "
                               "remove it yourself or choose another name");
  }
  const fs::path dir = fs::weakly_canonical(fs::absolute(plan.output_dir), ec);
  const fs::path jobs_parent = fs::weakly_canonical(jobs.parent_path(), ec);
  const bool inside = jobs_parent == dir;
  if (!inside &&
      std::mismatch(dir.begin(), dir.end(), jobs_parent.begin(), jobs_parent.end()).first ==
          dir.end())
    throw std::invalid_argument("--emit-jobs '" + jobs_file +
                                "': put the jobs file in the sweep directory itself or outside it");
  const std::string name = jobs.filename().string();
  if (inside && (name == "sweep.json" || name == "sweep.csv" || name == "logs" ||
                 std::any_of(plan.points.begin(), plan.points.end(),
                             [&](const SweepPoint& p) { return p.label == name; })))
    throw std::invalid_argument("--emit-jobs '" + jobs_file + "': that name is the sweep's own");
  std::string lines;
  for (const auto& p : plan.points)
    if (p.invalid.empty()) lines += PointJobLine(executable, plan, p) + "\n";

  AtomicOutputDirectory out(plan.output_dir, force, SweepMarker());
  CheckInputsOutside(plan);
  out.WriteFile("sweep.json", PlanJson(plan).dump(2) + "\n");
  fs::create_directory(fs::path(out.staging()) / "logs", ec);
  if (ec) throw std::runtime_error("cannot create the logs folder: " + ec.message());
  for (const auto& p : plan.points)
    if (!p.invalid.empty()) WriteInvalidPoint(fs::path(out.staging()) / "logs", p);
  if (inside) {
    out.WriteFile(name, lines);
    out.Commit();
    return;
  }
  const fs::path tmp = jobs.parent_path() / ("." + name + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << lines;
    f.close();
    if (!f) {
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write '" + tmp.string() + "'");
    }
  }
  try {
    out.Commit();
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, jobs, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write '" + jobs_file + "': " + ec.message());
  }
}

namespace {

// One figure's statistics as JSON (NaN as null).
Json StatisticsJson(const SampleStatistics& st, const std::string& unit) {
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(); };
  Json j;
  if (!unit.empty()) j["unit"] = unit;
  j["n"] = st.n;
  j["mean"] = num(st.mean);
  j["std"] = num(st.std);
  j["min"] = num(st.min);
  j["p5"] = num(st.p5);
  j["p50"] = num(st.p50);
  j["p95"] = num(st.p95);
  j["max"] = num(st.max);
  return j;
}

// sweep.json's statistics over the rows `which` of the table.
Json SweepStatistics(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& cells,
                     const std::vector<std::string>& classes, const std::vector<size_t>& which,
                     const Json& rmse_units) {
  int failed = 0, degraded = 0;
  for (size_t r : which) {
    if (Rank(classes[r]) == 2) ++failed;
    if (classes[r] == "degraded") ++degraded;
  }
  Json j;
  j["points"] = which.size();
  j["failed"] = failed;
  j["degraded"] = degraded;
  j["failure_rate"] = which.empty() ? Json() : Json(static_cast<double>(failed) / which.size());
  j["figures_over"] =
      "the points that completed (status ok or degraded) and have the figure; n says how many. "
      "std: sample standard deviation (n - 1); percentiles: linear interpolation between order "
      "statistics at p (n - 1) (type 7)";
  Json figures = Json::object();
  auto add = [&](const std::string& column, const std::string& unit, const std::string& meaning) {
    const auto it = std::find(header.begin(), header.end(), column);
    if (it == header.end()) return;
    const size_t c = static_cast<size_t>(it - header.begin());
    std::vector<double> values;
    bool any = false;
    for (size_t r : which) {
      any = any || !cells[r][c].empty();
      if (classes[r] != "ok" && classes[r] != "degraded") continue;
      if (cells[r][c].empty()) continue;
      const double v = std::strtod(cells[r][c].c_str(), nullptr);
      if (std::isfinite(v)) values.push_back(v);
    }
    if (!any) return;
    Json f = StatisticsJson(Describe(values), unit);
    f["of"] = meaning;
    figures[column] = f;
  };
  add("position_rmse_m", "m", "each point's tracking RMSE of the position against the reference");
  for (const auto& h : header)
    if (h.rfind("rmse_", 0) == 0)
      add(h, rmse_units.contains(h) ? rmse_units[h].get<std::string>() : std::string(),
          "each point's tracking RMSE of " + h.substr(5) + " against the reference");
  add("solve_median_s", "s", "each point's median NLP solve wall time");
  add("solve_max_s", "s", "each point's longest NLP solve wall time");
  add("solve_total_s", "s", "each point's total NLP solve wall time (all its solves)");
  add("wall_s", "s", "each point's run wall time");
  j["figures"] = figures;
  return j;
}

}  // namespace

SweepTally CollectSweep(const std::string& output_dir) {
  const fs::path dir(output_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error("'" + output_dir + "' is not a sweep directory (no such directory)");
  if (const std::string problem = MarkerProblem(output_dir, SweepMarker()); !problem.empty())
    throw std::runtime_error("'" + output_dir + "' is not a sweep directory (" + problem +
                             "): give the -o DIR of a sweep");
  Json plan;
  {
    std::ifstream plan_in(dir / "sweep.json", std::ios::binary);
    plan = Json::parse(plan_in, nullptr, false);
  }
  auto damaged = [&](const std::string& why) {
    return std::runtime_error("'" + (dir / "sweep.json").string() + "' is damaged: " + why);
  };
  if (!plan["grids"].is_array() || !plan["points"].is_array())
    throw damaged("no grids or points list");
  for (const auto& g : plan["grids"])
    if (!g.is_object() || !g.contains("path") || !g["path"].is_string())
      throw damaged("a grid has no path");
  // Sampling: the varied keys, and whether the seed is derived.
  const bool sampled = plan.contains("sampling");
  std::vector<std::string> varied;
  bool seed_column = false;
  if (sampled) {
    const Json& sm = plan["sampling"];
    if (!sm.is_object() || !sm["varies"].is_array()) throw damaged("sampling has no varies list");
    for (const auto& v : sm["varies"]) {
      if (!v.is_object() || !v.contains("path") || !v["path"].is_string())
        throw damaged("a varied key has no path");
      varied.push_back(v["path"]);
    }
    for (const auto& p : plan["points"])
      if (p.is_object() && p.contains("seed")) seed_column = true;
  }

  // Pass 1: every point's summary, exit code and class; the state names.
  struct Row {  // NOLINT(bugprone-exception-escape): the throw it sees is in nlohmann::json
    std::string label;
    std::vector<std::string> values;
    std::string sample, seed;
    std::vector<std::string> drawn;
    std::optional<int> code;
    Json summary;  // null when missing
    std::string cls;
  };
  std::vector<Row> rows;
  std::vector<std::string> states;
  Json units = Json::object();  // tracking_rmse_units of the points
  auto add_state = [&](const std::string& name) {
    if (std::find(states.begin(), states.end(), name) == states.end()) states.push_back(name);
  };
  auto text_of = [](const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); };
  SweepTally tally;
  for (const auto& p : plan["points"]) {
    if (!p.is_object() || !p.contains("label") || !p["label"].is_string() ||
        !p.contains("values") || !p["values"].is_array() ||
        p["values"].size() != plan["grids"].size())
      throw damaged("a point has no label or the wrong number of values");
    Row row;
    row.label = p["label"];
    if (row.label.empty() || row.label.find('/') != std::string::npos || row.label == "." ||
        row.label == "..")
      throw damaged("a point label is not a plain name");
    for (const auto& v : p["values"]) row.values.push_back(text_of(v));
    if (sampled) {
      if (!p.contains("sample") || !p["sample"].is_number_integer() || !p.contains("drawn") ||
          !p["drawn"].is_array() || p["drawn"].size() != varied.size())
        throw damaged("a point has no sample index or the wrong number of drawn values");
      row.sample = p["sample"].dump();
      for (const auto& v : p["drawn"]) row.drawn.push_back(text_of(v));
      if (p.contains("seed")) row.seed = text_of(p["seed"]);
    }
    ++tally.points;
    row.code = ReadExitCode(dir / "logs", row.label);
    {
      std::ifstream in(dir / row.label / "summary.json", std::ios::binary);
      if (in) row.summary = Json::parse(in, nullptr, false);
    }
    if (p.contains("invalid")) {  // drawn outside the valid range: never run
      row.summary = Json();
      row.cls = "invalid";
      ++tally.invalid;
      ++tally.failed;
    } else if (!row.summary.is_object()) {
      row.summary = Json();
      row.cls = "missing";
      ++tally.missing;
      ++tally.failed;
    } else {
      const Json& st = row.summary["status"];
      const std::string status = st.is_string() ? st.get<std::string>() : "";
      row.cls = status == "ok" || status == "degraded" ? status : "failed";
      if (row.code && Rank(ClassOfExitCode(*row.code)) > Rank(row.cls))
        row.cls = ClassOfExitCode(*row.code);
      Count(&tally, row.cls);
      if (row.summary["final_state"].is_object())
        for (const auto& [k, v] : row.summary["final_state"].items()) add_state(k);
      if (row.summary["tracking_rmse_units"].is_object())
        for (const auto& [k, v] : row.summary["tracking_rmse_units"].items())
          if (v.is_string() && !units.contains(k)) units[k] = v;
      if (row.summary["tracking_rmse"].is_object())
        for (const auto& [k, v] : row.summary["tracking_rmse"].items())
          if (k != "position" && v.is_number()) add_state(k);
    }
    rows.push_back(std::move(row));
  }

  // Pass 2: the table.
  auto at = [](const Json& j, std::initializer_list<const char*> keys) {
    const Json* node = &j;
    for (const char* k : keys) {
      if (!node->is_object() || !node->contains(k)) return std::string();
      node = &(*node)[k];
    }
    return node->is_number() ? FormatNumber(node->get<double>()) : std::string();
  };
  std::vector<std::string> header = {"point"};
  for (const auto& g : plan["grids"]) header.push_back(g["path"].get<std::string>());
  if (sampled) {
    header.push_back("sample");
    for (const auto& v : varied) header.push_back(v);
    if (seed_column) header.push_back("simulation.seed");
  }
  for (const char* h :
       {"status", "exit_code", "samples", "t_reached", "solves", "failures", "first_failed_solve_t",
        "fallbacks", "first_fallback_t", "state_bound_violation_rows",
        "first_state_bound_violation_t", "solve_median_s", "solve_p95_s", "solve_max_s",
        "solve_total_s", "iterations_mean", "position_rmse_m"})
    header.push_back(h);
  for (const auto& name : states) header.push_back("rmse_" + name);
  header.push_back("wall_s");
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> classes;
  // Position RMSE in metres only where the plant has a position (the run
  // writes tracking_rmse.position then); never a mean over mixed units.
  const bool position_is_state =
      std::find(states.begin(), states.end(), "position") != states.end();
  for (const Row& r : rows) {
    const Json& s = r.summary;
    std::vector<std::string> c = {r.label};
    for (const auto& v : r.values) c.push_back(v);
    if (sampled) {
      c.push_back(r.sample);
      for (const auto& v : r.drawn) c.push_back(v);
      if (seed_column) c.push_back(r.seed);
    }
    c.push_back(r.cls);
    c.push_back(r.code ? std::to_string(*r.code) : std::string());
    c.push_back(at(s, {"samples"}));
    c.push_back(at(s, {"t_reached"}));
    c.push_back(at(s, {"solves", "count"}));
    // The degradation counts; a controller without solves has none to fail.
    std::string failed = at(s, {"degradation", "failed_solves"});
    if (failed.empty()) failed = at(s, {"solves", "failures"});
    c.push_back(failed);
    c.push_back(at(s, {"degradation", "first_failed_solve_t"}));
    c.push_back(at(s, {"degradation", "fallbacks"}));
    c.push_back(at(s, {"degradation", "first_fallback_t"}));
    c.push_back(at(s, {"degradation", "state_bound_violation_rows"}));
    c.push_back(at(s, {"degradation", "first_state_bound_violation_t"}));
    c.push_back(at(s, {"solves", "solve_wall_s", "median"}));
    c.push_back(at(s, {"solves", "solve_wall_s", "p95"}));
    c.push_back(at(s, {"solves", "solve_wall_s", "max"}));
    c.push_back(at(s, {"solves", "solve_wall_s", "total"}));
    c.push_back(at(s, {"solves", "iterations", "mean"}));
    c.push_back(position_is_state ? std::string() : at(s, {"tracking_rmse", "position"}));
    for (const auto& name : states) c.push_back(at(s, {"tracking_rmse", name.c_str()}));
    c.push_back(at(s, {"wall_s"}));
    cells.push_back(std::move(c));
    classes.push_back(r.cls);
  }
  std::string csv;
  auto line = [&](const std::vector<std::string>& fields) {
    for (size_t i = 0; i < fields.size(); ++i) csv += (i ? "," : "") + CsvField(fields[i]);
    csv += "\n";
  };
  line(header);
  for (const auto& c : cells) line(c);
  WriteFileAtomically(dir, "sweep.csv", csv);

  // sweep.json: the plan, with each point's status and the counts.
  for (size_t i = 0; i < rows.size(); ++i) {
    plan["points"][i]["status"] = rows[i].cls;
    plan["points"][i]["exit_code"] = rows[i].code ? Json(*rows[i].code) : Json();
  }
  Json rmse_units = Json::object();
  if (units.contains("position")) rmse_units["position_rmse_m"] = units["position"];
  for (const auto& name : states)
    if (units.contains(name)) rmse_units["rmse_" + name] = units[name];
  plan["rmse_units"] = rmse_units;
  plan["status"] = tally.failed > 0 ? "failed" : tally.degraded > 0 ? "degraded" : "ok";
  plan["counts"] = {{"points", tally.points},
                    {"ok", tally.ok},
                    {"degraded", tally.degraded},
                    {"failed", tally.failed},
                    {"missing", tally.missing}};
  if (sampled) {
    plan["counts"]["invalid"] = tally.invalid;
    std::vector<size_t> all(rows.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = i;
    plan["statistics"] = SweepStatistics(header, cells, classes, all, rmse_units);
    if (!plan["grids"].empty()) {
      // Per grid point: over its samples.
      Json by = Json::array();
      std::vector<std::vector<std::string>> seen;
      for (size_t i = 0; i < rows.size(); ++i) {
        if (std::find(seen.begin(), seen.end(), rows[i].values) != seen.end()) continue;
        seen.push_back(rows[i].values);
        std::vector<size_t> which;
        for (size_t k = 0; k < rows.size(); ++k)
          if (rows[k].values == rows[i].values) which.push_back(k);
        Json entry;
        entry["values"] = Json::object();
        for (size_t g = 0; g < rows[i].values.size(); ++g)
          entry["values"][plan["grids"][g]["path"].get<std::string>()] = rows[i].values[g];
        entry["statistics"] = SweepStatistics(header, cells, classes, which, rmse_units);
        by.push_back(entry);
      }
      plan["statistics_by_grid_point"] = by;
    }
  }
  WriteFileAtomically(dir, "sweep.json", plan.dump(2) + "\n");
  return tally;
}

}  // namespace nmpc
