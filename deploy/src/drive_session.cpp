#include "hndp/deploy/drive_session.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "hndp/bridge/candump_log.h"
#include "hndp/bridge/clock.h"
#include "hndp/bridge/inproc_bus.h"
#include "hndp/bridge/master.h"
#include "hndp/bridge/sim_bus.h"
#include "hndp/bridge/socketcan.h"
#include "hndp/bridge/streamer.h"
#include "hndp/deploy/bus_spec.h"
#include "hndp/deploy/program_dir.h"

namespace hndp::deploy {

using namespace hndp::bridge;

int StreamLog::cycles() const { return time.empty() ? 0 : int(time.size()); }

struct DriveSession::World {
  // sim: the drives on an in-process bus, paced by a virtual clock (as fast
  // as the program runs) or by the wall clock
  InProcBus bus;
  VirtualClock virtual_clock{1000000000};  // bus time starts at 1 s
  std::unique_ptr<InProcBusClock> wall_bus_clock;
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

std::string DefaultBusConfigPath() { return InstalledDataFile("panda_bus.json"); }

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

bool DriveSession::Fail(DriveStage stage, std::string message, std::string* error) {
  failed_stage_ = stage;
  *error = std::move(message);
  return false;
}

bool DriveSession::Open(const RobotModel& robot, const std::vector<std::string>& names,
                        double rate_hz, const DriveOptions& options, std::string* error) {
  World& w = *world_;
  failed_stage_ = DriveStage::kNone;
  BusSpec bus;
  if (!ParseBusSpec(options.bus, &bus, error)) return Fail(DriveStage::kConfig, *error, error);
  simulated_ = bus.kind == BusSpec::Kind::kSim;
  hold_s_ = options.hold_s;
  faults_ = options.sim_faults;
  if (!faults_.empty() && !simulated_)
    return Fail(DriveStage::kConfig, "--sim-fault: only with --bus sim", error);
  if (options.config) {
    config_ = *options.config;
  } else if (!options.bus_config.empty()) {
    if (!LoadBusConfig(options.bus_config, &config_, error))
      return Fail(DriveStage::kConfig, *error, error);
  } else if (simulated_) {
    config_ = SimBusConfig(robot, names);
  } else {
    const std::string path = DefaultBusConfigPath();
    if (path.empty())
      return Fail(DriveStage::kConfig,
                  "no bus config: pass --bus-config FILE (e.g. share/hndp/panda_bus.json)", error);
    if (!LoadBusConfig(path, &config_, error)) return Fail(DriveStage::kConfig, *error, error);
  }
  if (config_.joints != robot.dof)
    return Fail(DriveStage::kConfig,
                "bus config has " + std::to_string(config_.joints) +
                    " joints, the model's robot has " + std::to_string(robot.dof),
                error);
  for (int j = 0; j < robot.dof; ++j) {
    if (j < int(names.size()) && names[size_t(j)] != config_.joint[j].name)
      return Fail(DriveStage::kConfig,
                  "bus config joint " + std::to_string(j) + " is '" + config_.joint[j].name +
                      "', the model calls it '" + names[size_t(j)] + "'",
                  error);
    w.limits[j] = robot.limits[j];
  }

  if (simulated_) {
    if (!options.sim_start.empty() && int(options.sim_start.size()) != robot.dof)
      return Fail(DriveStage::kConfig,
                  "--sim-start needs " + std::to_string(robot.dof) + " values, got " +
                      std::to_string(options.sim_start.size()),
                  error);
    double q0[kMaxJoints];
    for (int j = 0; j < robot.dof; ++j)
      q0[j] = options.sim_start.empty() ? 0.5 * (robot.limits[j].q_min + robot.limits[j].q_max)
                                        : options.sim_start[size_t(j)];
    // The drives are powered (and send their boot-up) before the master
    // joins the bus, as on a robot that was switched on first.
    w.drives = std::make_unique<SimDriveBank>(w.bus, config_, w.limits, q0);
    if (options.sim_wall_clock) {
      w.wall_bus_clock = std::make_unique<InProcBusClock>(w.monotonic, w.bus);
      w.clock = w.wall_bus_clock.get();
    } else {
      w.bus.DriveWith(w.virtual_clock);
      w.clock = &w.virtual_clock;
    }
    w.drives->PowerOn(w.clock->Now());
    w.port = w.bus.AddEndpoint();
  } else {
    SocketCanOptions so;
    if (!w.socket.Open(bus.interface, so, error))
      return Fail(DriveStage::kTransport, *error, error);
    w.clock = &w.monotonic;
  }
  CanEndpoint* port = simulated_ ? static_cast<CanEndpoint*>(w.port) : &w.socket;
  if (!options.can_log.empty()) {
    // The log names the interface of the bus layout (sim: the one it stands in for).
    const std::string iface = simulated_ ? std::string(config_.interface) : bus.interface;
    if (!w.can_log.Open(options.can_log, iface, error))
      return Fail(DriveStage::kCanLog, *error, error);
    w.logged = std::make_unique<LoggingEndpoint>(*port, w.can_log, *w.clock);
    port = w.logged.get();
  }
  w.master = std::make_unique<CanopenMaster>(*port, *w.clock, config_, w.limits, rate_hz);
  dof_ = robot.dof;
  return true;
}

bool DriveSession::BringUp(std::string* error) {
  World& w = *world_;
  if (!w.master)
    return Fail(DriveStage::kBringUp, "drive bring-up: BringUp() before Open()", error);
  if (!w.master->Connect())
    return Fail(DriveStage::kBringUp,
                std::string("drive bring-up failed: ") + w.master->fault().message, error);
  measured_.resize(size_t(dof_));
  for (int j = 0; j < dof_; ++j) measured_[size_t(j)] = w.master->measured_rad(j);
  return true;
}

bool DriveSession::Enable(std::string* error) {
  if (!world_->master || measured_.empty())
    return Fail(DriveStage::kEnable, "drive bring-up failed: Enable() before BringUp()", error);
  if (!world_->master->Enable())
    return Fail(DriveStage::kEnable,
                std::string("drive bring-up failed: ") + world_->master->fault().message, error);
  enabled_ = true;
  return true;
}

void DriveSession::InjectDue(double t, StreamLog* log) {
  World& w = *world_;
  for (SimFault& f : faults_) {
    if (f.done || t < f.at) continue;
    f.done = true;
    if (f.kind == "busoff") {
      w.bus.InjectBusOff(w.port, 50 * kNsPerMs);
    } else {
      SimDrive& d = w.drives->drive(f.joint);
      if (f.kind == "emcy") d.InjectEmcy(canopen::kEmcyOverCurrent, w.clock->Now());
      if (f.kind == "heartbeat") d.InjectStopHeartbeat(true);
      if (f.kind == "freeze") d.InjectFreezePosition(true);
      if (f.kind == "drop") d.InjectDropFrames(true);
    }
    SimFault done = f;
    done.at = t;
    log->injected.push_back(done);
  }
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
  streamer_.store(&streamer);
  if (stop_requested_.load()) streamer.RequestStop();
  const int dof = w.master->joints();
  // Reserve the whole log up front: no allocation inside the cycle loop.
  const size_t max_cycles = size_t(trajectory.points) +
                            size_t(std::ceil(so.hold_s / w.master->period())) +
                            size_t(so.stop_cycles) + 16;
  log->time.reserve(max_cycles);
  log->target.reserve(max_cycles * size_t(dof));
  log->actual.reserve(max_cycles * size_t(dof));
  log->injected.reserve(faults_.size());
  const int64_t t0 = w.clock->Now();
  // Log every cycle that sent a trajectory target (the last one returns
  // kDone), none once a stop began; run the stop sequence to its end.
  bool stopping = false;
  for (;;) {
    const StreamState st = streamer.Step();
    const double t = double(w.clock->Now() - t0) * 1e-9;
    if (!stopping && (st == StreamState::kRunning || st == StreamState::kDone)) {
      log->time.push_back(t);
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
    }
    if (st != StreamState::kRunning && st != StreamState::kStopping) break;
    stopping = stopping || st == StreamState::kStopping;
    InjectDue(t, log);
  }
  streamer_.store(nullptr);
  log->wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  log->bus_cycles = streamer.cycle();
  log->jitter = streamer.jitter();
  enabled_ = false;  // the streamer ends with Shutdown (done) or quick stop + Disable voltage
  if (streamer.state() != StreamState::kDone || w.master->faulted()) {
    log->state = "faulted";
    log->fault = w.master->fault().message;
    return false;
  }
  log->state = "done";
  return true;
}

void DriveSession::RequestStop() {
  stop_requested_.store(true);
  if (Streamer* s = streamer_.load()) s->RequestStop();
}

void DriveSession::Wait(int64_t nanoseconds) {
  if (world_->clock) world_->clock->SleepUntil(world_->clock->Now() + nanoseconds);
}

bool DriveSession::Close(std::string* error) {
  if (enabled_ && world_->master && !world_->master->faulted())
    world_->master->SendControlwordAll(cia402::kCwShutdown);
  enabled_ = false;
  return world_->can_log.Close(error);
}

const FaultReport& DriveSession::fault() const {
  static const FaultReport kNone{};
  return world_->master ? world_->master->fault() : kNone;
}

double DriveSession::actual_rad(int joint) const {
  return world_->master ? world_->master->actual_rad(joint) : 0.0;
}

uint64_t DriveSession::clamped_targets() const {
  return world_->master ? world_->master->clamped_targets() : 0;
}

uint64_t DriveSession::can_log_frames() const { return world_->can_log.lines(); }

}  // namespace hndp::deploy
