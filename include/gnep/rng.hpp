// xoshiro256** (Blackman & Vigna): small, fast, and the same stream on every platform, so that
// results are bit-identical across runs, thread counts and machines. Used by the solvers and by
// the random test games (TableGame::random).
#pragma once

#include <cstdint>

namespace gnep::detail {

class Rng {
 public:
  Rng() noexcept { seed(1); }
  explicit Rng(std::uint64_t s) noexcept { seed(s); }
  void seed(std::uint64_t s) noexcept {
    for (auto& w : s_) w = splitmix(s);
  }
  std::uint64_t next() noexcept {
    const std::uint64_t r = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
    s_[2] ^= s_[0]; s_[3] ^= s_[1]; s_[1] ^= s_[2]; s_[0] ^= s_[3]; s_[2] ^= t; s_[3] = rotl(s_[3], 45);
    return r;
  }
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  int below(int n) noexcept {  // [0, n), n > 0 (Lemire's multiply-shift, bias < 2^-32 for our n)
    return static_cast<int>(((next() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }
  static std::uint64_t splitmix(std::uint64_t& x) noexcept {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace gnep::detail
