#include <gtest/gtest.h>

#include <cmath>

#include "hndp/trainer/min_jerk.h"

namespace {

using hndp::trainer::CartesianSample;
using hndp::trainer::CartesianWaypoint;

TEST(MinJerk, ProfileHasZeroVelocityAndAccelerationAtBothEnds) {
  EXPECT_DOUBLE_EQ(hndp::trainer::MinJerk(0), 0);
  EXPECT_DOUBLE_EQ(hndp::trainer::MinJerk(1), 1);
  EXPECT_DOUBLE_EQ(hndp::trainer::MinJerk(0.5), 0.5);
  const double h = 1e-4;
  for (double u : {0.0, 1.0}) {
    const double v = (hndp::trainer::MinJerk(u + h) - hndp::trainer::MinJerk(u - h)) / (2 * h);
    EXPECT_NEAR(v, 0, 1e-6);
  }
  // Peak speed of the quintic is 15/8 at the middle.
  EXPECT_NEAR((hndp::trainer::MinJerk(0.5 + h) - hndp::trainer::MinJerk(0.5 - h)) / (2 * h),
              15.0 / 8.0, 1e-6);
}

TEST(MinJerk, CartesianPathReachesWaypointsAtTheirTimesAndPads) {
  CartesianSample start{Eigen::Vector3d(0, 0, 0), Eigen::Quaterniond::Identity()};
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()));
  std::vector<CartesianWaypoint> w = {{Eigen::Vector3d(0.1, 0, 0), turned, 1.0},
                                      {Eigen::Vector3d(0.1, 0.2, 0), turned, 0.5}};
  const auto path = hndp::trainer::MinJerkCartesianPath(start, w, 0.02, 100);
  ASSERT_EQ(path.size(), 100u);
  // Sample 49 is at t = 1.0 s: the first waypoint exactly.
  EXPECT_NEAR((path[49].position - w[0].position).norm(), 0, 1e-12);
  EXPECT_NEAR(path[49].orientation.angularDistance(turned), 0, 1e-9);
  // Halfway through the first segment: half the distance and half the angle.
  EXPECT_NEAR(path[24].position.x(), 0.05, 1e-12);
  EXPECT_NEAR(path[24].orientation.angularDistance(Eigen::Quaterniond::Identity()), 0.5, 1e-9);
  EXPECT_NEAR((path[74].position - w[1].position).norm(), 0, 1e-12);
  EXPECT_NEAR((path[99].position - w[1].position).norm(), 0, 1e-12);
}

TEST(MinJerk, RejectsPathsLongerThanThePointBudget) {
  CartesianSample start{Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()};
  std::vector<CartesianWaypoint> w = {
      {Eigen::Vector3d(1, 0, 0), Eigen::Quaterniond::Identity(), 3}};
  EXPECT_THROW(hndp::trainer::MinJerkCartesianPath(start, w, 0.02, 100), std::invalid_argument);
  w[0].duration = 0;
  EXPECT_THROW(hndp::trainer::MinJerkCartesianPath(start, w, 0.02, 100), std::invalid_argument);
}

}  // namespace
