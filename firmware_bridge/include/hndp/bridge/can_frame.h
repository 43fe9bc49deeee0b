// One CAN frame as the bridge handles it: classic (<= 8 bytes) or CAN FD
// (<= 64 bytes), standard or extended identifier, plus the receive timestamp.
// Plain data, no allocation; the same layout on the master and in the
// simulated drive firmware.
#pragma once

#include <cstdint>
#include <cstring>

namespace hndp::bridge {

inline constexpr int kCanMaxData = 8;
inline constexpr int kCanFdMaxData = 64;

struct CanFrame {
  // Flags (bit set).
  static constexpr uint8_t kExtended = 1 << 0;  // 29-bit identifier
  static constexpr uint8_t kRemote = 1 << 1;    // RTR (classic only)
  static constexpr uint8_t kError = 1 << 2;     // SocketCAN error frame (see can_error.h)
  static constexpr uint8_t kFd = 1 << 3;        // CAN FD frame
  static constexpr uint8_t kFdBrs = 1 << 4;     // FD: bit-rate switch
  static constexpr uint8_t kFdEsi = 1 << 5;     // FD: error state indicator

  uint32_t id = 0;  // 11 or 29 bit identifier (without flag bits)
  uint8_t len = 0;  // payload bytes: 0..8 classic, 0..64 FD (valid FD lengths only)
  uint8_t flags = 0;
  uint8_t data[kCanFdMaxData] = {};
  int64_t timestamp_ns =
      -1;  // receive time (CLOCK_REALTIME for SocketCAN, bus time in-process); -1 = none

  bool extended() const { return (flags & kExtended) != 0; }
  bool fd() const { return (flags & kFd) != 0; }
  bool error() const { return (flags & kError) != 0; }
  bool remote() const { return (flags & kRemote) != 0; }

  static CanFrame Classic(uint32_t id, const uint8_t* bytes, int n) {
    CanFrame f;
    f.id = id;
    f.len = static_cast<uint8_t>(n);
    if (n > 0) std::memcpy(f.data, bytes, static_cast<size_t>(n));
    return f;
  }
};

// Identical identifier, flags, length and payload (timestamps ignored).
inline bool SameContent(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.len == b.len && a.flags == b.flags &&
         std::memcmp(a.data, b.data, a.len) == 0;
}

// CAN FD only allows these payload lengths; returns the smallest valid one >= n.
inline int CanFdRoundUpLength(int n) {
  static constexpr int kLens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int l : kLens)
    if (l >= n) return l;
  return -1;
}

// Little-endian field access (CANopen is little-endian on the wire).
inline void PutU16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void PutU32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline uint16_t GetU16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
inline uint32_t GetU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

}  // namespace hndp::bridge
