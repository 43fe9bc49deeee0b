// Optional real-time setup for the streaming thread: SCHED_FIFO and
// mlockall(). Without the privilege (CAP_SYS_NICE / RLIMIT_RTPRIO,
// RLIMIT_MEMLOCK) it carries on and says why in a warning.
#pragma once

#include <string>

namespace hndp::bridge {

struct RealtimeResult {
  bool fifo = false;     // SCHED_FIFO active
  bool locked = false;   // memory locked
  std::string warnings;  // one line per thing that could not be done
};

// priority 1..99 (0 = leave the scheduler alone); lock_memory: mlockall(MCL_CURRENT|MCL_FUTURE).
RealtimeResult EnterRealtime(int priority, bool lock_memory);

}  // namespace hndp::bridge
