#include <gtest/gtest.h>

#include "hndp/kinematics.h"
#include "hndp/trainer/ik.h"
#include "hndp/trainer/trajectory_check.h"

namespace {

using hndp::trainer::ToEigen;

TEST(Ik, RecoversPosesReachedByKnownJointAngles) {
  hndp::RobotModel panda = hndp::PandaRobot();
  panda.tool.position[2] = 0.1;
  std::srand(3);
  int solved = 0;
  for (int trial = 0; trial < 30; ++trial) {
    double q_true[7], q[7];
    for (int i = 0; i < 7; ++i) {
      q_true[i] = hndp::kPandaHome[i] + 0.4 * (std::rand() / double(RAND_MAX) - 0.5);
    }
    hndp::Pose target;
    ASSERT_TRUE(hndp::ForwardKinematics(panda, q_true, &target));
    const bool ok =
        hndp::trainer::SolveIk(panda, ToEigen(target), hndp::kPandaHome, hndp::kPandaHome, q);
    hndp::Pose reached;
    hndp::ForwardKinematics(panda, q, &reached);
    if (ok) {
      ++solved;
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(reached.position[r], target.position[r], 1e-4);
      for (int i = 0; i < 7; ++i) {
        EXPECT_GE(q[i], panda.limits[i].q_min);
        EXPECT_LE(q[i], panda.limits[i].q_max);
      }
    }
  }
  EXPECT_EQ(solved, 30);
}

TEST(Ik, UnreachableTargetIsReportedNotFaked) {
  const hndp::RobotModel panda = hndp::PandaRobot();
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 2.0, 0, 0.5;  // beyond the Panda's 0.855 m reach
  double q[7];
  EXPECT_FALSE(hndp::trainer::SolveIk(panda, far, hndp::kPandaHome, nullptr, q));
}

TEST(Ik, TrackedMinJerkPathIsSmoothAndWithinLimits) {
  const hndp::RobotModel panda = hndp::PandaRobot();
  hndp::Pose home;
  hndp::ForwardKinematics(panda, hndp::kPandaHome, &home);
  const Eigen::Isometry3d h = ToEigen(home);
  hndp::trainer::CartesianSample start{h.translation(), Eigen::Quaterniond(h.linear())};
  const Eigen::Quaterniond tilted =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY())) * start.orientation;
  std::vector<hndp::trainer::CartesianWaypoint> w = {
      {h.translation() + Eigen::Vector3d(0.2, 0.15, -0.3), tilted, 2.5},
      {h.translation(), start.orientation, 2.5}};
  const auto path = hndp::trainer::MinJerkCartesianPath(start, w, 0.02, 350);
  const auto traj = hndp::trainer::TrackCartesianPath(panda, hndp::kPandaHome, path, 0.02);
  ASSERT_EQ(traj.points(), 350);
  const auto check = hndp::trainer::CheckJointLimits(panda, hndp::kPandaHome, traj);
  EXPECT_TRUE(check.ok) << (check.violations.empty() ? "" : check.violations[0]);
  EXPECT_LT(check.final_speed, 1e-3);
  // Continuity: no joint moves more than 3 cm-equivalent per step.
  for (int k = 1; k < traj.points(); ++k) {
    for (int j = 0; j < 7; ++j) EXPECT_LT(std::abs(traj.point(k)[j] - traj.point(k - 1)[j]), 0.03);
  }
  // The path returns to the home pose.
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(traj.point(349)[j], hndp::kPandaHome[j], 0.05);
}

}  // namespace
