#include "nmpc_sim/runner/sweep_sampling.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "nmpc_sim/scenario/scenario_io.h"
#include "nmpc_sim/simulation/random_stream.h"

namespace nmpc {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// A finite decimal number (digits, sign, '.', exponent; no hex, inf or nan).
bool ParseNumber(const std::string& text, double* out) {
  if (text.empty() || text.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace

std::string SweepVary::DistributionText() const {
  if (kind == Kind::kChoice) {
    std::string out = "choice(";
    for (size_t i = 0; i < choices.size(); ++i) out += (i ? ", " : "") + ExactDecimal(choices[i]);
    return out + ")";
  }
  return fmt::format("{}({}, {})", kind == Kind::kNormal ? "normal" : "uniform", ExactDecimal(p1),
                     ExactDecimal(p2));
}

SweepVary ParseSweepVary(const std::string& text) {
  const std::string where = "--vary '" + text + "'";
  const std::string expected =
      "expected KEY=normal(mean, std), KEY=uniform(a, b) or KEY=choice(v1, v2, ...)";
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument(where + ": " + expected);
  SweepVary v;
  v.argument = text;
  try {  // the key path follows --set's rules
    v.path = ParseOverride(text.substr(0, eq) + "=0").path;
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(where + ": malformed key path '" + text.substr(0, eq) + "'");
  }
  const std::string dist = Trim(text.substr(eq + 1));
  const auto open = dist.find('(');
  if (dist.empty() || open == std::string::npos || dist.back() != ')')
    throw std::invalid_argument(where + ": " + expected + ", found '" + dist + "'");
  const std::string name = Trim(dist.substr(0, open));
  std::string form;
  if (name == "normal") {
    v.kind = SweepVary::Kind::kNormal;
    form = "normal(mean, std)";
  } else if (name == "uniform") {
    v.kind = SweepVary::Kind::kUniform;
    form = "uniform(a, b)";
  } else if (name == "choice") {
    v.kind = SweepVary::Kind::kChoice;
    form = "choice(v1, v2, ...)";
  } else {
    throw std::invalid_argument(where + ": unknown distribution '" + name + "' (" + expected + ")");
  }
  const std::string inner = dist.substr(open + 1, dist.size() - open - 2);
  std::vector<std::string> args;
  for (std::string::size_type begin = 0;;) {
    const auto comma = inner.find(',', begin);
    args.push_back(
        Trim(inner.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin)));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (args.size() == 1 && args[0].empty()) args.clear();
  if (v.kind == SweepVary::Kind::kChoice) {
    if (args.empty() || args.size() > 10000)
      throw std::invalid_argument(fmt::format("{}: expected {} with 1 to 10000 values, found {}",
                                              where, form, args.size()));
    for (const auto& a : args) {
      double x = 0.0;
      if (!ParseNumber(a, &x))
        throw std::invalid_argument(where + ": expected " + form + " with finite numbers, found '" +
                                    a + "'");
      v.choices.push_back(x);
    }
    return v;
  }
  if (args.size() != 2)
    throw std::invalid_argument(fmt::format("{}: expected {}, found {} argument{}", where, form,
                                            args.size(), args.size() == 1 ? "" : "s"));
  double p[2];
  for (int k = 0; k < 2; ++k)
    if (!ParseNumber(args[k], &p[k]))
      throw std::invalid_argument(where + ": expected " + form + " with finite numbers, found '" +
                                  args[k] + "'");
  v.p1 = p[0];
  v.p2 = p[1];
  if (v.kind == SweepVary::Kind::kNormal && v.p2 < 0.0)
    throw std::invalid_argument(where + ": the standard deviation " + args[1] + " must be >= 0");
  if (v.kind == SweepVary::Kind::kUniform && v.p2 < v.p1)
    throw std::invalid_argument(where + ": uniform(a, b) needs b >= a, found a = " + args[0] +
                                ", b = " + args[1]);
  return v;
}

double DrawSweepValue(const SweepVary& vary, std::uint64_t seed, std::size_t sample) {
  RandomStream stream(seed, fmt::format("sample {}: {}", sample, vary.path));
  if (vary.kind == SweepVary::Kind::kChoice) {
    const double k = static_cast<double>(vary.choices.size());
    const std::size_t i = static_cast<std::size_t>(std::floor(k * stream.Uniform()));
    return vary.choices[std::min(i, vary.choices.size() - 1)];
  }
  if (vary.kind == SweepVary::Kind::kNormal) {
    if (vary.p2 == 0.0) return vary.p1;
    return stream.Normal(vary.p1, vary.p2);
  }
  if (vary.p2 == vary.p1) return vary.p1;
  const double x = stream.Uniform(vary.p1, vary.p2);
  return x < vary.p2 ? x : std::nextafter(vary.p2, vary.p1);  // [a, b) also after rounding
}

int SampleSeed(std::uint64_t seed, std::size_t sample) {
  RandomStream stream(seed, fmt::format("sample {}: simulation.seed", sample));
  return static_cast<int>(stream.NextBits() >> 33);
}

std::string ExactDecimal(double v) {
  if (v == 0.0) return "0";  // also -0: a plain zero in the tables
  return fmt::format("{}", v);
}

}  // namespace nmpc
