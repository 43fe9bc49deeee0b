#include "hndp/deploy/drive_session.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <unistd.h>

#include "hndp/bridge/candump_log.h"
#include "hndp/bridge/clock.h"
#include "hndp/bridge/inproc_bus.h"
#include "hndp/bridge/master.h"
#include "hndp/bridge/sim_bus.h"
#include "hndp/bridge/socketcan.h"
#include "hndp/bridge/streamer.h"
#include "hndp/deploy/bus_spec.h"

namespace hndp::deploy {

using namespace hndp::bridge;

int StreamLog::cycles() const { return time.empty() ? 0 : int(time.size()); }

struct DriveSession::World {
  // sim
  InProcBus bus;
  VirtualClock virtual_clock;
  std::unique_ptr<SimDriveBank> drives;
  InProcPort* port = nullptr;
  // real
  SocketCanEndpoint socket;
  MonotonicClock monotonic;
  // --log: wraps the master's port
  CandumpWriter can_log;
  std::unique_ptr<LoggingEndpoint> logged;
  std::unique_ptr<CanopenMaster> master;
  JointLimits limits[kMaxJoints];
  Clock* clock = nullptr;
};

std::string DefaultBusConfigPath() {
  // Installed: <prefix>/bin/hndp-run -> <prefix>/share/hndp/panda_bus.json;
  // the build tree has the same layout (build/tools/share/hndp).
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    exe[n] = '\0';
    std::string dir(exe);
    dir = dir.substr(0, dir.find_last_of('/'));
    const std::string installed = dir + "/../share/hndp/panda_bus.json";
    if (::access(installed.c_str(), R_OK) == 0) return installed;
  }
  return "";
}

BusConfig SimBusConfig(const RobotModel& robot, const std::vector<std::string>& names) {
  BusConfig c;
  std::snprintf(c.interface, sizeof c.interface, "sim");
  c.joints = robot.dof;
  for (int j = 0; j < robot.dof; ++j) {
    JointMapping& m = c.joint[j];
    std::snprintf(m.name, sizeof m.name, "%s",
                  j < int(names.size()) ? names[size_t(j)].c_str() : "j");
    m.node_id = uint8_t(j + 1);
    m.counts_per_rad = double(1 << 20) / (2 * M_PI);
    m.offset_counts = 0;
    m.direction = 1;
  }
  return c;
}

DriveSession::DriveSession() : world_(std::make_unique<World>()) {}
DriveSession::~DriveSession() {
  std::string ignored;
  world_->can_log.Close(&ignored);
}

bool DriveSession::Open(const RobotModel& robot, const std::vector<std::string>& names,
                        double rate_hz, const DriveOptions& options, std::string* error) {
  World& w = *world_;
  BusSpec bus;
  if (!ParseBusSpec(options.bus, &bus, error)) return false;
  simulated_ = bus.kind == BusSpec::Kind::kSim;
  hold_s_ = options.hold_s;
  if (!options.bus_config.empty()) {
    if (!LoadBusConfig(options.bus_config, &config_, error)) return false;
  } else if (simulated_) {
    config_ = SimBusConfig(robot, names);
  } else {
    const std::string path = DefaultBusConfigPath();
    if (path.empty()) {
      *error = "no bus config: pass --bus-config FILE (e.g. share/hndp/panda_bus.json)";
      return false;
    }
    if (!LoadBusConfig(path, &config_, error)) return false;
  }
  if (config_.joints != robot.dof) {
    *error = "bus config has " + std::to_string(config_.joints) +
             " joints, the model's robot has " + std::to_string(robot.dof);
    return false;
  }
  for (int j = 0; j < robot.dof; ++j) {
    if (j < int(names.size()) && names[size_t(j)] != config_.joint[j].name) {
      *error = "bus config joint " + std::to_string(j) + " is '" + config_.joint[j].name +
               "', the model calls it '" + names[size_t(j)] + "'";
      return false;
    }
    w.limits[j] = robot.limits[j];
  }

  if (simulated_) {
    double q0[kMaxJoints];
    for (int j = 0; j < robot.dof; ++j) {
      if (!options.sim_start.empty()) {
        if (int(options.sim_start.size()) != robot.dof) {
          *error = "--sim-start needs " + std::to_string(robot.dof) + " values, got " +
                   std::to_string(options.sim_start.size());
          return false;
        }
        q0[j] = options.sim_start[size_t(j)];
      } else {
        q0[j] = 0.5 * (robot.limits[j].q_min + robot.limits[j].q_max);
      }
    }
    w.bus.DriveWith(w.virtual_clock);
    w.drives = std::make_unique<SimDriveBank>(w.bus, config_, w.limits, q0);
    w.port = w.bus.AddEndpoint();
    w.drives->PowerOn(w.virtual_clock.Now());
    w.clock = &w.virtual_clock;
  } else {
    SocketCanOptions so;
    if (!w.socket.Open(bus.interface, so, error)) return false;
    w.clock = &w.monotonic;
  }
  CanEndpoint* port = simulated_ ? static_cast<CanEndpoint*>(w.port) : &w.socket;
  if (!options.can_log.empty()) {
    if (!w.can_log.Open(options.can_log, bus.interface, error)) return false;
    w.logged = std::make_unique<LoggingEndpoint>(*port, w.can_log, *w.clock);
    port = w.logged.get();
  }
  w.master = std::make_unique<CanopenMaster>(*port, *w.clock, config_, w.limits, rate_hz);
  if (!w.master->Connect()) {
    *error = std::string("drive bring-up failed: ") + w.master->fault().message;
    return false;
  }
  measured_.resize(size_t(robot.dof));
  for (int j = 0; j < robot.dof; ++j) measured_[size_t(j)] = w.master->measured_rad(j);
  return true;
}

bool DriveSession::Enable(std::string* error) {
  if (!world_->master) {
    *error = "drive bring-up failed: Enable() before Open()";
    return false;
  }
  if (!world_->master->Enable()) {
    *error = std::string("drive bring-up failed: ") + world_->master->fault().message;
    return false;
  }
  enabled_ = true;
  return true;
}

bool DriveSession::Stream(const TrajectoryView& trajectory, StreamLog* log) {
  World& w = *world_;
  *log = StreamLog();
  if (!enabled_) {
    log->state = "faulted";
    log->fault = "the drives are not enabled (DriveSession::Enable)";
    return false;
  }
  const auto t_start = std::chrono::steady_clock::now();
  StreamOptions so;
  so.hold_s = hold_s_;
  Streamer streamer(*w.master, *w.clock, so);
  TrajectoryFeed feed(trajectory);
  streamer.Start(feed);
  const int dof = w.master->joints();
  // Reserve the whole log up front: no allocation inside the cycle loop.
  const size_t max_cycles = size_t(trajectory.points) +
                            size_t(std::ceil(so.hold_s / w.master->period())) +
                            size_t(so.stop_cycles) + 16;
  log->time.reserve(max_cycles);
  log->target.reserve(max_cycles * size_t(dof));
  log->actual.reserve(max_cycles * size_t(dof));
  const int64_t t0 = w.clock->Now();
  // Log every cycle that sent a trajectory target (the last one returns kDone).
  for (;;) {
    const StreamState st = streamer.Step();
    if (st != StreamState::kRunning && st != StreamState::kDone) break;
    log->time.push_back(double(w.clock->Now() - t0) * 1e-9);
    const double* q = streamer.last_target();
    for (int j = 0; j < dof; ++j) {
      const double actual = w.master->actual_rad(j);
      log->target.push_back(q[j]);
      log->actual.push_back(actual);
      const double err = std::fabs(q[j] - actual);
      if (err > log->max_tracking_error) {
        log->max_tracking_error = err;
        log->max_tracking_joint = j;
      }
    }
    if (st == StreamState::kDone) break;
  }
  // Let the stop sequence (if any) finish.
  while (streamer.state() != StreamState::kDone && streamer.state() != StreamState::kFaulted &&
         streamer.state() != StreamState::kIdle)
    streamer.Step();
  log->wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  enabled_ = false;  // the streamer ends with Shutdown (done) or quick stop + Disable voltage
  if (w.master->faulted()) {
    log->state = "faulted";
    log->fault = w.master->fault().message;
    return false;
  }
  log->state = "done";
  return true;
}

bool DriveSession::Close(std::string* error) {
  if (enabled_ && world_->master && !world_->master->faulted())
    world_->master->SendControlwordAll(cia402::kCwShutdown);
  enabled_ = false;
  return world_->can_log.Close(error);
}

}  // namespace hndp::deploy
