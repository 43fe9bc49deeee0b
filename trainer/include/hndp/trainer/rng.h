// A small, fully specified random stream (SplitMix64 seeding + xoshiro256**),
// so that generated data (digits, RL episodes) is bit-identical across
// compilers and standard libraries (std::uniform_real_distribution and friends
// are not).
#ifndef HNDP_TRAINER_RNG_H_
#define HNDP_TRAINER_RNG_H_

#include <array>
#include <cmath>
#include <cstdint>

#include "hndp/splitmix64.h"

namespace hndp::trainer {

using hndp::SplitMix64;  // hndp/splitmix64.h

class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (auto& w : s_) w = SplitMix64(seed);
  }
  std::uint64_t Next() {
    const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Two independent standard normals (Box-Muller; no cached state).
  void NormalPair(double* a, double* b) {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    *a = r * std::cos(6.283185307179586 * u2);
    *b = r * std::sin(6.283185307179586 * u2);
  }

  // The whole generator state, for checkpoints: FromState(state()) continues
  // the stream exactly where it was.
  std::array<std::uint64_t, 4> state() const { return {s_[0], s_[1], s_[2], s_[3]}; }
  static Rng FromState(const std::array<std::uint64_t, 4>& state) {
    Rng rng(0);
    for (int i = 0; i < 4; ++i) rng.s_[i] = state[i];
    return rng;
  }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace hndp::trainer

#endif  // HNDP_TRAINER_RNG_H_
