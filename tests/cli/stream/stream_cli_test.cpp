// `hndp stream --bus sim`: bring-up, stream, hold, summary; the candump log
// it writes is read back and every frame checked.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "run_command.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "hndp/bridge/bus_config.h"
#include "hndp/bridge/candump_log.h"
#include "hndp/kinematics.h"

namespace {

using namespace hndp::bridge;

using Result = hndp::test::CommandResult;
using hndp::test::Contains;

Result Hndp(const std::string& args) {
  return hndp::test::RunCommand(std::string(HNDP_EXE) + " " + args);
}

std::string P(const std::string& name) { return std::string(HNDP_TEST_TMP) + "/" + name; }

const double kGoal[7] = {0.4, -0.3, 0.2, -1.9, 0.1, 1.9, 0.5};

// Minimum-jerk from home to kGoal: "t,j1..j7", point i at (i+1)*0.02 s.
void WriteCsv(const std::string& path, int points, std::vector<std::vector<double>>* rows) {
  std::ofstream f(path);
  f << "t,j1,j2,j3,j4,j5,j6,j7\n";
  for (int i = 0; i < points; ++i) {
    const double s = static_cast<double>(i + 1) / points;
    const double m = 10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s;
    std::vector<double> q(7);
    char line[400];
    int n = std::snprintf(line, sizeof line, "%.6f", (i + 1) * 0.02);
    for (int j = 0; j < 7; ++j) {
      q[static_cast<size_t>(j)] = hndp::kPandaHome[j] + (kGoal[j] - hndp::kPandaHome[j]) * m;
      n += std::snprintf(line + n, sizeof line - static_cast<size_t>(n), ",%.9f",
                         q[static_cast<size_t>(j)]);
    }
    f << line << "\n";
    if (rows) rows->push_back(q);
  }
}

TEST(StreamCli, StreamsACsvOntoSimulatedDrivesAndLogsEveryFrame) {
  std::vector<std::vector<double>> rows;
  WriteCsv(P("traj.csv"), 350, &rows);
  std::remove(P("out.log").c_str());
  const Result r = Hndp("stream --trajectory " + P("traj.csv") +
                        " --bus sim --virtual-time --hold 0.5 --log " + P("out.log"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "bus:        sim, 7 nodes, 1000 kbit/s, 50 Hz: estimated load 8.8%"))
      << r.out;
  EXPECT_TRUE(Contains(r.out, "joint state: j1=0.0000 j2=-0.7854 j3=0.0000 j4=-2.3562")) << r.out;
  EXPECT_TRUE(Contains(r.out, "trajectory: 350 points x 7 joints at 50 Hz")) << r.out;
  EXPECT_TRUE(Contains(r.out, "safety:     ok")) << r.out;
  EXPECT_TRUE(Contains(r.out, "streamed:   375 cycles (7.50 s at 50 Hz")) << r.out;
  EXPECT_TRUE(Contains(r.out, "final:      all 7 drives at the last point")) << r.out;
  EXPECT_TRUE(Contains(r.out, "jitter:     wake-up lateness min 0.0 us")) << r.out;

  std::vector<CandumpRecord> log;
  std::string err;
  ASSERT_TRUE(ReadCandumpLog(P("out.log"), &log, &err)) << err;
  BusConfig cfg;
  ASSERT_TRUE(LoadBusConfig(HNDP_BRIDGE_DEFAULT_CONFIG, &cfg, &err)) << err;
  const hndp::RobotModel panda = hndp::PandaRobot();
  std::map<uint32_t, int> count;
  std::map<int, int32_t> last_target;
  int syncs = 0;
  for (const auto& rec : log) {
    const CanFrame& f = rec.frame;
    EXPECT_EQ(rec.iface, "can0");
    if (f.id == 0x080) ++syncs;
    ++count[f.id];
    if (f.id > 0x200 && f.id <= 0x207) {
      const int j = static_cast<int>(f.id - 0x201);
      ASSERT_EQ(f.len, 6);
      const int32_t c = static_cast<int32_t>(GetU32(f.data));
      const double q = CountsToRad(cfg.joint[j], c);
      EXPECT_GE(q, panda.limits[j].q_min);
      EXPECT_LE(q, panda.limits[j].q_max);
      last_target[j] = c;
    }
  }
  EXPECT_EQ(log.front().frame.id, 0x000u);  // NMT reset communication of node 1 comes first
  EXPECT_EQ(count[0x000], 7 + 7);           // 7 x reset communication, 7 x start
  // Heartbeats every 100 ms from every node; nodes boot one after another, so
  // their counts over the run may differ by one.
  EXPECT_GE(count[0x701], 75);
  EXPECT_NEAR(count[0x701], count[0x707], 1);
  // 375 cycles + the shutdown RPDO after the hold.
  EXPECT_EQ(syncs, 376);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(count[0x201u + static_cast<uint32_t>(j)], 376) << j;
    // One TPDO per SYNC, logged one bus step later: the answers to the last two
    // SYNCs (end of the hold, shutdown) come after the program stops reading.
    EXPECT_EQ(count[0x181u + static_cast<uint32_t>(j)], 376 - 2) << j;
    EXPECT_EQ(last_target[j],
              RadToCounts(cfg.joint[j], static_cast<float>(rows.back()[static_cast<size_t>(j)])));
  }
  // Timestamps never go backwards and span the streamed time.
  for (size_t i = 1; i < log.size(); ++i) ASSERT_GE(log[i].time_ns, log[i - 1].time_ns);
  EXPECT_GE(log.back().time_ns - log.front().time_ns, 7500000000ll);
}

TEST(StreamCli, RealTimeRunPrintsJitter) {
  // 1 s: a faster min-jerk move to kGoal would exceed j2's 7.5 rad/s^2 and be refused.
  WriteCsv(P("short.csv"), 50, nullptr);
  const Result r =
      Hndp("stream --trajectory " + P("short.csv") + " --bus sim --hold 0.1 --rate 100");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(
      r.out, "streamed:   110 cycles (1.10 s at 100 Hz, cubic Hermite between 50 Hz points)"))
      << r.out;
  EXPECT_TRUE(Contains(r.out, "(SCHED_OTHER)") || Contains(r.out, "(SCHED_FIFO")) << r.out;
}

TEST(StreamCli, StreamsAModelsTrajectoryInferredFromAnImage) {
  ASSERT_EQ(Hndp("model init --task scoop --seed 1 --out " + P("s.hndp")).code, 0);
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(40, 90, 160));
  cv::circle(img, {80, 60}, 25, cv::Scalar(250, 250, 250), -1);
  ASSERT_TRUE(cv::imwrite(P("scene.png"), img));
  const Result r = Hndp("stream --model " + P("s.hndp") + " --image " + P("scene.png") +
                        " --bus sim --virtual-time --hold 0.2 --log " + P("model.log"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "(infer on ")) << r.out;
  EXPECT_TRUE(Contains(r.out, "final:      all 7 drives at the last point")) << r.out;
}

// A fault injected from the command line: the log shows the EMCY and, within
// two SYNCs, quick stop (controlword 0x0002) to every node.
TEST(StreamCli, InjectedEmcyEndsInQuickStopInTheLog) {
  WriteCsv(P("f.csv"), 350, nullptr);
  const Result r = Hndp("stream --trajectory " + P("f.csv") +
                        " --bus sim --virtual-time --sim-fault emcy:3:2.0 --log " + P("fault.log"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(Contains(r.out, "injected:   emcy at t = 2.0")) << r.out;
  EXPECT_TRUE(Contains(
      r.out,
      "hndp: stream stopped at cycle 100: node 3 (j3): EMCY 0x2310 continuous over current "
      "(error register 0x03) [EMCY]; quick stop sent to all nodes, then disable voltage"))
      << r.out;
  std::vector<CandumpRecord> log;
  std::string err;
  ASSERT_TRUE(ReadCandumpLog(P("fault.log"), &log, &err)) << err;
  size_t emcy = 0;
  for (size_t i = 0; i < log.size() && !emcy; ++i)
    if (log[i].frame.id == 0x083 && GetU16(log[i].frame.data) == 0x2310) emcy = i;
  ASSERT_GT(emcy, 0u);
  int syncs = 0;
  std::map<uint32_t, bool> stopped;
  for (size_t i = emcy; i < log.size() && syncs <= 2; ++i) {
    const CanFrame& f = log[i].frame;
    if (f.id == 0x080) ++syncs;
    if (f.id > 0x200 && f.id <= 0x207 && GetU16(f.data + 4) == 0x0002) stopped[f.id] = true;
  }
  EXPECT_EQ(stopped.size(), 7u);
  // No RPDO with "enable operation" after the quick stop started.
  bool after = false;
  for (size_t i = emcy; i < log.size(); ++i) {
    const CanFrame& f = log[i].frame;
    if (f.id > 0x200 && f.id <= 0x207) {
      if (GetU16(f.data + 4) == 0x0002) after = true;
      if (after) {
        EXPECT_NE(GetU16(f.data + 4), 0x000F) << "line " << i + 1;
      }
    }
  }
  const Result bad = Hndp("stream --trajectory " + P("f.csv") + " --bus sim --sim-fault emcy:9:1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(
      Contains(bad.out, "hndp: error: --sim-fault 'emcy:9:1': node '9' is not in the bus config"))
      << bad.out;
}

// Ctrl-C in the middle of a real-time stream: quick stop on every node, the
// report names the operator, and no drive is asked to re-enable afterwards.
TEST(StreamCli, SigintQuickStopsEveryDrive) {
  WriteCsv(P("sigint.csv"), 350, nullptr);  // 7 s at 50 Hz; interrupted after 2 s
  std::remove(P("sigint.log").c_str());
  const Result r =
      hndp::test::RunCommand("timeout -s INT 2 " + std::string(HNDP_EXE) + " stream --trajectory " +
                             P("sigint.csv") + " --bus sim --log " + P("sigint.log"));
  EXPECT_EQ(r.code, 124) << r.out;  // timeout's code: the signal was delivered
  EXPECT_TRUE(Contains(r.out, "[operator stop]; quick stop sent to all nodes")) << r.out;
  std::vector<CandumpRecord> log;
  std::string err;
  ASSERT_TRUE(ReadCandumpLog(P("sigint.log"), &log, &err)) << err;
  std::map<uint32_t, bool> stopped;
  for (const auto& rec : log) {
    const CanFrame& f = rec.frame;
    if (f.id > 0x200 && f.id <= 0x207) {
      if (GetU16(f.data + 4) == 0x0002) stopped[f.id] = true;
      if (stopped[f.id]) {
        EXPECT_NE(GetU16(f.data + 4), 0x000F) << "node " << (f.id - 0x200);
      }
    }
  }
  EXPECT_EQ(stopped.size(), 7u);
}

TEST(StreamCli, BadInputIsANamedOneLineError) {
  {
    std::ofstream f(P("bad.csv"));
    f << "t,j1,j2,j3,j4,j5,j6,j7\n0.02,0,-0.78,0,-2.35,0,1.57,0.78\n0.04,0,abc,0,-2.35,0,1.57,0."
         "78\n";
  }
  Result r = Hndp("stream --trajectory " + P("bad.csv") + " --bus sim --virtual-time");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "hndp: error: " + P("bad.csv") +
                                  ":3: column 3 'j2' is not a finite decimal number ('abc')"))
      << r.out;
  {
    std::ofstream f(P("six.csv"));
    f << "t,j1,j2,j3,j4,j5,j6\n0.02,0,0,0,0,0,0\n";
  }
  r = Hndp("stream --trajectory " + P("six.csv") + " --bus sim");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, ":1: 6 joint columns, the bus config has 7 joints")) << r.out;
  WriteCsv(P("ok.csv"), 50, nullptr);
  r = Hndp("stream --trajectory " + P("ok.csv") + " --bus sim --virtual-time --rate 1000");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "hndp: error: bring-up: estimated bus load 167.0%")) << r.out;
  r = Hndp("stream --trajectory " + P("ok.csv") + " --bus socketcan:can0");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "hndp: error: --bus socketcan:can0: can0: ")) << r.out;
  // Same --bus forms as hndp-run: a bare interface name is SocketCAN too.
  r = Hndp("stream --trajectory " + P("ok.csv") + " --bus can0");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "hndp: error: --bus can0: can0: ")) << r.out;
  r = Hndp("stream --trajectory " + P("ok.csv") + " --bus ethercat:eth0");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out,
                       "hndp: error: --bus ethercat:eth0: unknown bus scheme 'ethercat'; "
                       "expected 'sim', 'socketcan:<interface>' or an interface name"))
      << r.out;
}

TEST(StreamCli, RefusesAnUnsafeTrajectoryBeforeEnablingTheDrives) {
  // Starts 0.3 rad away from where the drives are: a jump.
  WriteCsv(P("jump.csv"), 50, nullptr);
  const Result r =
      Hndp("stream --trajectory " + P("jump.csv") + " --bus sim --virtual-time --log " +
           P("jump.log") + " --sim-start 0.3,-0.785398163,0,-2.35619449,0,1.570796327,0.785398163");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(Contains(r.out, "hndp: unsafe trajectory:")) << r.out;
  EXPECT_TRUE(Contains(r.out, "j1")) << r.out;
  EXPECT_FALSE(Contains(r.out, "streamed:")) << r.out;
}

}  // namespace
