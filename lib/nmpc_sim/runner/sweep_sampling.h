#pragma once
// Monte Carlo sampling of sweep points: --samples S --seed SEED --vary
// KEY=DIST.
//
// KEY is a scenario key path as for --set (plant.params.m, plant.x0[0]) whose
// value is a number. DIST is
//   normal(mean, std)   Gaussian, std >= 0 (std 0: always the mean);
//   uniform(a, b)       uniform on [a, b), b >= a (a == b: always a);
//   choice(v1, ..., vk) one of the k listed numbers, each with probability
//                       1/k (index floor(k U), U the stream's uniform).
// The arguments are finite decimal numbers; anything else is an error naming
// the --vary argument.
//
// Draws. Sample i (0-based) of KEY takes the first number of its own stream,
// RandomStream(SEED, "sample <i>: <KEY>") (simulation/random_stream.h), so
// point i's values depend only on SEED, i and KEY: not on -j, on the order in
// which points run, on the order of the --vary options, or on which other
// keys are varied. A drawn value is written as the shortest decimal that
// reads back as the same double, and that text is what the point's run reads
// and what sweep.csv records.
//
// Seeds of the points. Unless --set or --grid gives simulation.seed, sample i
// runs with simulation.seed = SampleSeed(SEED, i): the top 31 bits of the
// first output of RandomStream(SEED, "sample <i>: simulation.seed"), so
// measurement noise and random disturbances differ from sample to sample and
// are reproducible. With a grid, sample i draws the same values and the same
// seed at every grid point (common random numbers: the grid's settings are
// compared on the same population).

#include <cstdint>
#include <string>
#include <vector>

namespace nmpc {

struct SweepVary {
  enum class Kind { kNormal, kUniform, kChoice };
  std::string path;  ///< the key path, as ParseOverride reads it
  Kind kind = Kind::kNormal;
  double p1 = 0.0;              ///< normal: mean; uniform: a
  double p2 = 0.0;              ///< normal: std;  uniform: b
  std::vector<double> choices;  ///< choice: the listed values
  std::string argument;         ///< the --vary argument as given, for messages

  /// The value at the distribution's centre: the mean, (a + b) / 2, or the
  /// first listed value.
  double Centre() const {
    return kind == Kind::kNormal ? p1 : kind == Kind::kUniform ? 0.5 * (p1 + p2) : choices.front();
  }
  /// "normal(2, 0.1)" / "uniform(-0.5, 0.5)" / "choice(1, 2)", the numbers in shortest form.
  std::string DistributionText() const;
};

/// Parses one --vary argument KEY=normal(mean, std) | KEY=uniform(a, b) |
/// KEY=choice(v1, ...);
/// throws std::invalid_argument "--vary 'ARG': ..." saying what was expected.
SweepVary ParseSweepVary(const std::string& text);

/// Sample `sample`'s value of `vary` (see the header comment).
double DrawSweepValue(const SweepVary& vary, std::uint64_t seed, std::size_t sample);

/// simulation.seed of sample `sample`: in [0, 2^31 - 1].
int SampleSeed(std::uint64_t seed, std::size_t sample);

/// The shortest decimal text that reads back (strtod) as exactly `v`.
std::string ExactDecimal(double v);

}  // namespace nmpc
