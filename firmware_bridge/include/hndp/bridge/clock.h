// Time source of the bridge. Everything that waits (SDO replies, boot-up,
// the streaming deadline loop) goes through a Clock, so tests run the whole
// protocol on a virtual clock: fast and deterministic.
#pragma once

#include <cstdint>

namespace hndp::bridge {

inline constexpr int64_t kNsPerMs = 1000000;
inline constexpr int64_t kNsPerS = 1000000000;

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic time [ns].
  virtual int64_t Now() = 0;
  // Blocks until Now() >= t (absolute). Returns immediately if t is past.
  virtual void SleepUntil(int64_t t) = 0;
};

// CLOCK_MONOTONIC with clock_nanosleep(TIMER_ABSTIME): absolute deadlines do
// not drift when a cycle runs long.
class MonotonicClock final : public Clock {
 public:
  int64_t Now() override;
  void SleepUntil(int64_t t) override;
};

// Time advances only when someone sleeps. Optional hook runs after each
// advance (the in-process bus uses it to deliver delayed frames and tick the
// simulated drives).
class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(int64_t start = 0) : now_(start) {}
  int64_t Now() override { return now_; }
  void SleepUntil(int64_t t) override;
  // Adds a fixed latency to every SleepUntil (simulates a late wake-up).
  void set_wake_latency(int64_t ns) { wake_latency_ = ns; }
  using Hook = void (*)(void* ctx, int64_t now);
  void set_hook(Hook hook, void* ctx) {
    hook_ = hook;
    hook_ctx_ = ctx;
  }

 private:
  int64_t now_;
  int64_t wake_latency_ = 0;
  Hook hook_ = nullptr;
  void* hook_ctx_ = nullptr;
};

}  // namespace hndp::bridge
