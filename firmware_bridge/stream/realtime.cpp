#include "hndp/bridge/realtime.h"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace hndp::bridge {

RealtimeResult EnterRealtime(int priority, bool lock_memory) {
  RealtimeResult r;
  if (priority > 0) {
    sched_param sp{};
    sp.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      r.fifo = true;
    } else {
      r.warnings += std::string("warning: SCHED_FIFO priority ") + std::to_string(priority) +
                    " not permitted (" + std::strerror(errno) +
                    "); running with normal scheduling, expect more jitter "
                    "(grant CAP_SYS_NICE or raise RLIMIT_RTPRIO)\n";
    }
  }
  if (lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.locked = true;
    } else {
      r.warnings += std::string("warning: mlockall failed (") + std::strerror(errno) +
                    "); page faults may delay cycles (raise RLIMIT_MEMLOCK)\n";
    }
  }
  return r;
}

}  // namespace hndp::bridge
