#pragma once
// splitmix64: the filter derives every reproducible draw from the run seed through it (a
// stream per step and chunk of particles, a bit per particle and AP), so that no draw depends
// on the thread that makes it.
#include <cstdint>

namespace wisp::pf {

inline uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace wisp::pf
