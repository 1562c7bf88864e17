#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace hbf {

/// A small, portable pseudo-random generator (xoshiro256** seeded through
/// splitmix64) with its own uniform and Gaussian draws, so that a run with a
/// given seed gives the same numbers with any standard library. Its whole
/// state is four words, which checkpoints save and restore.
class Rng {
 public:
  using State = std::array<uint64_t, 4>;

  explicit Rng(uint64_t seed = 0) { Seed(seed); }

  /// Re-seeds the generator; equal seeds give equal streams.
  void Seed(uint64_t seed) {
    uint64_t x = seed;
    for (auto& word : state_) word = SplitMix64(&x);
    has_spare_normal_ = false;
  }

  /// Derives an independent stream for `stream_id` from `seed`, e.g. one
  /// per ensemble member from the run seed.
  static Rng Derived(uint64_t seed, uint64_t stream_id) {
    uint64_t x = seed ^ (0x9E3779B97F4A7C15ULL * (stream_id + 1));
    return Rng(SplitMix64(&x));
  }

  /// Next raw 64-bit word.
  uint64_t NextU64() {
    const uint64_t result = RotL(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = RotL(state_[3], 45);
    return result;
  }

  /// Uniform double in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

  /// Uniform double in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  /// Uniform integer in [0, n), n > 0, without modulo bias.
  uint64_t UniformInt(uint64_t n) {
    const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t r;
    do {
      r = NextU64();
    } while (r >= limit);
    return r % n;
  }

  /// Standard normal draw (Box-Muller, both values of a pair used).
  double Normal() {
    if (has_spare_normal_) {
      has_spare_normal_ = false;
      return spare_normal_;
    }
    double u1;
    do {
      u1 = Uniform();
    } while (u1 <= 0.0);
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * M_PI * u2;
    spare_normal_ = radius * std::sin(angle);
    has_spare_normal_ = true;
    return radius * std::cos(angle);
  }

  /// Normal draw with mean `mean` and standard deviation `stddev`.
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  // Full state, for checkpoints.
  struct FullState {
    State words;
    bool has_spare_normal;
    double spare_normal;
  };
  FullState GetState() const {
    return {state_, has_spare_normal_, spare_normal_};
  }
  void SetState(const FullState& s) {
    state_ = s.words;
    has_spare_normal_ = s.has_spare_normal;
    spare_normal_ = s.spare_normal;
  }

 private:
  static uint64_t RotL(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t SplitMix64(uint64_t* x) {
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  State state_{};
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace hbf
