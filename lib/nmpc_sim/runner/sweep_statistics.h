#pragma once
// Summary statistics of one figure over the points of a sweep (sweep.json's
// "statistics"): count, mean, sample standard deviation, min, the 5th, 50th
// and 95th percentiles, max.
//
// std is the sample standard deviation, sqrt(sum (x - mean)^2 / (n - 1)),
// undefined (NaN) for n < 2. The p-th percentile of the sorted values
// x_0 <= ... <= x_{n-1} interpolates linearly between order statistics at
// position h = p (n - 1): x_floor(h) + (h - floor(h)) (x_floor(h)+1 -
// x_floor(h)) (Hyndman & Fan's type 7, numpy's default, the same as the
// per-run solve-time quantiles of summary.json). With n = 0 every figure
// but the count is NaN.

#include <cstddef>
#include <vector>

namespace nmpc {

struct SampleStatistics {
  std::size_t n = 0;
  double mean = 0, std = 0, min = 0, p5 = 0, p50 = 0, p95 = 0, max = 0;
};

/// The p-th quantile (p in [0, 1]) of `sorted` (ascending), type 7.
double SortedQuantile(const std::vector<double>& sorted, double p);

/// The statistics of `values` (finite numbers; any order).
SampleStatistics Describe(std::vector<double> values);

}  // namespace nmpc
