#include "nmpc_sim/runner/sweep_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace nmpc {

double SortedQuantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = p * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

SampleStatistics Describe(std::vector<double> values) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  SampleStatistics s;
  s.n = values.size();
  if (values.empty()) {
    s.mean = s.std = s.min = s.p5 = s.p50 = s.p95 = s.max = kNan;
    return s;
  }
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  double squares = 0.0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.std = s.n < 2 ? kNan : std::sqrt(squares / static_cast<double>(s.n - 1));
  s.min = values.front();
  s.max = values.back();
  s.p5 = SortedQuantile(values, 0.05);
  s.p50 = SortedQuantile(values, 0.5);
  s.p95 = SortedQuantile(values, 0.95);
  return s;
}

}  // namespace nmpc
