#include <gtest/gtest.h>

#include <cmath>

#include "hndp/kinematics.h"
#include "hndp/trainer/trajectory_check.h"

namespace {

hndp::trainer::JointTrajectory Hold(int points) {
  hndp::trainer::JointTrajectory t;
  t.dof = 7;
  for (int k = 0; k < points; ++k) t.q.insert(t.q.end(), hndp::kPandaHome, hndp::kPandaHome + 7);
  return t;
}

TEST(CheckJointLimits, HoldingStillIsFine) {
  const auto r = hndp::trainer::CheckJointLimits(hndp::PandaRobot(), hndp::kPandaHome, Hold(350));
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.velocity_ratio, 0);
}

TEST(CheckJointLimits, NamesJointQuantityAndTimeOfTheWorstViolation) {
  auto t = Hold(350);
  // A 0.05 rad step on j2 at point 100 (t = 2.02 s): 2.5 rad/s > 2.175.
  for (int k = 100; k < 350; ++k) t.point(k)[1] += 0.05;
  const auto r = hndp::trainer::CheckJointLimits(hndp::PandaRobot(), hndp::kPandaHome, t);
  ASSERT_FALSE(r.ok);
  // Worst first: jerk 0.05/0.02^3 = 6250 > 3750 is ratio 1.67 ... acceleration 125 / 7.5 = 16.7.
  EXPECT_EQ(r.violations[0], "j2 acceleration 125.000 rad/s^2 at t=2.02 s exceeds 7.500");
  EXPECT_NEAR(r.velocity_ratio, 2.5 / 2.175, 1e-9);
}

TEST(CheckJointLimits, NotEndingAtRestFails) {
  auto t = Hold(350);
  // Constant 0.5 rad/s on j1 over the last 50 points, then the trajectory stops.
  for (int k = 300; k < 350; ++k) t.point(k)[0] += 0.01 * (k - 299);
  const auto r = hndp::trainer::CheckJointLimits(hndp::PandaRobot(), hndp::kPandaHome, t);
  EXPECT_FALSE(r.ok);  // stopping from 0.5 rad/s in one step: 25 rad/s^2 > 15
  EXPECT_NEAR(r.final_speed, 0.5, 1e-9);
}

TEST(CheckJointLimits, PositionLimitAndNanAndShape) {
  auto t = Hold(10);
  t.point(5)[3] = 0.0;  // j4 must stay below -0.0698
  auto r = hndp::trainer::CheckJointLimits(hndp::PandaRobot(), hndp::kPandaHome, t);
  ASSERT_FALSE(r.ok);
  bool named = false;
  for (const auto& v : r.violations) named |= v.rfind("j4 position 0.0000 rad at t=0.12 s", 0) == 0;
  EXPECT_TRUE(named);
  t = Hold(10);
  t.q[12] = std::nan("");
  r = hndp::trainer::CheckJointLimits(hndp::PandaRobot(), hndp::kPandaHome, t);
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.violations[0], "point 1 j6 is not finite");
  t = Hold(10);
  t.dof = 6;
  r = hndp::trainer::CheckJointLimits(hndp::PandaRobot(), hndp::kPandaHome, t);
  EXPECT_FALSE(r.ok);
}

}  // namespace
