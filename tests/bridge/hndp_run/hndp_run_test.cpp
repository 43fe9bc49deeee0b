// hndp-run as an operator runs it: a model file, an image file, simulated
// drives; checks the exit code, the messages, and the recording it leaves.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_command.h"
#include "scratch_dir.h"

#include "hndp/bridge/candump_log.h"
#include "hndp/bridge/canopen.h"
#include "hndp/bridge/cia402.h"
#include "hndp/deploy/bus_spec.h"
#include "hndp/deploy/image_io.h"
#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp/policy.h"
#include "hndp/recording.h"

namespace {

using Result = hndp::test::CommandResult;

Result RunTool(const std::string& args) {
  const std::string emulator = HNDP_RUN_EMULATOR;  // empty unless cross-compiled
  return hndp::test::RunCommand((emulator.empty() ? "" : emulator + " ") + HNDP_RUN_EXE + " " +
                                args);
}

bool Contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

std::string ReadFile(const std::string& path) {
  std::string out;
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  std::fclose(f);
  return out;
}

size_t Occurrences(const std::string& haystack, const std::string& needle) {
  size_t n = 0;
  for (size_t at = haystack.find(needle); at != std::string::npos;
       at = haystack.find(needle, at + 1))
    ++n;
  return n;
}

// What a candump log of hndp-run's bus says about the drives' power state.
struct BusTraffic {
  int frames = 0;
  int sdo_requests = 0;         // 0x600+node: configuration and position reads
  int nmt_start = 0;            // NMT "start remote node" (drives go operational)
  int rpdo = 0;                 // 0x200+node: target + controlword
  int enable_controlwords = 0;  // controlword 0x0F (Enable operation), by RPDO or SDO 0x6040
};

BusTraffic ReadTraffic(const std::string& log_path) {
  BusTraffic t;
  if (::access(log_path.c_str(), F_OK) != 0) return t;  // never opened: no frame at all
  std::vector<hndp::bridge::CandumpRecord> records;
  std::string error;
  EXPECT_TRUE(hndp::bridge::ReadCandumpLog(log_path, &records, &error)) << error;
  for (const hndp::bridge::CandumpRecord& r : records) {
    const hndp::bridge::CanFrame& f = r.frame;
    ++t.frames;
    const uint32_t fn = f.id & 0x780;
    if (f.id == hndp::bridge::canopen::kNmt && f.len >= 1 && f.data[0] == 0x01) ++t.nmt_start;
    if (fn == hndp::bridge::canopen::kRpdo1Base && f.id != 0) {
      ++t.rpdo;
      if (f.len >= 6 && (f.data[4] | (f.data[5] << 8)) == hndp::bridge::cia402::kCwEnableOperation)
        ++t.enable_controlwords;
    }
    if (fn == hndp::bridge::canopen::kSdoRxBase) {
      ++t.sdo_requests;
      const bool write = (f.data[0] & 0xE0) == 0x20;
      const uint16_t index = uint16_t(f.data[1] | (f.data[2] << 8));
      if (write && index == hndp::bridge::cia402::kControlword &&
          (f.data[4] | (f.data[5] << 8)) == hndp::bridge::cia402::kCwEnableOperation)
        ++t.enable_controlwords;
    }
  }
  return t;
}

class HndpRun : public ::testing::Test {
 protected:
  static inline std::unique_ptr<hndp::test::ScratchDir> scratch_;
  static hndp::deploy::Image image_;

  static void SetUpTestSuite() {
    scratch_ = std::make_unique<hndp::test::ScratchDir>("hndp_run_test");
    hndp::ModelSpec spec = hndp::SmallModelSpec(hndp::PandaRobotSpec());
    hndp::FillRandomWeights(&spec, 3);
    ASSERT_TRUE(hndp::WriteModelFile(spec, Path("m.hndp")).ok());
    // A 64x48 scene: a bright blob on a gradient, so the spatial softmax has something to find.
    image_.width = 64;
    image_.height = 48;
    image_.channels = 3;
    image_.pixels.resize(64 * 48 * 3);
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x)
        for (int c = 0; c < 3; ++c) {
          const bool blob = (x - 40) * (x - 40) + (y - 20) * (y - 20) < 36;
          image_.pixels[size_t((y * 64 + x) * 3 + c)] =
              uint8_t(blob ? 250 - 40 * c : x + y * 2 + c * 10);
        }
    std::vector<uint8_t> png;
    std::string error;
    ASSERT_TRUE(hndp::deploy::EncodePng(image_, &png, &error)) << error;
    FILE* f = std::fopen(Path("scene.png").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(png.data(), 1, png.size(), f);
    std::fclose(f);
  }

  static void TearDownTestSuite() { scratch_.reset(); }

  static std::string Path(const std::string& name) { return *scratch_ / name; }
};
hndp::deploy::Image HndpRun::image_;

TEST_F(HndpRun, InfersStreamsAndRecords) {
  const std::string rec = Path("rec_basic");
  Result r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") +
                     " --bus sim --record " + rec);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "safety ok")) << r.out;
  EXPECT_TRUE(Contains(r.out, "stream  done after 125 cycles"))
      << r.out;  // 100 points + 0.5 s hold at 50 Hz
  EXPECT_TRUE(Contains(r.out, "record  " + rec + "/run-0001 (approved)")) << r.out;

  hndp::Recording recording;
  const hndp::RecordingError e = hndp::ReadRecording(rec, &recording);
  ASSERT_TRUE(e.ok()) << e.message;
  ASSERT_EQ(recording.runs.size(), 1u);
  const hndp::RecordedRun& run = recording.runs[0];
  EXPECT_TRUE(run.approved);
  EXPECT_EQ(run.bus, "sim");
  EXPECT_EQ(run.stream_state, "done");
  EXPECT_EQ(recording.header.joint_names.size(), 7u);
  EXPECT_EQ(recording.header.joint_names[6], "j7");

  // The recorded image is exactly the pixels the policy saw.
  hndp::deploy::Image back;
  std::string error;
  ASSERT_TRUE(hndp::deploy::LoadImageFile(recording.ImagePath(run), 3, &back, &error)) << error;
  EXPECT_EQ(back.pixels, image_.pixels);

  // The sim drives start mid-range: that is the joint state hndp-run read.
  hndp::Model probe;
  ASSERT_TRUE(hndp::Model::Load(Path("m.hndp").c_str(), &probe).ok());
  ASSERT_EQ(run.q.size(), 7u);
  for (int j = 0; j < 7; ++j) {
    const hndp::JointLimits& l = probe.robot().limits[j];
    EXPECT_NEAR(run.q[size_t(j)], 0.5 * (l.q_min + l.q_max), 1e-5) << "joint " << j;
  }
  EXPECT_EQ(run.model_hash, probe.content_hash());

  // The recorded trajectory is what the policy computes from that image and state.
  auto model = std::make_shared<hndp::Model>(std::move(probe));
  std::unique_ptr<hndp::Policy> policy;
  ASSERT_TRUE(hndp::Policy::Create(model, &policy).ok());
  hndp::JointState state;
  state.position = run.q.data();
  state.dof = 7;
  hndp::TrajectoryView traj;
  ASSERT_TRUE(policy->Infer(image_.view(), state, &traj).ok());
  ASSERT_EQ(run.points, traj.points);
  for (int i = 0; i < traj.points * 7; ++i)
    ASSERT_EQ(run.trajectory[size_t(i)], traj.position[i]) << i;

  // Stream log: one row per cycle; it ends holding the last point, and the
  // simulated drives have followed it there.
  ASSERT_EQ(run.stream_cycles(), 125);
  for (int j = 0; j < 7; ++j) {
    const double last = traj.q(traj.points - 1, j);
    EXPECT_NEAR(run.stream_target[size_t(124 * 7 + j)], last, 1e-6) << "joint " << j;
    EXPECT_NEAR(run.stream_actual[size_t(124 * 7 + j)], last, 1e-4) << "joint " << j;
  }
  // Row c is the target sent (c + 1) periods after the start, as in trajectory.csv.
  EXPECT_NEAR(run.stream_time[0], 0.02, 1e-9);
  EXPECT_NEAR(run.stream_time[1] - run.stream_time[0], 0.02, 1e-9);
  const std::string csv = ReadFile(rec + "/run-0001/stream.csv");
  EXPECT_NE(csv.find("\n0,0.020000,"), std::string::npos) << csv.substr(0, 400);
  EXPECT_NE(csv.find("\n124,2.500000,"), std::string::npos);
}

TEST_F(HndpRun, AppendsRunsAndUsesTheGivenSimStart) {
  const std::string rec = Path("rec_append");
  const std::string q = "0.1,-0.7,0.05,-2.2,0.02,1.6,0.8";
  ASSERT_EQ(RunTool("--quiet --model " + Path("m.hndp") + " --image " + Path("scene.png") +
                    " --record " + rec)
                .code,
            0);
  Result r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") +
                     " --sim-start " + q + " --record " + rec);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "joint state 0.1000 -0.7000 0.0500 -2.2000 0.0200 1.6000 0.8000 rad"))
      << r.out;
  hndp::Recording recording;
  ASSERT_TRUE(hndp::ReadRecording(rec, &recording).ok());
  ASSERT_EQ(recording.runs.size(), 2u);
  EXPECT_EQ(recording.runs[1].id, "run-0002");
  EXPECT_NEAR(recording.runs[1].q[3], -2.2, 1e-5);
}

TEST_F(HndpRun, RefusesAnUnsafeTrajectoryAndRecordsWhy) {
  const std::string rec = Path("rec_unsafe");
  // Limits scaled down to 0.1 %: the same trajectory now exceeds the velocity limits.
  Result r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") +
                     " --limit-scale 0.001 --record " + rec);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(Contains(r.out, "safety REFUSED")) << r.out;
  EXPECT_TRUE(Contains(r.out, "rad/s")) << r.out;  // a FormatViolation line
  EXPECT_FALSE(Contains(r.out, "stream  ")) << r.out;
  hndp::Recording recording;
  ASSERT_TRUE(hndp::ReadRecording(rec, &recording).ok());
  ASSERT_EQ(recording.runs.size(), 1u);
  EXPECT_FALSE(recording.runs[0].approved);
  EXPECT_FALSE(recording.runs[0].safety_ok);
  EXPECT_EQ(recording.runs[0].stream_state, "not_streamed");
  EXPECT_EQ(recording.runs[0].stream_cycles(), 0);
  EXPECT_FALSE(recording.runs[0].violations.empty());
}

TEST_F(HndpRun, NoStreamOnlyChecks) {
  Result r =
      RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") + " --no-stream");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "safety ok")) << r.out;
  EXPECT_FALSE(Contains(r.out, "stream  ")) << r.out;
}

TEST_F(HndpRun, BadInputIsOneLineAndExitTwo) {
  Result r = RunTool("--model " + Path("nope.hndp") + " --image " + Path("scene.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "hndp-run: error: " + Path("nope.hndp") + ": io_error")) << r.out;

  r = RunTool("--model " + Path("m.hndp") + " --image " + Path("missing.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(
      Contains(r.out, "hndp-run: error: " + Path("missing.png") + ": cannot read or decode"))
      << r.out;

  r = RunTool("--model " + Path("m.hndp") + " --image " + Path("m.hndp"));  // not an image
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "cannot read or decode")) << r.out;

  r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") + " --sim-start 1,2,x");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "--sim-start: item 3 ('x') is not a finite number")) << r.out;

  r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") + " --sim-start 1,2");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "--sim-start needs 7 values, got 2")) << r.out;

  r = RunTool("--model " + Path("m.hndp") + " --frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "unknown option '--frobnicate'")) << r.out;

  r = RunTool("--model " + Path("m.hndp"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "give exactly one of --image FILE or --camera DEV")) << r.out;
}

TEST_F(HndpRun, ARealBusNamesTheInterface) {
  // This machine's kernel may have no CAN at all; either way the error names the interface.
  Result r =
      RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") + " --bus hndpcan9");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Contains(r.out, "hndp-run: error: --bus hndpcan9: hndpcan9: ")) << r.out;

  // `hndp stream`'s form: the interface is hndpcan9, not "socketcan:hndpcan9".
  r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") +
              " --bus socketcan:hndpcan9");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Contains(r.out, "hndp-run: error: --bus socketcan:hndpcan9: hndpcan9: ")) << r.out;
  EXPECT_FALSE(Contains(r.out, "socketcan:hndpcan9: socketcan:")) << r.out;

  r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") +
              " --bus ethercat:eth0");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Contains(r.out,
                       "hndp-run: error: --bus ethercat:eth0: unknown bus scheme 'ethercat'; "
                       "expected 'sim', 'socketcan:<interface>' or an interface name (e.g. can0)"))
      << r.out;
}

TEST(BusSpec, TheFormsHndpRunAndHndpStreamTake) {
  using hndp::deploy::BusSpec;
  BusSpec b;
  std::string error;
  ASSERT_TRUE(hndp::deploy::ParseBusSpec("sim", &b, &error)) << error;
  EXPECT_EQ(b.kind, BusSpec::Kind::kSim);
  ASSERT_TRUE(hndp::deploy::ParseBusSpec("socketcan:can0", &b, &error)) << error;
  EXPECT_EQ(b.kind, BusSpec::Kind::kSocketCan);
  EXPECT_EQ(b.interface, "can0");
  ASSERT_TRUE(hndp::deploy::ParseBusSpec("can1", &b, &error)) << error;
  EXPECT_EQ(b.kind, BusSpec::Kind::kSocketCan);
  EXPECT_EQ(b.interface, "can1");

  EXPECT_FALSE(hndp::deploy::ParseBusSpec("pcan:0", &b, &error));
  EXPECT_EQ(error.rfind("unknown bus scheme 'pcan'", 0), 0u) << error;
  EXPECT_FALSE(hndp::deploy::ParseBusSpec("socketcan:", &b, &error));
  EXPECT_EQ(error.rfind("empty interface name", 0), 0u) << error;
  EXPECT_FALSE(hndp::deploy::ParseBusSpec("", &b, &error));
  EXPECT_FALSE(hndp::deploy::ParseBusSpec("socketcan:a_very_long_can_name", &b, &error));
  EXPECT_EQ(error, "interface name 'a_very_long_can_name' is longer than 15 characters");
}

TEST_F(HndpRun, ABadImageLeavesTheDrivesUntouched) {
  const std::string log = Path("bad_image.log");
  Result r = RunTool("--model " + Path("m.hndp") + " --image " + Path("missing.png") +
                     " --bus sim --log " + log);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(
      Contains(r.out, "hndp-run: error: " + Path("missing.png") + ": cannot read or decode"))
      << r.out;
  EXPECT_FALSE(Contains(r.out, "drives  ")) << r.out;
  const BusTraffic t = ReadTraffic(log);
  EXPECT_EQ(t.frames, 0);  // the bus was not even opened
  EXPECT_EQ(t.nmt_start, 0);
  EXPECT_EQ(t.rpdo, 0);
  EXPECT_EQ(t.enable_controlwords, 0);
}

TEST_F(HndpRun, AnUnsafeTrajectoryNeverEnablesADrive) {
  // The joint state is read over SDO, the trajectory is refused: no NMT start,
  // no controlword, no target ever reaches a drive.
  const std::string log = Path("unsafe.log");
  Result r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") +
                     " --bus sim --limit-scale 0.001 --log " + log);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(Contains(r.out, "safety REFUSED")) << r.out;
  const BusTraffic t = ReadTraffic(log);
  EXPECT_GE(t.sdo_requests, 7 * 10) << "configuration + position read of 7 drives";
  EXPECT_EQ(t.nmt_start, 0);
  EXPECT_EQ(t.rpdo, 0);
  EXPECT_EQ(t.enable_controlwords, 0);

  // --no-stream: checked, never enabled either.
  r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") +
              " --bus sim --no-stream --log " + Path("no_stream.log"));
  EXPECT_EQ(r.code, 0) << r.out;
  const BusTraffic n = ReadTraffic(Path("no_stream.log"));
  EXPECT_GT(n.sdo_requests, 0);
  EXPECT_EQ(n.nmt_start, 0);
  EXPECT_EQ(n.rpdo, 0);
}

TEST_F(HndpRun, ASafeTrajectoryEnablesThenStreams) {
  // The counterpart of the two tests above: the log shows the enable sequence
  // and one RPDO per drive and cycle.
  const std::string log = Path("safe.log");
  Result r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") +
                     " --bus sim --log " + log);
  ASSERT_EQ(r.code, 0) << r.out;
  const BusTraffic t = ReadTraffic(log);
  EXPECT_EQ(t.nmt_start, 7);
  EXPECT_GE(t.enable_controlwords, 7 * 125);
  EXPECT_GE(t.rpdo, 7 * 125);
}

TEST_F(HndpRun, NamesTheModelFileOnceAndNormalisesTheRecordingPath) {
  Result r = RunTool("--model " + Path("nope.hndp") + " --image " + Path("scene.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "hndp-run: error: " + Path("nope.hndp") + ": io_error: cannot open"))
      << r.out;
  EXPECT_EQ(Occurrences(r.out, "nope.hndp"), 1u) << r.out;

  // One flipped byte in the weights: the content hash no longer matches.
  {
    FILE* in = std::fopen(Path("m.hndp").c_str(), "rb");
    ASSERT_NE(in, nullptr);
    std::vector<char> bytes(1 << 22);
    bytes.resize(std::fread(bytes.data(), 1, bytes.size(), in));
    std::fclose(in);
    bytes[bytes.size() - 64] ^= 0x01;
    FILE* out = std::fopen(Path("flipped.hndp").c_str(), "wb");
    ASSERT_NE(out, nullptr);
    std::fwrite(bytes.data(), 1, bytes.size(), out);
    std::fclose(out);
  }
  r = RunTool("--model " + Path("flipped.hndp") + " --image " + Path("scene.png"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "hndp-run: error: " + Path("flipped.hndp") + ": ")) << r.out;
  EXPECT_EQ(Occurrences(r.out, "flipped.hndp"), 1u) << r.out;

  const std::string rec = Path("rec_slash");
  r = RunTool("--model " + Path("m.hndp") + " --image " + Path("scene.png") + " --record " + rec +
              "//");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "record  " + rec + "/run-0001 (approved)")) << r.out;
  EXPECT_FALSE(Contains(r.out, "rec_slash//")) << r.out;
}

}  // namespace
