// The pre-streaming limit check on hand-made trajectories with known derivatives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "hndp/kinematics.h"
#include "hndp/safety.h"

namespace hndp {
namespace {

// Minimum-jerk move of every joint from q0 by `delta` over T points at dt,
// starting and ending at rest (zero velocity and acceleration).
struct Traj {
  std::vector<float> y;
  TrajectoryView view;
};

Traj MinJerk(const double* q0, int T, double dt, double delta) {
  Traj t;
  t.y.resize(size_t(T) * 7);
  for (int j = 1; j <= T; ++j) {
    const double s = double(j) / T;
    const double p = 10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s;
    for (int d = 0; d < 7; ++d) t.y[size_t(j - 1) * 7 + d] = float(q0[d] + delta * p);
  }
  t.view = TrajectoryView{T, 7, dt, t.y.data(), nullptr, nullptr};
  return t;
}

Traj Hold(const double* q0, int T, double dt) { return MinJerk(q0, T, dt, 0); }

const RobotModel kPanda = PandaRobot();

TEST(Safety, SmoothMoveIsSafeAndPeaksMatchTheAnalyticValues) {
  const double delta = 0.5, dt = 0.02;
  const int T = 350;  // 7 s
  Traj t = MinJerk(kPandaHome, T, dt, delta);
  SafetyReport r;
  EXPECT_TRUE(CheckTrajectory(kPanda, t.view, kPandaHome, nullptr, {}, &r));
  EXPECT_EQ(r.violation_count, 0);
  // Min-jerk peaks: v = 1.875 D/Tf, a = 5.7735 D/Tf^2, jerk = 60 D/Tf^3.
  const double Tf = T * dt;
  EXPECT_NEAR(r.peak_velocity[0], 1.875 * delta / Tf, 1e-3);
  EXPECT_NEAR(r.peak_acceleration[0], 5.7735 * delta / (Tf * Tf), 2e-3);
  EXPECT_NEAR(r.peak_jerk[0], 60 * delta / (Tf * Tf * Tf), 0.03);
}

TEST(Safety, PositionOutsideLimitsNamesJointAndPoint) {
  Traj t = Hold(kPandaHome, 100, 0.02);
  t.y[size_t(40) * 7 + 3] = -0.01f;  // j4 q_max is -0.0698
  SafetyReport r;
  EXPECT_FALSE(CheckTrajectory(kPanda, t.view, kPandaHome, nullptr, {}, &r));
  bool found = false;
  for (int i = 0; i < r.reported; ++i)
    if (r.violations[i].kind == ViolationKind::kPositionAboveMax) {
      EXPECT_EQ(r.violations[i].joint, 3);
      EXPECT_EQ(r.violations[i].point, 40);
      EXPECT_DOUBLE_EQ(r.violations[i].limit, -0.0698);
      found = true;
    }
  EXPECT_TRUE(found);
  char line[160];
  FormatViolation(r.violations[0], "j4", line, sizeof line);
  EXPECT_NE(std::string(line).find("joint 3 (j4) point 40"), std::string::npos) << line;
}

TEST(Safety, VelocityJumpMidwayIsVelocityAccelerationAndJerk) {
  // From point 50 on, joint 2 is offset by 0.05 rad: 2.5 rad/s over one 20 ms
  // step, over its 2.175 limit.
  Traj t = Hold(kPandaHome, 100, 0.02);
  for (int j = 50; j < 100; ++j) t.y[size_t(j) * 7 + 2] += 0.05f;
  SafetyReport r;
  EXPECT_FALSE(CheckTrajectory(kPanda, t.view, kPandaHome, nullptr, {}, &r));
  ASSERT_GE(r.reported, 1);
  const Violation& v = r.violations[0];
  EXPECT_EQ(v.kind, ViolationKind::kVelocity);
  EXPECT_EQ(v.joint, 2);
  EXPECT_EQ(v.point, 50);
  EXPECT_NEAR(v.value, 2.5, 1e-4);
  EXPECT_DOUBLE_EQ(v.limit, 2.175);
  EXPECT_EQ(r.violations[1].kind, ViolationKind::kAcceleration);
  // A margin: at 0.5 of the limits a smaller step is refused too.
  Traj u = Hold(kPandaHome, 100, 0.02);
  for (int j = 50; j < 100; ++j) u.y[size_t(j) * 7 + 2] += 0.03f;  // 1.5 rad/s
  SafetyOptions half;
  half.limit_scale = 0.5;
  EXPECT_TRUE(
      CheckTrajectory(kPanda, Hold(kPandaHome, 10, 0.02).view, kPandaHome, nullptr, half, &r));
  EXPECT_FALSE(CheckTrajectory(kPanda, u.view, kPandaHome, nullptr, half, &r));
}

TEST(Safety, JerkAloneAtOneKilohertz) {
  // At 1 kHz, an acceleration that flips between +-10 rad/s^2 each step
  // (within a_max 15) is a jerk of 20000 rad/s^3 (> 7500). Built from the
  // accelerations so positions stay tiny.
  const int T = 40;
  const double dt = 0.001;
  std::vector<float> y(size_t(T) * 7);
  double q = kPandaHome[0], v = 0;
  for (int j = 0; j < T; ++j) {
    const double a = (j % 2 == 0) ? 10 : -10;
    v += a * dt;
    q += v * dt;
    for (int d = 0; d < 7; ++d) y[size_t(j) * 7 + d] = float(d == 0 ? q : kPandaHome[d]);
  }
  TrajectoryView view{T, 7, dt, y.data(), nullptr, nullptr};
  SafetyReport r;
  EXPECT_FALSE(CheckTrajectory(kPanda, view, kPandaHome, nullptr, {}, &r));
  int jerk = 0, other = 0;
  for (int i = 0; i < r.reported; ++i) {
    const Violation& x = r.violations[i];
    if (x.kind == ViolationKind::kJerk)
      ++jerk;
    else if (x.kind != ViolationKind::kStartJump && x.kind != ViolationKind::kEndNotAtRest)
      ++other;
  }
  EXPECT_GT(jerk, 10);
  EXPECT_EQ(other, 0);
}

TEST(Safety, FirstPointFarFromMeasuredStateIsAStartJump) {
  Traj t = Hold(kPandaHome, 50, 0.02);
  double measured[7];
  for (int d = 0; d < 7; ++d) measured[d] = kPandaHome[d];
  measured[5] += 0.2;  // the robot is 0.2 rad away from where the plan starts
  SafetyReport r;
  EXPECT_FALSE(CheckTrajectory(kPanda, t.view, measured, nullptr, {}, &r));
  ASSERT_GE(r.reported, 1);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::kStartJump);
  EXPECT_EQ(r.violations[0].joint, 5);
  EXPECT_EQ(r.violations[0].point, 0);
  EXPECT_EQ(r.violations[0].derivative, 1);
}

TEST(Safety, EndingAtSpeedIsNotAtRest) {
  // A constant 0.5 rad/s ramp (well under v_max) that simply stops: stopping
  // within one period needs 25 rad/s^2.
  const int T = 100;
  // Velocity eases in over 10 points (2.5 rad/s^2), so the start is not the problem.
  std::vector<float> y(size_t(T) * 7);
  double q = kPandaHome[0];
  for (int j = 0; j < T; ++j) {
    q += std::min(0.5, 0.05 * (j + 1)) * 0.02;
    for (int d = 0; d < 7; ++d) y[size_t(j) * 7 + d] = float(d == 0 ? q : kPandaHome[d]);
  }
  TrajectoryView view{T, 7, 0.02, y.data(), nullptr, nullptr};
  SafetyReport r;
  EXPECT_FALSE(CheckTrajectory(kPanda, view, kPandaHome, nullptr, {}, &r));
  bool end = false;
  for (int i = 0; i < r.reported; ++i)
    if (r.violations[i].kind == ViolationKind::kEndNotAtRest) {
      end = true;
      EXPECT_EQ(r.violations[i].point, T);
      EXPECT_EQ(r.violations[i].derivative, 2);
    }
  EXPECT_TRUE(end);
}

TEST(Safety, NonFiniteIsReportedOnceAndMeasuredVelocityMustBeRest) {
  Traj t = Hold(kPandaHome, 30, 0.02);
  t.y[size_t(10) * 7 + 1] = NAN;
  SafetyReport r;
  EXPECT_FALSE(CheckTrajectory(kPanda, t.view, kPandaHome, nullptr, {}, &r));
  EXPECT_EQ(r.violation_count, 1);
  EXPECT_EQ(r.violations[0].kind, ViolationKind::kNonFinite);
  EXPECT_EQ(r.violations[0].point, 10);

  const double dq[7] = {0, 0, 0, 0.01, 0, 0, 0};
  Traj h = Hold(kPandaHome, 30, 0.02);
  EXPECT_FALSE(CheckTrajectory(kPanda, h.view, kPandaHome, dq, {}, &r));
  EXPECT_EQ(r.violations[0].kind, ViolationKind::kStartNotAtRest);
  EXPECT_EQ(r.violations[0].joint, 3);
}

// A chunk of a continuing motion: moving at the measured velocity at the
// start, still moving at the end, each step under v_max.
TEST(Safety, PlanChunkOptionsCheckPositionsAndVelocitiesOnly) {
  const int T = 5;
  const double dt = 0.05;
  double dq[7] = {}, q0[7];
  std::vector<float> y(size_t(T) * 7);
  for (int d = 0; d < 7; ++d) {
    q0[d] = kPandaHome[d];
    dq[d] = 0.5 + 0.1 * d;  // rad/s, constant
    for (int j = 0; j < T; ++j) y[size_t(j) * 7 + d] = float(q0[d] + dq[d] * dt * (j + 1));
  }
  const TrajectoryView chunk{T, 7, dt, y.data(), nullptr, nullptr};
  SafetyReport r;
  // As a whole motion: it does not start at rest and cannot stop in one period.
  EXPECT_FALSE(CheckTrajectory(kPanda, chunk, q0, dq, SafetyOptions{}, &r));
  EXPECT_EQ(r.violations[0].kind, ViolationKind::kStartNotAtRest);
  bool end = false;
  for (int i = 0; i < r.reported; ++i) end |= r.violations[i].kind == ViolationKind::kEndNotAtRest;
  EXPECT_TRUE(end);
  // As a chunk: safe, and the peaks are the chunk's own (nothing after point T).
  const SafetyOptions o = PlanChunkSafetyOptions();
  EXPECT_FALSE(o.require_start_at_rest || o.require_end_at_rest || o.check_acceleration ||
               o.check_jerk);
  EXPECT_TRUE(CheckTrajectory(kPanda, chunk, q0, dq, o, &r));
  EXPECT_EQ(r.violation_count, 0);
  for (int d = 0; d < 7; ++d) EXPECT_NEAR(r.peak_velocity[d], dq[d], 1e-4) << d;

  // Still checked on chunks: positions, velocities (the first step from the
  // measured state as a start jump), finiteness.
  std::vector<float> fast = y;
  fast[size_t(2) * 7 + 1] += 0.2f;  // 4 rad/s into point 2, then back
  EXPECT_FALSE(CheckTrajectory(kPanda, TrajectoryView{T, 7, dt, fast.data()}, q0, dq, o, &r));
  EXPECT_EQ(r.violations[0].kind, ViolationKind::kVelocity);
  EXPECT_EQ(r.violations[0].point, 2);
  EXPECT_EQ(r.violations[0].joint, 1);
  for (int i = 0; i < r.reported; ++i) EXPECT_EQ(r.violations[i].derivative, 1) << i;
  double far[7];
  std::copy(q0, q0 + 7, far);
  far[4] -= 0.3;  // the measured state is 0.3 rad from the plan's first point
  EXPECT_FALSE(CheckTrajectory(kPanda, chunk, far, dq, o, &r));
  EXPECT_EQ(r.violations[0].kind, ViolationKind::kStartJump);
  EXPECT_EQ(r.violations[0].derivative, 1);
  std::vector<float> out = y;
  out[size_t(4) * 7 + 3] = -0.01f;  // j4 q_max is -0.0698 (and a velocity jump)
  EXPECT_FALSE(CheckTrajectory(kPanda, TrajectoryView{T, 7, dt, out.data()}, q0, dq, o, &r));
  EXPECT_EQ(r.violations[0].kind, ViolationKind::kPositionAboveMax);
  out[size_t(4) * 7 + 3] = NAN;
  EXPECT_FALSE(CheckTrajectory(kPanda, TrajectoryView{T, 7, dt, out.data()}, q0, dq, o, &r));
  EXPECT_EQ(r.violations[0].kind, ViolationKind::kNonFinite);

  // Each rule can be turned back on by itself.
  SafetyOptions with_accel = o;
  with_accel.check_acceleration = true;
  EXPECT_FALSE(
      CheckTrajectory(kPanda, TrajectoryView{T, 7, dt, fast.data()}, q0, dq, with_accel, &r));
  bool accel = false, jerk = false;
  for (int i = 0; i < r.reported; ++i) {
    accel |= r.violations[i].kind == ViolationKind::kAcceleration;
    jerk |= r.violations[i].kind == ViolationKind::kJerk;
  }
  EXPECT_TRUE(accel);
  EXPECT_FALSE(jerk);
  SafetyOptions with_end = o;
  with_end.require_end_at_rest = true;
  with_end.check_acceleration = true;
  EXPECT_FALSE(CheckTrajectory(kPanda, chunk, q0, dq, with_end, &r));
  EXPECT_EQ(r.violations[0].kind, ViolationKind::kEndNotAtRest);
}

TEST(Safety, ReportKeepsTheFirstViolationsAndCountsAll) {
  Traj t = Hold(kPandaHome, 200, 0.02);
  for (int j = 0; j < 200; ++j)
    for (int d = 0; d < 7; ++d) t.y[size_t(j) * 7 + d] = 10.f;  // above every q_max
  SafetyReport r;
  EXPECT_FALSE(CheckTrajectory(kPanda, t.view, kPandaHome, nullptr, {}, &r));
  EXPECT_EQ(r.reported, SafetyReport::kMaxReported);
  EXPECT_GT(r.violation_count, 200 * 7);
  for (int i = 1; i < r.reported; ++i) EXPECT_LE(r.violations[i - 1].point, r.violations[i].point);
}

TEST(Safety, MalformedInputIsNeverSafe) {
  Traj t = Hold(kPandaHome, 10, 0.02);
  SafetyReport r;
  TrajectoryView bad = t.view;
  bad.period = 0;
  EXPECT_FALSE(CheckTrajectory(kPanda, bad, kPandaHome, nullptr, {}, &r));
  bad = t.view;
  bad.dof = 6;
  EXPECT_FALSE(CheckTrajectory(kPanda, bad, kPandaHome, nullptr, {}, &r));
  EXPECT_FALSE(CheckTrajectory(kPanda, t.view, nullptr, nullptr, {}, &r));
}

TEST(Safety, AllocatesNothing) {
  Traj good = MinJerk(kPandaHome, 350, 0.02, 0.3);
  Traj bad = Hold(kPandaHome, 350, 0.02);
  for (auto& v : bad.y) v = 9.f;
  SafetyReport r;
  char line[200];
  test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    CheckTrajectory(kPanda, good.view, kPandaHome, nullptr, {}, &r);
    CheckTrajectory(kPanda, bad.view, kPandaHome, nullptr, {}, &r);
    FormatViolation(r.violations[0], "j1", line, sizeof line);
  }
  EXPECT_EQ(scope.Count(), 0u);
}

}  // namespace
}  // namespace hndp
