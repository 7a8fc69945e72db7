// Random numbers with a fixed mapping from engine output to values: the
// standard distributions are implementation-defined, these are not, so a seed
// gives the same model with any standard library. Internal header.
#pragma once

#include <cstdint>
#include <random>

namespace nlbtc::nn::detail {

// Uniform in [0, 1) from the top 53 bits.
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniform in [0, n) by rejection, without modulo bias.
inline std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x;
  do {
    x = rng();
  } while (x >= limit);
  return x % n;
}

// SplitMix64: cheap independent streams keyed by (seed, epoch, example, site)
// so dropout masks do not depend on how a batch is split across threads.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float uniform01() { return static_cast<float>(next() >> 40) * 0x1.0p-24f; }
};

inline std::uint64_t mix_key(std::uint64_t a, std::uint64_t b) {
  SplitMix64 s{a ^ (b * 0xD6E8FEB86659FD93ull)};
  return s.next();
}

}  // namespace nlbtc::nn::detail
