#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace needlelab {

/// The random generator of a run or a sample: 64-bit Mersenne Twister, fully specified by
/// the standard, so that a seed gives the same numbers with every standard library.
using Rng = std::mt19937_64;

/// Uniform on [0, 1) from the top 53 bits of one draw.
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Standard normal by Box–Muller from two uniform draws (the cosine branch only), written
/// out so that it does not depend on the library's std::normal_distribution.
inline double standardNormal(Rng& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]: the logarithm stays finite
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

/// SplitMix64's finaliser: a bijection of 64-bit words that spreads nearby seeds apart.
inline std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// The seed of one random stream of sample k of a campaign seeded with S:
///   seed = splitMix64(splitMix64(S) ⊕ splitMix64(2k + stream)),
/// stream 0 for the tissue, 1 for the sensor. Every sample's streams depend on (S, k) only,
/// so results do not depend on the number of threads or how samples are split into shards.
enum class SampleStream : std::uint64_t { kTissue = 0, kSensor = 1 };
inline std::uint64_t sampleSeed(std::uint64_t campaign_seed, std::uint64_t sample, SampleStream s) {
  return splitMix64(splitMix64(campaign_seed) ^ splitMix64(2 * sample + static_cast<std::uint64_t>(s)));
}

}  // namespace needlelab
