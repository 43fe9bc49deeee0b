// The drives as hndp-run and `hndp replay` use them: open a bus (simulated
// CiA 402 drives on the in-process bus and a virtual clock, or SocketCAN),
// configure the drives and read the joint state with the drives still
// disabled, enable them only for a checked trajectory, stream it and log
// every cycle (target sent, position fed back).
//
//   DriveSession drives;
//   if (!drives.Open(model.robot(), names, rate_hz, options, &error)) die(error);
//   q0 = drives.measured();            // drives configured, not enabled
//   ... infer from q0, check ...
//   if (!drives.Enable(&error)) die(error);
//   StreamLog log;
//   drives.Stream(trajectory, &log);   // log.state "done" | "faulted"
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hndp/bridge/bus_config.h"
#include "hndp/robot.h"
#include "hndp/trajectory.h"

namespace hndp::deploy {

struct DriveOptions {
  std::string bus = "sim";  // bus_spec.h: "sim", "socketcan:can0" or "can0"
  std::string can_log;      // candump log of every frame sent and received; empty: none
  std::string bus_config;   // JSON file (bus_config.h); empty: sim builds one from the model
  std::vector<double>
      sim_start;        // sim: initial joint positions; empty: middle of each joint's range
  double hold_s = 0.5;  // hold the last point this long after the trajectory
};

struct StreamLog {
  std::vector<double> time;       // [s] since the first cycle
  std::vector<double> target;     // cycles x dof [rad], sent
  std::vector<double> actual;     // cycles x dof [rad], position actual fed back in that cycle
  std::string state;              // "done" or "faulted"
  std::string fault;              // one line, empty when done
  double max_tracking_error = 0;  // max |target - actual| over the log [rad]
  int max_tracking_joint = 0;
  double wall_ms = 0;
  int cycles() const;
};

class DriveSession {
 public:
  DriveSession();
  ~DriveSession();
  DriveSession(const DriveSession&) = delete;
  DriveSession& operator=(const DriveSession&) = delete;

  // Opens the bus, configures every drive over SDO (NMT reset, mode 8, PDO
  // mapping) and reads its position. The drives stay pre-operational and
  // disabled: no NMT start, no controlword. `rate_hz`: bus cycle rate (the
  // trajectory's 1/period).
  bool Open(const RobotModel& robot, const std::vector<std::string>& joint_names, double rate_hz,
            const DriveOptions& options, std::string* error);
  // Joint positions the drives reported when opened [rad].
  const std::vector<double>& measured() const { return measured_; }
  // NMT start and the CiA 402 sequence to Operation enabled (after Open).
  bool Enable(std::string* error);
  bool enabled() const { return enabled_; }
  // Streams `trajectory` (starting at the measured position) to the end plus
  // the hold, or until a fault; needs Enable(). True when it ran to the end.
  bool Stream(const TrajectoryView& trajectory, StreamLog* log);
  // Switches enabled drives off (Shutdown); sends nothing to drives that were
  // never enabled. Then closes the CAN log (atomic rename); false + *error if
  // that fails. The destructor only closes the log.
  bool Close(std::string* error);

  const bridge::BusConfig& config() const { return config_; }
  bool simulated() const { return simulated_; }

 private:
  struct World;
  std::unique_ptr<World> world_;
  bridge::BusConfig config_{};
  std::vector<double> measured_;
  bool simulated_ = true;
  bool enabled_ = false;
  double hold_s_ = 0.5;
};

// The shipped Panda bus layout, <exe dir>/../share/hndp/panda_bus.json
// (installed, and in the build tree); empty if it is not there.
std::string DefaultBusConfigPath();

// The sim bus layout for a robot: nodes 1..dof, joint names from the model,
// 2^20 counts per revolution, no offset.
bridge::BusConfig SimBusConfig(const RobotModel& robot,
                               const std::vector<std::string>& joint_names);

}  // namespace hndp::deploy
