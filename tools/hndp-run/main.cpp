// hndp-run — the controller binary: one image in, one checked trajectory
// streamed to the drives, one run appended to a recording.
//
//   hndp-run --model scoop.hndp --image scene.png --bus sim --record recordings/scoop
//
// Steps: load + verify the model; read the image; open the bus and configure
// the drives, which report the joint state while still disabled;
// Policy::Infer; the safety check (inside Infer); only for a safe
// trajectory: enable the drives and stream; append the run to the recording
// (atomic). Bad input (model, image, bus name) stops before the first frame
// is sent; nothing enables a drive before the trajectory has passed the
// check. Exit 0: streamed to the end; 1: refused (unsafe) or a drive fault;
// 2: bad input or bring-up failure; 3: internal error.
//
// Runtime + firmware bridge only: builds with HNDP_RUNTIME_ONLY (no OpenCV,
// Ceres, CLI11 or nlohmann CMake packages), hence the small argv parser.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "hndp/deploy/bus_spec.h"
#include "hndp/deploy/drive_session.h"
#include "hndp/deploy/image_io.h"
#include "hndp/deploy/model_message.h"
#include "hndp/io/comma_list.h"
#include "hndp/io/error.h"
#include "hndp/io/utc_clock.h"
#include "hndp/model.h"
#include "hndp/policy.h"
#include "hndp/recording.h"
#include "hndp/safety.h"
#include "hndp/version.h"

namespace {

constexpr int kExitOk = 0, kExitRefused = 1, kExitUsage = 2, kExitInternal = 3;

const char kUsage[] =
    "usage: hndp-run --model FILE (--image FILE | --camera DEV) [options]\n"
    "\n"
    "Runs one inference on the controller: reads the joint state from the drives,\n"
    "infers a trajectory from the image, checks it against the robot's limits,\n"
    "streams it (CiA 402 cyclic synchronous position) and records the run.\n"
    "\n"
    "  --model FILE        .hndp model\n"
    "  --image FILE        PNG or JPEG image\n"
    "  --camera DEV        grab one frame from a V4L2 camera (/dev/video0 or 0; OpenCV builds)\n"
    "  --bus NAME          sim (simulated drives, default), socketcan:can0 or can0 (SocketCAN)\n"
    "  --log FILE          candump log of every CAN frame sent and received\n"
    "  --bus-config FILE   bus layout JSON (nodes, counts/rad); sim default: built from the model\n"
    "  --sim-start Q,...   sim: initial joint positions [rad] (default: middle of each range)\n"
    "  --record DIR        append the run to this recording (created if absent)\n"
    "  --no-stream         infer and check only; nothing is sent to the drives\n"
    "  --limit-scale S     scale velocity/acceleration/jerk limits by S (0 < S <= 1)\n"
    "  --quiet             only errors\n"
    "  --version, --help\n";

struct Args {
  std::string model, image, camera, bus = "sim", bus_config, record, can_log;
  std::vector<double> sim_start;
  bool stream = true, quiet = false;
  double limit_scale = 1.0;
};

[[noreturn]] void Usage(const std::string& message) {
  std::fflush(stdout);  // progress lines before the error when both go to one pipe
  std::fprintf(stderr, "hndp-run: error: %s\n(see hndp-run --help)\n", message.c_str());
  std::exit(kExitUsage);
}

[[noreturn]] void Fail(const std::string& message) {
  std::fflush(stdout);
  std::fprintf(stderr, "hndp-run: error: %s\n", message.c_str());
  std::exit(kExitUsage);
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(flag + " needs a value");
      return argv[++i];
    };
    if (flag == "--help" || flag == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(kExitOk);
    } else if (flag == "--version") {
      std::printf("hndp-run %s\n", hndp::Version());
      std::exit(kExitOk);
    } else if (flag == "--model") {
      a.model = value();
    } else if (flag == "--image") {
      a.image = value();
    } else if (flag == "--camera") {
      a.camera = value();
    } else if (flag == "--bus") {
      a.bus = value();
    } else if (flag == "--log") {
      a.can_log = value();
    } else if (flag == "--bus-config") {
      a.bus_config = value();
    } else if (flag == "--sim-start") {
      try {
        a.sim_start = hndp::io::ParseNumberList(value(), "--sim-start");
      } catch (const hndp::InputError& e) {
        Usage(e.what());
      }
    } else if (flag == "--record") {
      a.record = value();
    } else if (flag == "--no-stream") {
      a.stream = false;
    } else if (flag == "--quiet") {
      a.quiet = true;
    } else if (flag == "--limit-scale") {
      const std::string v = value();
      char* end = nullptr;
      a.limit_scale = std::strtod(v.c_str(), &end);
      if (*end != '\0' || !(a.limit_scale > 0 && a.limit_scale <= 1))
        Usage("--limit-scale: '" + v + "' is not in (0, 1]");
    } else {
      Usage("unknown option '" + flag + "'");
    }
  }
  if (a.model.empty()) Usage("--model is required");
  if (a.image.empty() == a.camera.empty())
    Usage("give exactly one of --image FILE or --camera DEV");
  hndp::deploy::BusSpec bus;
  std::string error;
  if (!hndp::deploy::ParseBusSpec(a.bus, &bus, &error)) Usage("--bus " + a.bus + ": " + error);
  // "rec/" and "rec" are the same recording; print and store it one way.
  while (a.record.size() > 1 && a.record.back() == '/') a.record.pop_back();
  return a;
}

bool g_quiet = false;

// Progress lines on stdout (suppressed by --quiet); errors always go to stderr.
__attribute__((format(printf, 1, 2))) void Say(const char* fmt, ...) {
  if (g_quiet) return;
  va_list ap;
  va_start(ap, fmt);
  std::vfprintf(stdout, fmt, ap);
  va_end(ap);
}

std::string Hostname() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

}  // namespace

int Run(int argc, char** argv) {
  using namespace hndp;
  const Args args = Parse(argc, argv);
  g_quiet = args.quiet;

  // 1. Model.
  auto model = std::make_shared<Model>();
  Status s = Model::Load(args.model.c_str(), model.get());
  if (!s.ok()) Fail(deploy::ModelFileError(args.model, StatusCodeName(s.code()), s.message()));
  PolicyOptions popt;
  popt.safety.limit_scale = args.limit_scale;
  std::unique_ptr<Policy> policy;
  s = Policy::Create(model, &policy, popt);
  if (!s.ok()) Fail(deploy::ModelFileError(args.model, nullptr, s.message()));
  const int dof = model->dof();
  std::vector<std::string> names;
  for (int j = 0; j < dof; ++j) names.push_back(model->joint_name(j));
  Say("model   %s (%s, hash %016" PRIx64 ", %d joints, %d points at %.0f Hz, kernels %s)\n",
      args.model.c_str(), model->name(), model->content_hash(), dof, model->head().points,
      1.0 / model->head().control_period, policy->kernel_name());

  // The recording, before any frame goes on the bus (docs/RECORDING.md): a run
  // that cannot be recorded is not started.
  if (!args.record.empty()) {
    struct stat st;
    if (::stat(args.record.c_str(), &st) == 0) {
      Recording existing;
      const RecordingError e = ReadRecording(args.record, &existing);
      if (!e.ok()) Fail(std::string("--record: ") + RecordingErrorName(e.code) + ": " + e.message);
      if (existing.header.joint_names != names)
        Fail("--record " + args.record +
             ": recording.json: robot.joints differ from the model's joints");
    } else {
      const size_t slash = args.record.find_last_of('/');
      const std::string parent = slash == std::string::npos ? "." : args.record.substr(0, slash);
      if (::stat((parent.empty() ? "/" : parent).c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
        Fail("--record " + args.record + ": the folder " + parent + " does not exist");
      if (::access((parent.empty() ? "/" : parent).c_str(), W_OK) != 0)
        Fail("--record " + args.record + ": the folder " + parent + " is not writable");
    }
  }

  // 2. Image, before any frame goes on the bus.
  std::string error;
  deploy::Image image;
  const int channels = model->image().channels;
  const bool ok = args.image.empty()
                      ? deploy::GrabCameraFrame(args.camera, channels, &image, &error)
                      : deploy::LoadImageFile(args.image, channels, &image, &error);
  if (!ok) Fail(error);
  Say("image   %s %dx%dx%d (%s)\n", args.image.empty() ? args.camera.c_str() : args.image.c_str(),
      image.width, image.height, image.channels, deploy::ImageBackendName());

  // 3. Drives: configured and read, still disabled.
  deploy::DriveSession drives;
  deploy::DriveOptions dopt;
  dopt.bus = args.bus;
  dopt.bus_config = args.bus_config;
  dopt.sim_start = args.sim_start;
  dopt.can_log = args.can_log;
  // Every exit from here on closes the CAN log first (it is most useful when something failed).
  auto fail = [&](const std::string& message) {
    std::string log_error;
    if (!drives.Close(&log_error)) std::fprintf(stderr, "hndp-run: error: %s\n", log_error.c_str());
    Fail(message);
  };
  if (!drives.Open(model->robot(), names, 1.0 / model->head().control_period, dopt, &error) ||
      !drives.BringUp(&error))
    fail("--bus " + args.bus + ": " + error);
  const std::vector<double> q0 = drives.measured();
  Say("drives  %d on %s, joint state", drives.config().joints, args.bus.c_str());
  for (double q : q0) Say(" %.4f", q);
  Say(" rad\n");

  // 4. Infer (+ safety check inside).
  RecordedRun run;
  run.started_utc = io::UtcNowMilliseconds();
  run.source = args.image.empty() ? "camera:" + args.camera : args.image;
  JointState state;
  state.position = q0.data();
  state.dof = dof;
  TrajectoryView traj;
  const auto t0 = std::chrono::steady_clock::now();
  s = policy->Infer(image.view(), state, &traj);
  run.infer_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!s.ok() && s.code() != StatusCode::kUnsafeTrajectory)
    fail(std::string("infer: ") + StatusCodeName(s.code()) + ": " + s.message());
  run.safety_ok = s.ok();
  const SafetyReport& report = policy->safety_report();
  for (int i = 0; i < report.reported; ++i) {
    char line[200];
    const Violation& v = report.violations[i];
    FormatViolation(v, model->joint_name(v.joint), line, sizeof line);
    run.violations.push_back(line);
  }
  Say("infer   %.2f ms, %d points, safety %s\n", run.infer_ms, traj.points,
      run.safety_ok ? "ok" : "REFUSED");
  for (const std::string& v : run.violations) std::fprintf(stderr, "  %s\n", v.c_str());
  if (report.violation_count > report.reported)
    std::fprintf(stderr, "  ... %d more violations\n", report.violation_count - report.reported);

  // 5. Enable and stream (only what passed the check).
  deploy::StreamLog log;
  if (run.safety_ok && args.stream) {
    if (!drives.Enable(&error)) fail("--bus " + args.bus + ": " + error);
    drives.Stream(traj, &log);
    run.stream_state = log.state;
    run.fault = log.fault;
    run.stream_ms = log.wall_ms;
    run.stream_time = log.time;
    run.stream_target = log.target;
    run.stream_actual = log.actual;
    Say("stream  %s after %d cycles (%.1f ms), max tracking error %.2e rad (%s)\n",
        log.state.c_str(), log.cycles(), log.wall_ms, log.max_tracking_error,
        names[size_t(log.max_tracking_joint)].c_str());
    if (!log.fault.empty()) std::fprintf(stderr, "hndp-run: drive fault: %s\n", log.fault.c_str());
  } else {
    run.stream_state = "not_streamed";
  }
  if (!drives.Close(&error)) Fail(error);
  run.approved = run.safety_ok && run.stream_state == "done";

  // 6. Record.
  if (!args.record.empty()) {
    run.image_width = image.width;
    run.image_height = image.height;
    run.image_channels = image.channels;
    run.q = q0;
    run.model_name = model->name();
    run.model_hash = model->content_hash();
    run.model_path = args.model;
    run.points = traj.points;
    run.dof = traj.dof;
    run.period = traj.period;
    run.trajectory.assign(traj.position, traj.position + size_t(traj.points) * size_t(traj.dof));
    deploy::BusSpec bus;
    deploy::ParseBusSpec(args.bus, &bus, &error);  // checked in Parse
    run.bus = bus.interface;                       // "sim" or the interface ("can0")
    std::vector<uint8_t> png;
    if (!deploy::EncodePng(image, &png, &error)) Fail(error);
    RecordingHeader header;
    header.robot_name = model->robot_name();
    header.joint_names = names;
    header.host = Hostname();
    std::string id;
    const RecordingError e = AppendRun(args.record, header, run, png, &id);
    if (!e.ok()) Fail(std::string("--record: ") + RecordingErrorName(e.code) + ": " + e.message);
    Say("record  %s/%s (%s)\n", args.record.c_str(), id.c_str(),
        run.approved ? "approved" : "not approved");
  }
  return run.approved || (!args.stream && run.safety_ok) ? kExitOk : kExitRefused;
}

// Errors the steps above do not turn into a message themselves end here
// (docs/DEPLOY.md, exit codes): bad input 2, anything else 3.
int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const hndp::InputError& e) {
    Fail(e.what());
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "hndp-run: internal error: %s\n", e.what());
    return kExitInternal;
  }
}
