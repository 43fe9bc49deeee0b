// `hndp stream`: bring CiA 402 drives up and stream a trajectory to them —
// inferred by a model from one image (--model --image) or read from a CSV
// (--trajectory) — over SocketCAN or onto 7 simulated drives (--bus sim).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli.h"
#include "hndp/bridge/bus_load.h"
#include "hndp/bridge/realtime.h"
#include "hndp/deploy/bus_spec.h"
#include "hndp/deploy/drive_session.h"
#include "hndp/deploy/sim_fault.h"
#include "hndp/deploy/trajectory_csv.h"
#include "hndp/io/comma_list.h"
#include "hndp/io/input_range.h"
#include "hndp/kinematics.h"
#include "hndp/model.h"
#include "hndp/policy.h"
#include "hndp/safety.h"
#include "hndp/trainer/image_file.h"

namespace {

using hndp::cli::UserError;
namespace hb = hndp::bridge;
using hndp::deploy::CsvTrajectory;
using hndp::deploy::kMaxHoldSeconds;
using hndp::deploy::kMaxPeriod;
using hndp::deploy::kMinPeriod;
using hndp::deploy::SimFault;

struct StreamCliOptions {
  std::string model, image, trajectory, bus = "sim", config, log;
  double rate = 50.0, hold = 1.0, period = 0.02, max_bus_load = -1;
  int priority = 0;
  bool lock_memory = false, virtual_time = false;
  std::string sim_start;
  std::vector<std::string> sim_faults;
};

// Ctrl-C while streaming: quick stop (the session's stop is signal safe).
std::atomic<hndp::deploy::DriveSession*> g_drives{nullptr};
extern "C" void OnSigint(int) {
  if (hndp::deploy::DriveSession* d = g_drives.load()) d->RequestStop();
}

void PrintViolations(const hndp::SafetyReport& r, const char* const* names) {
  std::fprintf(stderr,
               "hndp: unsafe trajectory: %d limit violation(s), nothing streamed; first %d:\n",
               r.violation_count, r.reported);
  char line[200];
  for (int i = 0; i < r.reported; ++i) {
    hndp::FormatViolation(r.violations[i], names[r.violations[i].joint], line, sizeof line);
    std::fprintf(stderr, "  %s\n", line);
  }
}

void RunStream(const StreamCliOptions& o) {
  // ---- inputs that need no bus
  if (o.model.empty() == o.trajectory.empty())
    throw UserError("give either --model with --image, or --trajectory");
  if (!o.model.empty() && o.image.empty()) throw UserError("--model needs --image");
  if (!(o.rate >= 1.0 && o.rate <= 1000.0)) throw UserError("--rate: must be in 1..1000 Hz");
  // Ceilings before any work (docs/BRIDGE.md): a typed 1e9 is an error, not std::bad_alloc.
  if (const std::string bad = hndp::io::OutOfRange(o.hold, 0, kMaxHoldSeconds); !bad.empty())
    throw UserError("--hold: " + bad + " s");
  if (const std::string bad = hndp::io::OutOfRange(o.period, kMinPeriod, kMaxPeriod); !bad.empty())
    throw UserError("--period: " + bad + " s");

  hb::BusConfig cfg;
  std::string err;
  const std::string config_path =
      o.config.empty() ? hndp::deploy::DefaultBusConfigPath() : o.config;
  if (config_path.empty())
    throw UserError("no bus config: pass --config FILE (e.g. share/hndp/panda_bus.json)");
  if (!hb::LoadBusConfig(config_path, &cfg, &err)) throw UserError(err);
  if (o.max_bus_load > 0) cfg.max_bus_load = o.max_bus_load;

  std::shared_ptr<hndp::Model> model;
  hndp::RobotModel robot = hndp::PandaRobot();
  if (!o.model.empty()) {
    model = hndp::cli::LoadModel(o.model);
    robot = model->robot();
  }
  if (robot.dof != cfg.joints)
    throw UserError(config_path + ": " + std::to_string(cfg.joints) + " joints, the robot has " +
                    std::to_string(robot.dof));
  std::vector<const char*> names(static_cast<size_t>(cfg.joints));
  for (int j = 0; j < cfg.joints; ++j) names[static_cast<size_t>(j)] = cfg.joint[j].name;
  if (model)  // the drives must be the joints the model plans for, in its order
    for (int j = 0; j < cfg.joints; ++j)
      if (std::string(cfg.joint[j].name) != model->joint_name(j))
        throw UserError(config_path + ": joints[" + std::to_string(j) + "].name: '" +
                        cfg.joint[j].name + "', the model's joint " + std::to_string(j) + " is '" +
                        model->joint_name(j) + "'");

  // The same --bus forms as hndp-run: sim, socketcan:can0, can0.
  hndp::deploy::BusSpec bus_spec;
  if (!hndp::deploy::ParseBusSpec(o.bus, &bus_spec, &err))
    throw UserError("--bus " + o.bus + ": " + err);
  std::vector<SimFault> faults = hndp::deploy::ParseSimFaults(o.sim_faults, cfg);
  if (!faults.empty() && bus_spec.kind != hndp::deploy::BusSpec::Kind::kSim)
    throw UserError("--sim-fault: only with --bus sim");
  CsvTrajectory csv;
  if (!o.trajectory.empty())
    csv = hndp::deploy::ReadTrajectoryCsv(o.trajectory, cfg.joints, o.period);
  cv::Mat image;
  if (model) {
    const int ch = model->image().channels;
    try {
      image =
          hndp::trainer::ReadImageFile(o.image, ch == 1 ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    } catch (const hndp::trainer::ImageFileError& e) {
      throw UserError(e.what());
    }
    if (ch == 3) cv::cvtColor(image, image, cv::COLOR_BGR2RGB);
  }

  // ---- the drives: configured and read, still disabled (hndp::deploy)
  if (o.virtual_time && bus_spec.kind != hndp::deploy::BusSpec::Kind::kSim)
    throw UserError("--virtual-time: only with --bus sim");
  hndp::deploy::DriveOptions dopt;
  dopt.bus = o.bus;
  dopt.config = &cfg;
  dopt.can_log = o.log;
  dopt.sim_wall_clock = !o.virtual_time;
  dopt.sim_faults = faults;
  dopt.hold_s = o.hold;
  if (bus_spec.kind == hndp::deploy::BusSpec::Kind::kSim) {
    dopt.sim_start.assign(static_cast<size_t>(cfg.joints), 0.0);
    if (!o.sim_start.empty()) {
      dopt.sim_start = hndp::io::ParseNumberList(o.sim_start, "--sim-start");
      if (static_cast<int>(dopt.sim_start.size()) != cfg.joints)
        throw UserError("--sim-start: expected " + std::to_string(cfg.joints) + " values, got " +
                        std::to_string(dopt.sim_start.size()));
    } else if (!o.trajectory.empty()) {
      dopt.sim_start.assign(csv.q.begin(), csv.q.begin() + cfg.joints);  // its first point
    } else {
      for (int j = 0; j < cfg.joints && j < hndp::kPandaDof; ++j)
        dopt.sim_start[static_cast<size_t>(j)] = hndp::kPandaHome[j];
    }
  }
  hndp::deploy::DriveSession drives;
  std::vector<std::string> joint_names(names.begin(), names.end());
  if (!drives.Open(robot, joint_names, o.rate, dopt, &err)) {
    if (drives.failed_stage() == hndp::deploy::DriveStage::kTransport)
      throw UserError("--bus " + o.bus + ": " + err);
    throw UserError(err);
  }
  const hb::BusLoad load = hb::EstimateBusLoad(cfg, o.rate);
  std::printf(
      "bus:        %s, %d nodes, %u kbit/s, %.0f Hz: estimated load %.1f%% (worst-case stuffing, "
      "limit %.0f%%)\n",
      o.bus.c_str(), cfg.joints, cfg.bitrate / 1000, o.rate, 100 * load.load,
      100 * cfg.max_bus_load);
  // The master's fault in the words of `hndp stream`: "bring-up: <why> [<cause>]".
  auto fail = [&](const char* stage) {
    const hb::FaultReport& f = drives.fault();
    throw UserError(std::string(stage) + ": " + f.message + " [" + hb::FaultCauseName(f.cause) +
                    "]");
  };
  if (!drives.BringUp(&err)) fail("bring-up");
  const std::vector<double>& q0 = drives.measured();
  std::printf("joint state:");
  for (int j = 0; j < cfg.joints; ++j)
    std::printf(" %s=%.4f", cfg.joint[j].name, q0[static_cast<size_t>(j)]);
  std::printf(" rad\n");

  // ---- the trajectory: infer or CSV, then the safety check
  hndp::TrajectoryView traj;
  std::unique_ptr<hndp::Policy> policy;
  hndp::SafetyReport report;
  if (model) {
    hndp::Status s = hndp::Policy::Create(model, &policy);
    if (!s.ok()) throw UserError(s.message());
    s = policy->Infer(
        hndp::ImageView{image.data, image.cols, image.rows, image.channels(), image.step[0]},
        hndp::JointState{q0.data(), nullptr, cfg.joints}, &traj);
    if (s.code() == hndp::StatusCode::kUnsafeTrajectory) {
      PrintViolations(policy->safety_report(), names.data());
      throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
    }
    if (!s.ok())
      throw UserError(std::string(s.message()) + " [" + hndp::StatusCodeName(s.code()) + "]");
    report = policy->safety_report();
    std::printf("trajectory: %d points x %d joints at %.0f Hz from %s (infer on %s)\n", traj.points,
                traj.dof, 1.0 / traj.period, o.model.c_str(), o.image.c_str());
  } else {
    traj.points = csv.points;
    traj.dof = csv.dof;
    traj.period = csv.period;
    traj.position = csv.q.data();
    if (!hndp::CheckTrajectory(robot, traj, q0.data(), nullptr, {}, &report)) {
      PrintViolations(report, names.data());
      throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
    }
    std::printf("trajectory: %d points x %d joints at %.0f Hz from %s\n", traj.points, traj.dof,
                1.0 / traj.period, o.trajectory.c_str());
  }
  std::printf(
      "safety:     ok (position, velocity, acceleration, jerk; starts at the measured state)\n");

  // ---- enable, stream
  const hb::RealtimeResult rt = hb::EnterRealtime(o.priority, o.lock_memory);
  if (!rt.warnings.empty()) std::fprintf(stderr, "hndp: %s", rt.warnings.c_str());
  if (!drives.Enable(&err)) fail("enable");
  g_drives.store(&drives);
  auto previous = std::signal(SIGINT, OnSigint);
  hndp::deploy::StreamLog streamed;
  const bool done = drives.Stream(traj, &streamed);
  std::signal(SIGINT, previous);
  g_drives.store(nullptr);
  for (const SimFault& f : streamed.injected)
    std::printf("injected:   %s at t = %.3f s\n", f.kind.c_str(), f.at);
  // Let the final controlword reach the drives before the summary.
  drives.Wait(static_cast<int64_t>(2e9 / o.rate));

  // ---- summary
  const hb::JitterSummary& js = streamed.jitter;
  std::printf(
      "streamed:   %llu cycles (%.2f s at %.0f Hz, cubic Hermite between %.0f Hz points), %llu "
      "clamped targets\n",
      static_cast<unsigned long long>(streamed.bus_cycles), streamed.bus_cycles / o.rate, o.rate,
      1.0 / traj.period, static_cast<unsigned long long>(drives.clamped_targets()));
  std::printf(
      "jitter:     wake-up lateness min %.1f us, median %.1f us, p99 %.1f us, max %.1f us, %lld "
      "overruns (%s%s)\n",
      js.min_us, js.median_us, js.p99_us, js.max_us, static_cast<long long>(js.overruns),
      o.virtual_time ? "virtual time" : (rt.fifo ? "SCHED_FIFO" : "SCHED_OTHER"),
      rt.locked ? ", memory locked" : "");
  double worst = 0;
  int worst_joint = 0;
  for (int j = 0; j < cfg.joints; ++j) {
    const double e = std::fabs(drives.actual_rad(j) - traj.q(traj.points - 1, j));
    if (e > worst) worst = e, worst_joint = j;
  }
  if (done) {
    std::printf(
        "final:      all %d drives at the last point (largest error %.2e rad on %s = %.1f counts); "
        "drives switched off (0x06)\n",
        cfg.joints, worst, cfg.joint[worst_joint].name,
        worst * cfg.joint[worst_joint].counts_per_rad);
  }
  const uint64_t frames = drives.can_log_frames();
  if (!drives.Close(&err)) throw UserError(err);
  if (!o.log.empty())
    std::printf("log:        %s (%llu frames, candump -l format)\n", o.log.c_str(),
                static_cast<unsigned long long>(frames));
  if (!done) {
    const hb::FaultReport& f = drives.fault();
    std::fprintf(stderr,
                 "hndp: stream stopped at cycle %llu: %s [%s]; quick stop sent to all nodes, then "
                 "disable voltage\n",
                 static_cast<unsigned long long>(f.cycle), f.message, hb::FaultCauseName(f.cause));
    throw hndp::cli::ExitWith{hndp::cli::kExitFailure};
  }
}

hndp::cli::Registrar reg("stream", [](CLI::App& app) {
  auto o = std::make_shared<StreamCliOptions>();
  auto* s = app.add_subcommand(
      "stream", "bring CiA 402 drives up and stream a trajectory (CSP, mode 8) over CAN");
  s->add_option(
      "--model", o->model,
      "model file (.hndp): infer the trajectory from --image and the measured joint state");
  s->add_option("--image", o->image, "camera image (PNG/JPEG) for --model");
  s->add_option("--trajectory", o->trajectory,
                "trajectory CSV instead of a model: header 't,j1..' or 'k,q_0..'");
  s->add_option("--period", o->period, "time between points of a 'k' CSV [s]")
      ->capture_default_str();
  s->add_option("--bus", o->bus,
                "'sim' (7 simulated drives, in-process), socketcan:<iface> or <iface> (can0)")
      ->capture_default_str();
  s->add_option("--config", o->config,
                "bus config JSON (default: the shipped Panda layout, nodes 1-7)");
  s->add_option("--rate", o->rate, "cycle rate [Hz], 1..1000")->capture_default_str();
  s->add_option("--hold", o->hold, "hold the final pose this long before switching off [s]")
      ->capture_default_str();
  s->add_option("--log", o->log, "record every frame in candump -l format");
  s->add_option("--max-bus-load", o->max_bus_load,
                "override the config's bus-load limit (fraction, e.g. 0.8)")
      ->check(CLI::Range(0.01, 1.0));
  s->add_option("--rt-priority", o->priority, "SCHED_FIFO priority 1..99 (0 = normal scheduling)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  s->add_flag("--lock-memory", o->lock_memory, "mlockall() before streaming");
  s->add_flag("--virtual-time", o->virtual_time,
              "--bus sim only: run on a virtual clock (as fast as possible)");
  s->add_option("--sim-fault", o->sim_faults,
                "--bus sim: inject a fault, KIND:NODE:T (emcy, heartbeat, freeze, drop) or "
                "busoff:T [s]; repeatable");
  s->add_option("--sim-start", o->sim_start,
                "--bus sim: start position of the simulated drives, comma separated [rad]");
  s->callback([o] { RunStream(*o); });
});

}  // namespace
