// RandomStream: reproducible, independent per name, and the distributions
// it promises (moments of 200000 draws against their exact values).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include <catch2/catch.hpp>

#include "nmpc_sim/simulation/random_stream.h"

using Catch::Matchers::WithinAbs;

TEST_CASE("a random stream is a function of its seed and its name", "[random]") {
  nmpc::RandomStream a(7, "measurement"), b(7, "measurement");
  nmpc::RandomStream c(8, "measurement"), d(7, "disturbances[0]");
  int same_c = 0, same_d = 0;
  for (int i = 0; i < 1000; ++i) {
    const double va = a.Normal(), vb = b.Normal();
    REQUIRE(va == vb);  // bitwise
    same_c += (va == c.Normal());
    same_d += (va == d.Normal());
  }
  CHECK(same_c == 0);
  CHECK(same_d == 0);
}

TEST_CASE("a random stream's pinned first values do not change between builds", "[random]") {
  // SplitMix64 of (seed ^ FNV-1a("")) with seed = FNV-1a("") is SplitMix64
  // started from state 0, whose first output is published:
  // 0xe220a8397b1dcdaf (Vigna's reference splitmix64.c).
  nmpc::RandomStream s(nmpc::Fnv1a64(""), "");
  // The constructor consumed one SplitMix64 output as the new state.
  std::uint64_t state = 0xe220a8397b1dcdafULL;
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  CHECK(s.NextBits() == z);
  CHECK(nmpc::Fnv1a64("a") == 0xaf63dc4c8601ec8cULL);  // FNV-1a 64 test vector
}

TEST_CASE("uniform and normal draws have the moments they promise", "[random]") {
  nmpc::RandomStream s(1, "moments");
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0;
  double umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = s.Uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    su += u;
    su2 += u * u;
    const double g = s.Normal(2.0, 0.5);
    REQUIRE(std::isfinite(g));
    sn += g;
    sn2 += (g - 2.0) * (g - 2.0);
    sn4 += std::pow(g - 2.0, 4);
  }
  // Standard errors: uniform mean 0.29/sqrt(n) = 6.5e-4; 5 sigma bounds.
  CHECK_THAT(su / n, WithinAbs(0.5, 3.3e-3));
  CHECK_THAT(su2 / n - std::pow(su / n, 2), WithinAbs(1.0 / 12, 2e-3));
  CHECK(umin < 1e-3);
  CHECK(umax > 1 - 1e-3);
  CHECK_THAT(sn / n, WithinAbs(2.0, 5 * 0.5 / std::sqrt(n)));
  CHECK_THAT(std::sqrt(sn2 / n), WithinAbs(0.5, 0.5 * 5 / std::sqrt(2.0 * n)));
  // Kurtosis 3 (a normal, not merely the right variance).
  CHECK_THAT(sn4 / n / std::pow(sn2 / n, 2), WithinAbs(3.0, 0.1));
}
