// Simulated drives on the in-process bus: one SimDrive per joint of a bus
// config, each on its own bus port, tuned from the joint limits (the sim
// drive can move a little faster than the limits so that limit-respecting
// trajectories are followed without lag-induced following errors).
#pragma once

#include <memory>

#include "hndp/bridge/bus_config.h"
#include "hndp/bridge/inproc_bus.h"
#include "hndp/bridge/sim_drive.h"
#include "hndp/robot.h"

namespace hndp::bridge {

class SimDriveBank {
 public:
  // q_initial_rad: start position per joint (nullptr = 0).
  SimDriveBank(InProcBus& bus, const BusConfig& config, const JointLimits* limits,
               const double* q_initial_rad, bool start_in_fault = false);
  ~SimDriveBank();
  int size() const { return count_; }
  SimDrive& drive(int joint);
  InProcPort* port(int joint);
  // Applies power to all drives now (boot-up follows).
  void PowerOn(int64_t now_ns);

 private:
  struct Node;
  std::unique_ptr<Node> nodes_[kMaxNodes];
  int count_ = 0;
};

}  // namespace hndp::bridge
