// The geometry kernels' random numbers, identical on every platform and standard library:
// xoshiro256** (Blackman and Vigna, 2018) seeded by expanding a 64-bit seed with
// splitmix64. Doubles are the top 53 bits scaled by 2^-53, so uniform01() is in [0, 1).
// (std::uniform_real_distribution is avoided on purpose: its output differs between
// libstdc++, libc++ and MSVC.)
#pragma once
#include <cstdint>

namespace tg::geom {

// splitmix64 (Vigna): one step of the state, returning the next output.
inline uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(uint64_t seed) {
    uint64_t sm = seed;
    for (auto& w : s_) w = splitmix64(sm);
  }
  // xoshiro256**
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1): the top 53 bits of next() times 2^-53 (exact, no rounding).
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace tg::geom
