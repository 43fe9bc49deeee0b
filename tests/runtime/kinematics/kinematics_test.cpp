#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "alloc_counter.h"
#include "hndp/constants.h"
#include "hndp/kinematics.h"

namespace {

using hndp::kPi;

// Independent oracle: the chain composed from Eigen's elementary transforms.
Eigen::Isometry3d EigenChain(const hndp::RobotModel& r, const double* q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < r.dof; ++i) {
    const auto& l = r.links[i];
    t = t * Eigen::AngleAxisd(l.alpha, Eigen::Vector3d::UnitX()) * Eigen::Translation3d(l.a, 0, 0) *
        Eigen::AngleAxisd(q[i] + l.theta_offset, Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(0, 0, l.d);
  }
  return t * Eigen::Translation3d(0, 0, 0.107);
}

TEST(PandaForwardKinematics, AllZeroJointsPutFlangeAtDocumentedPoint) {
  const hndp::RobotModel panda = hndp::PandaRobot();
  const double q[7] = {0, 0, 0, 0, 0, 0, 0};
  hndp::Pose tool, flange;
  ASSERT_TRUE(hndp::ForwardKinematics(panda, q, &tool, &flange));
  EXPECT_NEAR(flange.position[0], 0.088, 1e-9);
  EXPECT_NEAR(flange.position[1], 0.0, 1e-9);
  EXPECT_NEAR(flange.position[2], 0.926, 1e-9);
  // Zero joints: flange z axis points straight down (rotation diag(1,-1,-1)).
  EXPECT_NEAR(flange.rotation[8], -1.0, 1e-9);
  EXPECT_NEAR(flange.rotation[0], 1.0, 1e-9);
}

TEST(PandaForwardKinematics, HomePoseFlangePointsDown) {
  const hndp::RobotModel panda = hndp::PandaRobot();
  hndp::Pose flange;
  ASSERT_TRUE(hndp::ForwardKinematics(panda, hndp::kPandaHome, nullptr, &flange));
  EXPECT_NEAR(flange.position[0], 0.3069, 1e-4);
  EXPECT_NEAR(flange.position[1], 0.0, 1e-9);
  EXPECT_NEAR(flange.position[2], 0.5903, 1e-4);
  // z axis of the flange (third column) is -z of the base.
  EXPECT_NEAR(flange.rotation[2], 0.0, 1e-9);
  EXPECT_NEAR(flange.rotation[5], 0.0, 1e-9);
  EXPECT_NEAR(flange.rotation[8], -1.0, 1e-9);
}

TEST(PandaForwardKinematics, MatchesEigenOracleAtRandomConfigurations) {
  const hndp::RobotModel panda = hndp::PandaRobot();
  std::srand(7);
  for (int trial = 0; trial < 200; ++trial) {
    double q[7];
    for (int i = 0; i < 7; ++i) {
      const double u = std::rand() / static_cast<double>(RAND_MAX);
      q[i] = panda.limits[i].q_min + u * (panda.limits[i].q_max - panda.limits[i].q_min);
    }
    hndp::Pose flange;
    ASSERT_TRUE(hndp::ForwardKinematics(panda, q, nullptr, &flange));
    const Eigen::Isometry3d ref = EigenChain(panda, q);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(flange.position[r], ref.translation()[r], 1e-12);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(flange.rotation[r * 3 + c], ref.linear()(r, c), 1e-12);
    }
  }
}

TEST(PandaForwardKinematics, ToolOffsetIsAppliedInFlangeFrame) {
  hndp::RobotModel panda = hndp::PandaRobot();
  panda.tool.position[2] = 0.2;  // a 20 cm stick along the flange z axis
  hndp::Pose tool, flange;
  ASSERT_TRUE(hndp::ForwardKinematics(panda, hndp::kPandaHome, &tool, &flange));
  EXPECT_NEAR(tool.position[0], flange.position[0], 1e-9);
  EXPECT_NEAR(tool.position[2], flange.position[2] - 0.2, 1e-9);  // pointing down
}

TEST(PandaForwardKinematics, LinkFramesEndAtFlangeAndTool) {
  hndp::RobotModel panda = hndp::PandaRobot();
  panda.tool.position[0] = 0.05;
  hndp::Pose frames[hndp::LinkFrameCount(7)];
  ASSERT_TRUE(hndp::LinkFrames(panda, hndp::kPandaHome, frames));
  hndp::Pose tool, flange;
  ASSERT_TRUE(hndp::ForwardKinematics(panda, hndp::kPandaHome, &tool, &flange));
  EXPECT_EQ(frames[0].position[2], 0.0);
  EXPECT_NEAR(frames[1].position[2], 0.333, 1e-12);  // shoulder height
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(frames[8].position[r], flange.position[r], 1e-12);
    EXPECT_NEAR(frames[9].position[r], tool.position[r], 1e-12);
  }
}

TEST(PandaForwardKinematics, JacobianMatchesFiniteDifferences) {
  hndp::RobotModel panda = hndp::PandaRobot();
  panda.tool.position[0] = 0.03;
  panda.tool.position[2] = 0.15;
  const double q0[7] = {0.3, -0.5, 0.2, -2.0, 0.4, 1.8, -0.6};
  double jac[6 * 7];
  hndp::Pose tool0;
  ASSERT_TRUE(hndp::ToolJacobian(panda, q0, jac, &tool0));
  const double h = 1e-6;
  for (int j = 0; j < 7; ++j) {
    double q[7];
    std::copy(q0, q0 + 7, q);
    q[j] += h;
    hndp::Pose tool1;
    ASSERT_TRUE(hndp::ForwardKinematics(panda, q, &tool1));
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(jac[r * 7 + j], (tool1.position[r] - tool0.position[r]) / h, 1e-5);
    }
    // Angular part: dR R^T ≈ skew(omega) h.
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r0(tool0.rotation),
        r1(tool1.rotation);
    const Eigen::Matrix3d w = (r1 - r0) * r0.transpose() / h;
    EXPECT_NEAR(jac[3 * 7 + j], w(2, 1), 1e-5);
    EXPECT_NEAR(jac[4 * 7 + j], w(0, 2), 1e-5);
    EXPECT_NEAR(jac[5 * 7 + j], w(1, 0), 1e-5);
  }
}

TEST(PandaForwardKinematics, RejectsBadInputAndLeavesOutputUntouched) {
  const hndp::RobotModel panda = hndp::PandaRobot();
  double q[7] = {0, 0, 0, 0, 0, 0, 0};
  q[3] = std::numeric_limits<double>::quiet_NaN();
  hndp::Pose tool;
  tool.position[0] = 42;
  EXPECT_FALSE(hndp::ForwardKinematics(panda, q, &tool));
  EXPECT_EQ(tool.position[0], 42);
  EXPECT_FALSE(hndp::ForwardKinematics(panda, nullptr, &tool));
  hndp::RobotModel bad = panda;
  bad.dof = 0;
  EXPECT_FALSE(hndp::ForwardKinematics(bad, hndp::kPandaHome, &tool));
  bad.dof = hndp::kMaxJoints + 1;
  EXPECT_FALSE(hndp::ForwardKinematics(bad, hndp::kPandaHome, &tool));
}

TEST(PandaForwardKinematics, AllocatesNothing) {
  const hndp::RobotModel panda = hndp::PandaRobot();
  hndp::Pose tool, flange, frames[hndp::LinkFrameCount(7)];
  double jac[42];
  hndp::test::AllocationScope scope;
  bool ok = hndp::ForwardKinematics(panda, hndp::kPandaHome, &tool, &flange);
  ok = ok && hndp::LinkFrames(panda, hndp::kPandaHome, frames);
  ok = ok && hndp::ToolJacobian(panda, hndp::kPandaHome, jac);
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_TRUE(ok);
}

TEST(PandaRobot, LimitsMatchLibfranka) {
  const hndp::RobotModel p = hndp::PandaRobot();
  ASSERT_EQ(p.dof, 7);
  EXPECT_DOUBLE_EQ(p.limits[3].q_max, -0.0698);
  EXPECT_DOUBLE_EQ(p.limits[5].q_min, -0.0175);
  EXPECT_DOUBLE_EQ(p.limits[5].q_max, 3.7525);
  EXPECT_DOUBLE_EQ(p.limits[3].v_max, 2.175);
  EXPECT_DOUBLE_EQ(p.limits[4].v_max, 2.61);
  EXPECT_DOUBLE_EQ(p.limits[1].a_max, 7.5);
  EXPECT_DOUBLE_EQ(p.limits[6].j_max, 10000);
  // The home pose is inside the position limits.
  for (int i = 0; i < 7; ++i) {
    EXPECT_GT(hndp::kPandaHome[i], p.limits[i].q_min);
    EXPECT_LT(hndp::kPandaHome[i], p.limits[i].q_max);
  }
  EXPECT_NEAR(hndp::kPandaHome[3], -3 * kPi / 4, 1e-15);
}

}  // namespace
