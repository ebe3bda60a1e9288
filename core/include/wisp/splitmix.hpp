#pragma once
// splitmix64 (Steele, Lea & Flood 2014): a bijective 64-bit mixer and the small generator built
// on it. Seeds and reproducible streams derive from it because it gives the same numbers on
// every standard library, where std::uniform_*_distribution does not.
#include <cstdint>

namespace wisp {

/// splitmix64's output of `x`: the golden-ratio increment, then its two xor-shift-multiplies.
inline uint64_t splitmix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// The generator: the next number of the stream whose state is `state` (advanced by the
/// golden-ratio increment).
inline uint64_t splitmix64_next(uint64_t& state) {
  const uint64_t z = splitmix64(state);
  state += 0x9E3779B97F4A7C15ull;
  return z;
}

}  // namespace wisp
