#ifndef FWUAV_UTIL_RNG_H_
#define FWUAV_UTIL_RNG_H_

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <utility>

namespace fwuav {

// Every random draw in fwuav comes from a std::mt19937_64 owned by its component and seeded
// by DeriveSeed(run seed, stream, index): no global generator, so that a component's draws do not
// depend on which other components ran (e.g. the random walk of episode 7 is the same whether or
// not other strategies ran on that trial).
using Rng = std::mt19937_64;

// Named streams, so that two components never share a sequence.
enum class RngStream : std::uint64_t {
  kTrial = 1,       // users, K-means seeding, phases of episode `index`
  kRandomWalk = 2,  // bounded random walk of episode `index`
  kAgents = 3,      // DDQN initialisation, exploration, replay sampling of agent `index`
  kDecisionOrder = 4,
  kMobility = 5,
  kOracle = 6,
  kChannel = 7,  // the channel draws' key (Trial::channel_seed) of episode `index`
};

// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr std::uint64_t DeriveSeed(std::uint64_t seed, RngStream stream, std::uint64_t index) {
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ static_cast<std::uint64_t>(stream)) ^ index);
}

// Uniform double in [0, 1) from the top 53 bits: defined by this code, not by the standard
// library's distribution implementation, so draws are the same with every compiler.
inline double Uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniform integer in [0, n), n > 0, by rejection of the incomplete last block: unbiased, and
// defined by this code rather than by the standard library.
inline std::uint64_t UniformIndex(Rng& rng, std::uint64_t n) {
  const std::uint64_t limit = (~std::uint64_t{0}) - ((~std::uint64_t{0}) % n);
  std::uint64_t x;
  do {
    x = rng();
  } while (x >= limit);
  return x % n;
}

// Two independent standard normal variates from two uniforms (Box-Muller): u1 = 1 - Uniform01
// in (0, 1], so the logarithm is finite; defined by this code rather than by the standard
// library's distribution, so draws are the same with every compiler.
inline std::pair<double, double> StandardNormalPair(Rng& rng) {
  const double u1 = 1.0 - Uniform01(rng);
  const double u2 = Uniform01(rng);
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  return {radius * std::cos(angle), radius * std::sin(angle)};
}

}  // namespace fwuav

#endif  // FWUAV_UTIL_RNG_H_
