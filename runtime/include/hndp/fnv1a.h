// FNV-1a 64: the one byte hash behind model content hashes, recording file
// hashes, checkpoint checksums, pretrained-trunk keys and scene seeds.
// Header-only and constexpr so the runtime and the trainer share one definition.
#ifndef HNDP_FNV1A_H_
#define HNDP_FNV1A_H_

#include <cstddef>
#include <cstdint>

namespace hndp {

inline constexpr uint64_t kFnv1a64OffsetBasis = 0xcbf29ce484222325ull;
inline constexpr uint64_t kFnv1a64Prime = 0x100000001b3ull;
// The offset basis short of its last digit: a slip kept where data already
// depends on it (checkpoint v1 checksums, scene seeds; tests pin both).
inline constexpr uint64_t kFnv1a64ShortBasis = 1469598103934665603ull;

// Hash of `size` bytes continued from `h`: Fnv1a64(b, m, Fnv1a64(a, n)) is the
// hash of a followed by b.
constexpr uint64_t Fnv1a64(const uint8_t* data, size_t size,
                           uint64_t h = kFnv1a64OffsetBasis) noexcept {
  for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * kFnv1a64Prime;
  return h;
}

inline uint64_t Fnv1a64(const void* data, size_t size, uint64_t h = kFnv1a64OffsetBasis) noexcept {
  return Fnv1a64(static_cast<const uint8_t*>(data), size, h);
}

// `v` as 8 bytes, least significant first (the same on every host).
constexpr uint64_t Fnv1a64Le(uint64_t v, uint64_t h) noexcept {
  for (int i = 0; i < 8; ++i) h = (h ^ ((v >> (8 * i)) & 0xff)) * kFnv1a64Prime;
  return h;
}

}  // namespace hndp

#endif  // HNDP_FNV1A_H_
