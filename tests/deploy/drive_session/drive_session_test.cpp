// hndp::deploy::DriveSession on simulated drives, without a CLI: bring-up
// reads the start pose with the drives disabled, a streamed trajectory ends
// at its last point, injected faults and a stop request end it early.
#include "hndp/deploy/drive_session.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hndp/kinematics.h"
#include "scratch_dir.h"

namespace {

using hndp::deploy::DriveOptions;
using hndp::deploy::DriveSession;
using hndp::deploy::DriveStage;
using hndp::deploy::StreamLog;

std::vector<std::string> PandaNames() {
  std::vector<std::string> names;
  for (int j = 0; j < hndp::kPandaDof; ++j) names.push_back("j" + std::to_string(j + 1));
  return names;
}

std::vector<double> Home() {
  return std::vector<double>(hndp::kPandaHome, hndp::kPandaHome + hndp::kPandaDof);
}

// 50 points at 50 Hz moving joint 1 by 0.1 rad (min-jerk), from home.
std::vector<float> Move(int points) {
  std::vector<float> q;
  for (int i = 0; i < points; ++i) {
    const double s = double(i + 1) / points;
    const double m = 10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s;
    for (int j = 0; j < hndp::kPandaDof; ++j)
      q.push_back(float(hndp::kPandaHome[j] + (j == 0 ? 0.1 * m : 0.0)));
  }
  return q;
}

hndp::TrajectoryView View(const std::vector<float>& q) {
  hndp::TrajectoryView t;
  t.dof = hndp::kPandaDof;
  t.points = int(q.size()) / t.dof;
  t.period = 0.02;
  t.position = q.data();
  return t;
}

TEST(DriveSession, BringUpReadsTheStartPoseAndStreamsToTheLastPoint) {
  DriveSession drives;
  DriveOptions o;
  o.sim_start = Home();
  o.hold_s = 0.1;
  std::string error;
  ASSERT_TRUE(drives.Open(hndp::PandaRobot(), PandaNames(), 50, o, &error)) << error;
  ASSERT_TRUE(drives.BringUp(&error)) << error;
  ASSERT_EQ(drives.measured().size(), size_t(hndp::kPandaDof));
  // 2^20 counts per revolution: the pose comes back to within one count.
  for (int j = 0; j < hndp::kPandaDof; ++j)
    EXPECT_NEAR(drives.measured()[size_t(j)], hndp::kPandaHome[j], 2 * M_PI / (1 << 20)) << j;
  EXPECT_FALSE(drives.enabled());

  const std::vector<float> q = Move(50);
  StreamLog log;
  EXPECT_FALSE(drives.Stream(View(q), &log));  // not enabled: nothing streamed
  EXPECT_EQ(log.cycles(), 0);
  ASSERT_TRUE(drives.Enable(&error)) << error;
  ASSERT_TRUE(drives.Stream(View(q), &log)) << log.fault;
  EXPECT_EQ(log.state, "done");
  EXPECT_TRUE(log.fault.empty());
  // 50 points + 0.1 s hold at 50 Hz = 55 cycles, each logged.
  EXPECT_EQ(log.bus_cycles, 55u);
  EXPECT_EQ(log.cycles(), 55);
  EXPECT_NEAR(log.target[54 * 7 + 0], hndp::kPandaHome[0] + 0.1, 1e-6);
  EXPECT_LT(log.max_tracking_error, 0.01);
  EXPECT_NEAR(drives.actual_rad(0), hndp::kPandaHome[0] + 0.1, 1e-4);
  EXPECT_TRUE(drives.Close(&error)) << error;
}

TEST(DriveSession, InjectedEmcyFaultsTheStreamAtItsTime) {
  DriveSession drives;
  DriveOptions o;
  o.sim_start = Home();
  o.sim_faults = {{"emcy", 2, 0.5, false}};  // joint index 2 = node 3
  std::string error;
  ASSERT_TRUE(drives.Open(hndp::PandaRobot(), PandaNames(), 50, o, &error) &&
              drives.BringUp(&error) && drives.Enable(&error))
      << error;
  const std::vector<float> q = Move(100);
  StreamLog log;
  EXPECT_FALSE(drives.Stream(View(q), &log));
  EXPECT_EQ(log.state, "faulted");
  EXPECT_NE(log.fault.find("node 3"), std::string::npos) << log.fault;
  ASSERT_EQ(log.injected.size(), 1u);
  EXPECT_EQ(log.injected[0].kind, "emcy");
  EXPECT_GE(log.injected[0].at, 0.5);
  EXPECT_LT(log.injected[0].at, 0.5 + 0.02 + 1e-9);
  EXPECT_LT(log.cycles(), 100);  // stopped well before the end
  EXPECT_EQ(drives.fault().node, 3);
}

TEST(DriveSession, StopRequestedBeforeStreamingStopsAtTheFirstCycle) {
  DriveSession drives;
  DriveOptions o;
  o.sim_start = Home();
  std::string error;
  ASSERT_TRUE(drives.Open(hndp::PandaRobot(), PandaNames(), 50, o, &error) &&
              drives.BringUp(&error) && drives.Enable(&error))
      << error;
  drives.RequestStop();
  const std::vector<float> q = Move(50);
  StreamLog log;
  EXPECT_FALSE(drives.Stream(View(q), &log));
  EXPECT_EQ(log.state, "faulted");
  EXPECT_EQ(drives.fault().cause, hndp::bridge::FaultCause::kOperatorStop);
  EXPECT_LE(log.cycles(), 1);
}

TEST(DriveSession, BadOptionsNameTheirStageAndSendNothing) {
  const hndp::test::ScratchDir dir("drive_session");
  std::string error;
  {
    DriveSession drives;
    DriveOptions o;
    o.bus = "ethercat:eth0";
    EXPECT_FALSE(drives.Open(hndp::PandaRobot(), PandaNames(), 50, o, &error));
    EXPECT_EQ(drives.failed_stage(), DriveStage::kConfig);
    EXPECT_NE(error.find("unknown bus scheme 'ethercat'"), std::string::npos) << error;
  }
  {
    DriveSession drives;
    DriveOptions o;
    o.sim_start = {0.0, 1.0};
    EXPECT_FALSE(drives.Open(hndp::PandaRobot(), PandaNames(), 50, o, &error));
    EXPECT_EQ(error, "--sim-start needs 7 values, got 2");
  }
  {
    DriveSession drives;
    DriveOptions o;
    std::vector<std::string> names = PandaNames();
    names[3] = "elbow";
    o.bus_config = HNDP_BRIDGE_DEFAULT_CONFIG;
    EXPECT_FALSE(drives.Open(hndp::PandaRobot(), names, 50, o, &error));
    EXPECT_EQ(error, "bus config joint 3 is 'j4', the model calls it 'elbow'");
  }
  {
    DriveSession drives;
    DriveOptions o;
    o.can_log = dir / "no_such_folder/x.log";
    EXPECT_FALSE(drives.Open(hndp::PandaRobot(), PandaNames(), 50, o, &error));
    EXPECT_EQ(drives.failed_stage(), DriveStage::kCanLog);
    EXPECT_FALSE(drives.Enable(&error));  // never brought up
    EXPECT_EQ(drives.failed_stage(), DriveStage::kEnable);
  }
}

}  // namespace
