#pragma once

// Building blocks of the simulator's reproducible random streams: every draw
// comes from a pcg32 whose state and stream are derived from the scene seed
// and a purpose/entity/frame key with these mixers, so a result depends only
// on that key, never on thread count or the order of other draws. Both are
// fixed arithmetic, identical on every platform and build. Tests draw their
// random inputs from explicitly seeded pcg32s with the same helpers.

#include <cmath>
#include <cstdint>
#include <pcg_random.hpp>
#include <string_view>

#include "tracker/core/units.h"

namespace lego {

// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
constexpr uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// FNV-1a, 64 bit: a name or JSON path as a stream key.
constexpr uint64_t Fnv1a64(std::string_view s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

// Uniform double in [0, 1) with 53 random bits (two draws).
inline double Uniform01(pcg32& rng) {
  const uint64_t hi = rng() >> 5;  // 27 bits
  const uint64_t lo = rng() >> 6;  // 26 bits
  return static_cast<double>((hi << 26) | lo) * (1.0 / 9007199254740992.0);
}

// Uniform double in [lo, hi): lo + (hi - lo) * Uniform01 (two draws).
inline double UniformRange(pcg32& rng, double lo, double hi) {
  return lo + (hi - lo) * Uniform01(rng);
}

// Uniform integer in [lo, hi], both ends included (lo <= hi, hi - lo <
// 2^32 - 1): pcg32's own bounded draw, which rejects instead of taking a
// modulo, so it is unbiased and, unlike the standard library's integer
// distribution, the same everywhere (one or, rarely, more draws).
inline int UniformInt(pcg32& rng, int lo, int hi) {
  const auto span = static_cast<uint32_t>(static_cast<int64_t>(hi) - lo) + 1u;
  return static_cast<int>(static_cast<int64_t>(lo) + rng(span));
}

// Standard normal by Box-Muller (four draws; our own formula, so the bytes do
// not depend on the standard library's distributions, which differ between
// implementations).
inline double StandardNormal(pcg32& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

}  // namespace lego
