// SplitMix64 (Steele, Lea & Flood 2014): a fully specified 64-bit stream,
// so the same seed gives the same bytes on every platform and compiler
// (std:: distributions are implementation-defined). Header only; the
// runtime's random model weights, the trainer's Rng seeding and scene
// sampling all draw from it.
#pragma once

#include <cstdint>

namespace hndp {

// Advances `state` and returns the next output.
inline std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace hndp
