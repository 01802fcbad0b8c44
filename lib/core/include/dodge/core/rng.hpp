#pragma once
// Deterministic random numbers: the same seed gives the same stream on every machine and
// standard library. std::uniform_*_distribution is avoided on purpose: its output is
// implementation-defined. Generator: xoshiro256** (Blackman and Vigna, 2018), seeded by
// SplitMix64.

#include <cstdint>
#include <span>
#include <utility>

namespace dodge {

// 2^64 / golden ratio, SplitMix64's increment: multiplying consecutive integers by it spreads
// them over all 64 bits, so seeds derived from one run seed and an index do not collide.
inline constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ULL;

// The seed of stream `index` (a robot's id, an update number) of a run seeded `seed`.
constexpr std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t index) {
  return seed ^ (kGoldenGamma * (index + 1));
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  // Next raw 64-bit value.
  std::uint64_t next();

  // Uniform integer in [0, bound), bound > 0; unbiased (Lemire's multiply-and-reject).
  std::uint64_t below(std::uint64_t bound);

  // Uniform integer in [lo, hi], lo <= hi.
  std::int64_t between(std::int64_t lo, std::int64_t hi);

  // Uniform double in [0, 1) with 53 random bits.
  double unit();

  // Fisher-Yates shuffle with this generator.
  template <typename T>
  void shuffle(std::span<T> items) {
    for (std::size_t i = items.size(); i > 1; --i) {
      const std::size_t j = static_cast<std::size_t>(below(i));
      std::swap(items[i - 1], items[j]);
    }
  }

 private:
  std::uint64_t s_[4];
};

}  // namespace dodge
