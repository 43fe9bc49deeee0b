// Test rig: 7 simulated Panda drives + the master on an in-process bus,
// driven by a virtual clock. Shared by the bridge suites.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "hndp/bridge/bus_config.h"
#include "hndp/bridge/inproc_bus.h"
#include "hndp/bridge/master.h"
#include "hndp/bridge/sim_bus.h"
#include "hndp/bridge/streamer.h"
#include "hndp/kinematics.h"

namespace hndp::bridge::test {

inline BusConfig PandaConfig() {
  BusConfig c;
  std::string err;
  if (!LoadBusConfig(HNDP_BRIDGE_DEFAULT_CONFIG, &c, &err)) throw std::runtime_error(err);
  return c;
}

inline std::vector<JointLimits> PandaLimits() {
  const RobotModel r = PandaRobot();
  return std::vector<JointLimits>(r.limits, r.limits + r.dof);
}

// Minimum-jerk motion from `a` to `b` over `points` samples at `period`:
// starts and ends at rest, within the Panda limits for moderate distances.
inline std::vector<float> MinJerk(const double* a, const double* b, int dof, int points) {
  std::vector<float> q(static_cast<size_t>(points * dof));
  for (int i = 0; i < points; ++i) {
    const double s = static_cast<double>(i + 1) / points;
    const double m = 10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s;
    for (int j = 0; j < dof; ++j)
      q[static_cast<size_t>(i * dof + j)] = static_cast<float>(a[j] + (b[j] - a[j]) * m);
  }
  return q;
}

struct Rig {
  explicit Rig(double rate = 50.0, BusConfig config = PandaConfig(), const double* q0 = kPandaHome,
               bool start_in_fault = false)
      : cfg(config), limits(PandaLimits()) {
    bus.DriveWith(clock);
    drives = std::make_unique<SimDriveBank>(bus, cfg, limits.data(), q0, start_in_fault);
    port = bus.AddEndpoint();
    drives->PowerOn(clock.Now());
    clock.SleepUntil(clock.Now() + 10 * kNsPerMs);  // power-on boot-up messages are out
    master = std::make_unique<CanopenMaster>(*port, clock, cfg, limits.data(), rate);
  }
  VirtualClock clock{1000000000};
  InProcBus bus;
  BusConfig cfg;
  std::vector<JointLimits> limits;
  std::unique_ptr<SimDriveBank> drives;
  InProcPort* port = nullptr;
  std::unique_ptr<CanopenMaster> master;
};

}  // namespace hndp::bridge::test
