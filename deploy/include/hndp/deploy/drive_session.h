// The drives as hndp-run, `hndp stream` and `hndp replay` use them: open a
// bus (simulated CiA 402 drives on the in-process bus, or SocketCAN),
// configure the drives and read the joint state with the drives still
// disabled, enable them only for a checked trajectory, stream it and log
// every cycle (target sent, position fed back).
//
//   DriveSession drives;
//   if (!drives.Open(model.robot(), names, rate_hz, options, &error) ||
//       !drives.BringUp(&error)) die(error);
//   q0 = drives.measured();            // drives configured, not enabled
//   ... infer from q0, check ...
//   if (!drives.Enable(&error)) die(error);
//   StreamLog log;
//   drives.Stream(trajectory, &log);   // log.state "done" | "faulted"
//   drives.Close(&error);              // CAN log renamed into place
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hndp/bridge/bus_config.h"
#include "hndp/bridge/fault.h"
#include "hndp/bridge/jitter.h"
#include "hndp/deploy/sim_fault.h"
#include "hndp/robot.h"
#include "hndp/trajectory.h"

namespace hndp::bridge {
class Streamer;
}

namespace hndp::deploy {

struct DriveOptions {
  std::string bus = "sim";  // bus_spec.h: "sim", "socketcan:can0" or "can0"
  std::string can_log;      // candump log of every frame sent and received; empty: none
  // Bus layout: `config` when given (already loaded and checked by the
  // caller), else the JSON file `bus_config`, else for sim one built from the
  // model (SimBusConfig) and for SocketCAN the shipped Panda layout.
  const bridge::BusConfig* config = nullptr;
  std::string bus_config;
  // sim: initial joint positions [rad]; empty: middle of each joint's range.
  std::vector<double> sim_start;
  // sim: pace the bus by the wall clock (as real drives would be) instead of
  // a virtual clock that runs as fast as the program.
  bool sim_wall_clock = false;
  // sim: faults to inject while streaming (hndp stream --sim-fault).
  std::vector<SimFault> sim_faults;
  double hold_s = 0.5;  // hold the last point this long after the trajectory
};

// Where Open() or Enable() stopped, for callers that word each differently.
enum class DriveStage { kNone, kConfig, kTransport, kCanLog, kBringUp, kEnable };

struct StreamLog {
  std::vector<double> time;       // [s] since the first cycle
  std::vector<double> target;     // cycles x dof [rad], sent
  std::vector<double> actual;     // cycles x dof [rad], position actual fed back in that cycle
  std::string state;              // "done" or "faulted"
  std::string fault;              // one line, empty when done
  double max_tracking_error = 0;  // max |target - actual| over the log [rad]
  int max_tracking_joint = 0;
  double wall_ms = 0;
  uint64_t bus_cycles = 0;         // cycles the streamer ran (hold and stop included)
  bridge::JitterSummary jitter{};  // wake-up lateness of the cycle loop
  std::vector<SimFault> injected;  // sim faults injected, `at` = bus time [s] they went in
  int cycles() const;
};

class DriveSession {
 public:
  DriveSession();
  ~DriveSession();
  DriveSession(const DriveSession&) = delete;
  DriveSession& operator=(const DriveSession&) = delete;

  // Opens the bus (and the CAN log) for drives in the layout the options
  // name; nothing is sent yet. `rate_hz`: bus cycle rate (the trajectory's
  // 1/period). On failure *error says why and failed_stage() where.
  bool Open(const RobotModel& robot, const std::vector<std::string>& joint_names, double rate_hz,
            const DriveOptions& options, std::string* error);
  // Configures every drive over SDO (NMT reset, mode 8, PDO mapping) and
  // reads its position. The drives stay pre-operational and disabled: no NMT
  // start, no controlword.
  bool BringUp(std::string* error);
  // Joint positions the drives reported in BringUp() [rad].
  const std::vector<double>& measured() const { return measured_; }
  // NMT start and the CiA 402 sequence to Operation enabled (after Open).
  bool Enable(std::string* error);
  bool enabled() const { return enabled_; }
  // Streams `trajectory` (starting at the measured position) to the end plus
  // the hold, or until a fault or RequestStop(); needs Enable(). True when it
  // ran to the end.
  bool Stream(const TrajectoryView& trajectory, StreamLog* log);
  // Signal safe: the running Stream() quick-stops at its next cycle.
  void RequestStop();
  // Lets the bus run this long more on the session's clock (the drives take
  // the last controlword, answer the last SYNC).
  void Wait(int64_t nanoseconds);
  // Switches enabled drives off (Shutdown); sends nothing to drives that were
  // never enabled. Then closes the CAN log (atomic rename); false + *error if
  // that fails. The destructor only closes the log.
  bool Close(std::string* error);

  const bridge::BusConfig& config() const { return config_; }
  bool simulated() const { return simulated_; }
  DriveStage failed_stage() const { return failed_stage_; }
  // The master's fault (bring-up, enable or stream); message empty if none.
  const bridge::FaultReport& fault() const;
  // Position the drives report now [rad]; targets the master had to clamp.
  double actual_rad(int joint) const;
  uint64_t clamped_targets() const;
  // Frames written to the CAN log so far.
  uint64_t can_log_frames() const;

 private:
  struct World;
  bool Fail(DriveStage stage, std::string message, std::string* error);
  void InjectDue(double t, StreamLog* log);
  std::unique_ptr<World> world_;
  bridge::BusConfig config_{};
  std::vector<double> measured_;
  std::vector<SimFault> faults_;
  std::atomic<bridge::Streamer*> streamer_{nullptr};
  std::atomic<bool> stop_requested_{false};
  DriveStage failed_stage_ = DriveStage::kNone;
  int dof_ = 0;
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
