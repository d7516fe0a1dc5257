#pragma once
// RandomStream: the one source of random numbers in a run.
//
// Every random quantity of a scenario (measurement noise, a band-limited
// random disturbance, a Monte Carlo draw) takes its numbers from a stream of
// its own, named by what it is for ("measurement", "disturbances[2]",
// "sample 17"), derived from the one `simulation.seed`:
//
//   state_0 = SplitMix64(seed XOR FNV-1a-64(name)),
//
// so the same seed and name give the same sequence on every platform and in
// every thread, different seeds or names independent-looking ones, and adding
// a random source never changes the numbers another source draws.
//
// The generator is SplitMix64 (Steele, Lea & Flood, "Fast splittable
// pseudorandom number generators", OOPSLA 2014; period 2^64, passes
// BigCrush). Uniform doubles use the top 53 bits (exactly representable,
// in [0, 1)); normals use the Box–Muller transform (Box & Muller 1958) with
// the second value of each pair kept for the next call. Nothing here uses
// the standard library's distributions, whose algorithms are
// implementation-defined (libstdc++ and libc++ draw different numbers from
// the same engine).

#include <cstdint>
#include <string_view>

namespace nmpc {

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::string_view name);

  /// The next 64 random bits.
  std::uint64_t NextBits();
  /// Uniform on [0, 1).
  double Uniform();
  /// Uniform on [a, b).
  double Uniform(double a, double b) { return a + (b - a) * Uniform(); }
  /// Standard normal N(0, 1).
  double Normal();
  /// N(mean, std^2).
  double Normal(double mean, double std) { return mean + std * Normal(); }

 private:
  std::uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// FNV-1a, 64 bit (the name hash of RandomStream).
std::uint64_t Fnv1a64(std::string_view text);

}  // namespace nmpc
