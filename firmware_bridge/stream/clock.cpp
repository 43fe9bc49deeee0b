#include "hndp/bridge/clock.h"

#include <cerrno>
#include <ctime>

namespace hndp::bridge {

int64_t MonotonicClock::Now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void MonotonicClock::SleepUntil(int64_t t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / kNsPerS);
  ts.tv_nsec = static_cast<long>(t % kNsPerS);
  // Absolute deadline: an interrupted sleep simply resumes toward the same instant.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void VirtualClock::SleepUntil(int64_t t) {
  const int64_t target = t + wake_latency_;
  if (target > now_) now_ = target;
  if (hook_ != nullptr) hook_(hook_ctx_, now_);
}

}  // namespace hndp::bridge
