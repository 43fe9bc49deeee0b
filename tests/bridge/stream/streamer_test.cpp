// The whole chain over the in-process bus: bring-up of 7 simulated drives,
// a 350-point stream, and each injected fault ending in a quick stop.
#include <gtest/gtest.h>

#include "alloc_counter.h"
#include "hndp/bridge/canopen.h"
#include "sim_rig.h"

namespace hndp::bridge::test {
namespace {

using cia402::State;

double kGoal[7] = {0.4, -0.3, 0.2, -1.9, 0.1, 1.9, 0.5};

struct StreamRig : Rig {
  explicit StreamRig(double rate = 50.0, int points = 350, BusConfig cfg = PandaConfig())
      : Rig(rate, cfg) {
    traj = MinJerk(kPandaHome, kGoal, 7, points);
    view.points = points;
    view.dof = 7;
    view.period = 0.02;
    view.position = traj.data();
  }
  std::vector<float> traj;
  TrajectoryView view;
};

// Brings the drives up, starts the stream and runs `cycles` healthy cycles:
// where the allocation and fault tests start from.
void StartAndRun(StreamRig& rig, Streamer& s, const TrajectoryFeed& feed, int cycles) {
  ASSERT_TRUE(rig.master->BringUp()) << rig.master->fault().message;
  s.Start(feed);
  for (int c = 0; c < cycles; ++c) ASSERT_EQ(s.Step(), StreamState::kRunning) << "cycle " << c;
}

TEST(Streamer, BringUpAndStream350PointsEndsAtFinalTargetWithinOneCount) {
  StreamRig rig;
  ASSERT_TRUE(rig.master->BringUp()) << rig.master->fault().message;
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(rig.drives->drive(j).state(), State::kOperationEnabled);
    EXPECT_EQ(rig.drives->drive(j).mode(), 8);
    EXPECT_EQ(rig.drives->drive(j).nmt_state(), 0x05);
    EXPECT_NEAR(rig.master->measured_rad(j), kPandaHome[j], 1.0 / rig.cfg.joint[j].counts_per_rad);
  }
  TrajectoryFeed feed(rig.view);
  StreamOptions opt;
  opt.hold_s = 0.5;
  Streamer s(*rig.master, rig.clock, opt);
  s.Start(feed);
  // Hold the final pose; check before the drives are switched off.
  StreamState st;
  while ((st = s.Step()) == StreamState::kRunning) {
  }
  ASSERT_EQ(st, StreamState::kDone) << rig.master->fault().message;
  EXPECT_EQ(s.cycle(), 350u + 25u);
  for (int j = 0; j < 7; ++j) {
    const int32_t want = RadToCounts(rig.cfg.joint[j], rig.traj[349 * 7 + j]);
    EXPECT_NEAR(rig.drives->drive(j).position(), want, 1) << "joint " << j;
    EXPECT_EQ(rig.master->sent_counts(j), want);
    // After the hold the drives were shut down (controlword 0x06).
  }
  rig.clock.SleepUntil(rig.clock.Now() + 20 * kNsPerMs);
  for (int j = 0; j < 7; ++j) EXPECT_EQ(rig.drives->drive(j).state(), State::kReadyToSwitchOn);
  EXPECT_EQ(rig.master->clamped_targets(), 0u);
  const JitterSummary js = s.jitter();
  EXPECT_EQ(js.count, 375);
  EXPECT_EQ(js.max_us, 0.0);  // virtual clock: no lateness
}

TEST(Streamer, InterpolatesAt1kHzAndReachesTheSameFinalTarget) {
  // 7 nodes at 1 kHz need ~170% of a 1 Mbit/s bus: the master refuses that
  // (tested in master_test); the in-process bus has no bit rate, so allow it here.
  BusConfig cfg = PandaConfig();
  cfg.max_bus_load = 2.0;
  StreamRig rig(1000.0, 50, cfg);
  ASSERT_TRUE(rig.master->BringUp()) << rig.master->fault().message;
  TrajectoryFeed feed(rig.view);
  Streamer s(*rig.master, rig.clock, {0.2, 5});
  s.Start(feed);
  ASSERT_EQ(s.Run(), StreamState::kDone) << rig.master->fault().message;
  EXPECT_EQ(s.cycle(), 1000u + 200u);
  for (int j = 0; j < 7; ++j)
    EXPECT_NEAR(rig.drives->drive(j).position(), RadToCounts(cfg.joint[j], rig.traj[49 * 7 + j]),
                1);
}

TEST(Streamer, CycleDoesNotAllocate) {
  StreamRig rig;
  TrajectoryFeed feed(rig.view);
  Streamer s(*rig.master, rig.clock);
  ASSERT_NO_FATAL_FAILURE(StartAndRun(rig, s, feed, 0));
  hndp::test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) ASSERT_EQ(s.Step(), StreamState::kRunning);
  EXPECT_EQ(scope.Count(), 0u);
}

TEST(StreamerFaults, EmcyEndsInQuickStopWithinTwoCycles) {
  StreamRig rig;
  TrajectoryFeed feed(rig.view);
  Streamer s(*rig.master, rig.clock, {0.5, 0});  // no extra stop cycles: observe the first one
  ASSERT_NO_FATAL_FAILURE(StartAndRun(rig, s, feed, 100));
  rig.drives->drive(2).InjectEmcy(canopen::kEmcyOverCurrent, rig.clock.Now());
  const uint64_t inject_cycle = s.cycle();
  StreamState st = s.Step();
  ASSERT_EQ(st, StreamState::kFaulted);  // stop_cycles = 0: straight to disable
  const FaultReport& f = rig.master->fault();
  EXPECT_EQ(f.cause, FaultCause::kEmcy);
  EXPECT_EQ(f.node, 3);
  EXPECT_EQ(f.emcy_code, 0x2310);
  EXPECT_STREQ(f.message, "node 3 (j3): EMCY 0x2310 continuous over current (error register 0x03)");
  EXPECT_LE(s.cycle() - inject_cycle, 2u);
  EXPECT_EQ(rig.drives->drive(2).state(), State::kFault);
}

// Helper for the remaining faults: steps (at most `limit` cycles) until the
// stream leaves kRunning, which must be for a quick stop.
void StepUntilFault(Streamer& s, int limit) {
  for (int i = 0; i < limit; ++i)
    if (s.Step() != StreamState::kRunning) break;
  EXPECT_EQ(s.state(), StreamState::kStopping);
}

// Quick stop reached the healthy drives: they are in Quick stop active (the
// disable-voltage command after stop_cycles has not been applied: no SYNC yet).
void ExpectQuickStopped(StreamRig& rig, int except) {
  for (int j = 0; j < 7; ++j) {
    if (j == except) continue;
    EXPECT_EQ(rig.drives->drive(j).state(), State::kQuickStopActive) << "joint " << j;
  }
}

TEST(StreamerFaults, HeartbeatLossEndsInQuickStopWithinTwoCyclesOfTheTimeout) {
  StreamRig rig;
  TrajectoryFeed feed(rig.view);
  Streamer s(*rig.master, rig.clock, {0.5, 2});
  ASSERT_NO_FATAL_FAILURE(StartAndRun(rig, s, feed, 50));
  rig.drives->drive(4).InjectStopHeartbeat(true);
  const int64_t stopped_at = rig.clock.Now();
  StepUntilFault(s, 100);
  const FaultReport& f = rig.master->fault();
  EXPECT_EQ(f.cause, FaultCause::kHeartbeatLost);
  EXPECT_EQ(f.node, 5);
  EXPECT_NE(std::string(f.message).find("node 5 (j5): no heartbeat for"), std::string::npos)
      << f.message;
  // The last heartbeat came at most one heartbeat period before the stop;
  // detection must follow the 250 ms timeout by at most 2 cycles (40 ms).
  const int64_t detected = rig.clock.Now();
  EXPECT_LE(detected - stopped_at, (250 + 40) * kNsPerMs);
  EXPECT_GE(detected - stopped_at, (250 - 100) * kNsPerMs);
  ExpectQuickStopped(rig, -1);
}

TEST(StreamerFaults, FollowingErrorEndsInQuickStopWithinTwoCycles) {
  StreamRig rig;
  TrajectoryFeed feed(rig.view);
  Streamer s(*rig.master, rig.clock, {0.5, 2});
  ASSERT_NO_FATAL_FAILURE(StartAndRun(rig, s, feed, 120));
  rig.drives->drive(3).InjectFreezePosition(true);
  const double window = rig.cfg.following_error_rad * rig.cfg.joint[3].counts_per_rad;
  // Step while watching the true error of the frozen drive.
  uint64_t exceeded_at = 0;
  for (int c = 0; c < 200 && s.state() == StreamState::kRunning; ++c) {
    s.Step();
    const double err = std::fabs(rig.drives->drive(3).target() - rig.drives->drive(3).position());
    if (exceeded_at == 0 && err > window) exceeded_at = s.cycle();
  }
  ASSERT_EQ(s.state(), StreamState::kStopping);
  const FaultReport& f = rig.master->fault();
  EXPECT_EQ(f.cause, FaultCause::kFollowingError);
  EXPECT_EQ(f.node, 4);
  ASSERT_GT(exceeded_at, 0u);
  EXPECT_LE(f.cycle + 1 - exceeded_at, 2u) << f.message;
  ExpectQuickStopped(rig, 3);
}

TEST(StreamerFaults, BusOffEndsInQuickStopWithinTwoCycles) {
  StreamRig rig;
  TrajectoryFeed feed(rig.view);
  Streamer s(*rig.master, rig.clock, {0.5, 3});
  ASSERT_NO_FATAL_FAILURE(StartAndRun(rig, s, feed, 80));
  // Controller off the bus for one cycle, then restarted (restart-ms 20).
  rig.bus.InjectBusOff(rig.port, 20 * kNsPerMs);
  const uint64_t at = s.cycle();
  StepUntilFault(s, 10);
  const FaultReport& f = rig.master->fault();
  EXPECT_EQ(f.cause, FaultCause::kBusOff);
  EXPECT_EQ(f.node, 0);
  EXPECT_NE(std::string(f.message).find("bus-off"), std::string::npos) << f.message;
  EXPECT_EQ(f.cycle, at);
  // The quick stop of the detection cycle could not be sent; the repetition
  // in the next cycle goes out once the controller has restarted.
  s.Step();
  ExpectQuickStopped(rig, -1);
  EXPECT_EQ(s.Run(), StreamState::kFaulted);
}

TEST(StreamerFaults, DroppedFramesEndInQuickStopWithinTwoCycles) {
  StreamRig rig;
  TrajectoryFeed feed(rig.view);
  Streamer s(*rig.master, rig.clock, {0.5, 2});
  ASSERT_NO_FATAL_FAILURE(StartAndRun(rig, s, feed, 60));
  // Everything node 6 sends is lost on the way to the master.
  LinkFaults lf;
  lf.id_mask = 0x7F;
  lf.id_match = 6;
  lf.loss_probability = 1.0;
  rig.bus.SetFaults(rig.port, lf);
  const uint64_t at = s.cycle();
  StepUntilFault(s, 10);
  const FaultReport& f = rig.master->fault();
  EXPECT_EQ(f.cause, FaultCause::kNoFeedback);
  EXPECT_EQ(f.node, 6);
  EXPECT_STREQ(f.message, "node 6 (j6): no TPDO (0x186) after 1 SYNC(s)");
  EXPECT_LE(f.cycle + 1 - at, 2u);
  ExpectQuickStopped(rig, -1);  // node 6 still hears the master
}

TEST(StreamerFaults, StalledProducerEndsInQuickStopWithinTwoCycles) {
  StreamRig rig;
  TrajectoryFeed feed(rig.view, 100);  // the producer published 100 of 350 points, then stalls
  Streamer s(*rig.master, rig.clock, {0.5, 2});
  ASSERT_NO_FATAL_FAILURE(StartAndRun(rig, s, feed, 0));
  StepUntilFault(s, 400);
  const FaultReport& f = rig.master->fault();
  EXPECT_EQ(f.cause, FaultCause::kProducerStalled);
  // Cycle k needs knots up to k+2 (Hermite tangent): the stall shows at cycle 99.
  EXPECT_EQ(f.cycle, 98u);
  EXPECT_NE(std::string(f.message).find("point 101 not available"), std::string::npos) << f.message;
  ExpectQuickStopped(rig, -1);
}

TEST(StreamerFaults, OperatorStopQuickStopsAndDisables) {
  StreamRig rig;
  TrajectoryFeed feed(rig.view);
  Streamer s(*rig.master, rig.clock, {0.5, 3});
  ASSERT_NO_FATAL_FAILURE(StartAndRun(rig, s, feed, 30));
  s.RequestStop();
  EXPECT_EQ(s.Step(), StreamState::kStopping);
  EXPECT_EQ(rig.master->fault().cause, FaultCause::kOperatorStop);
  ExpectQuickStopped(rig, -1);
  EXPECT_EQ(s.Run(), StreamState::kFaulted);
  // Disable voltage goes out with the final SYNC: drives end in Switch on disabled.
  for (int j = 0; j < 7; ++j) EXPECT_EQ(rig.drives->drive(j).state(), State::kSwitchOnDisabled);
}

}  // namespace
}  // namespace hndp::bridge::test
