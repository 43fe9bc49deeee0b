// Each task's reward and success on hand-made states, from the numbers
// docs/RL.md states (not from the code's constants).
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hndp/rl/jaco_env.h"

namespace hndp::rl {
namespace {

// Puts free body `joint` at `p` with linear velocity `v` (upright), then
// scores the state.
StepResult Place(JacoEnv& env, const char* joint, std::array<double, 3> p,
                 std::array<double, 3> v = {0, 0, 0}) {
  const mjModel* m = env.model();
  const int id = mj_name2id(m, mjOBJ_JOINT, joint);
  double* q = env.data()->qpos + m->jnt_qposadr[id];
  double* dq = env.data()->qvel + m->jnt_dofadr[id];
  for (int i = 0; i < 3; ++i) {
    q[i] = p[size_t(i)];
    dq[i] = v[size_t(i)];
    dq[3 + i] = 0;
  }
  q[3] = 1;
  q[4] = q[5] = q[6] = 0;
  return env.Score();
}

class ThrowReward : public ::testing::Test {
 protected:
  void SetUp() override {
    env_ = MakeJacoEnv("throw", 1);
    obs_.resize(25);
    env_->Reset(std::vector<double>{kGoalY}, obs_);
  }
  static constexpr double kGoalY = 0.3;   // box centre (0.85, 0.3)
  static constexpr double kStartD = 0.5;  // cube start (0.45, 0): hypot(0.4, 0.3)
  std::unique_ptr<JacoEnv> env_;
  std::vector<double> obs_;
};

TEST_F(ThrowReward, CubeAtRestInTheBoxIsASuccess) {
  // On the box floor (0.01 m thick), off centre but inside the walls.
  const StepResult r = Place(*env_, "cube", {0.85 + 0.1, kGoalY - 0.1, 0.035});
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.reward, 40.0);  // planar distance 0.141 < 0.18
}

TEST_F(ThrowReward, CubeBesideTheBoxIsNot) {
  const StepResult r = Place(*env_, "cube", {0.85, kGoalY - 0.25, 0.025});
  EXPECT_FALSE(r.success);
  EXPECT_NEAR(r.reward, 40 * (1 - 0.25 / kStartD), 1e-12);  // 20
}

TEST_F(ThrowReward, NearTheGoalButOnTheWallIsRewardedButNoSuccess) {
  // 0.17 m from the centre: within 0.18 (full reward), outside the 0.15 m
  // inner half-width, lying on the 0.10 m wall.
  const StepResult r = Place(*env_, "cube", {0.85 + 0.17, kGoalY, 0.125});
  EXPECT_EQ(r.reward, 40.0);
  EXPECT_FALSE(r.success);
}

TEST_F(ThrowReward, CubeStillMovingOrAboveTheRimIsNoSuccessYet) {
  EXPECT_FALSE(Place(*env_, "cube", {0.85, kGoalY, 0.035}, {0.5, 0, 0}).success);
  EXPECT_FALSE(Place(*env_, "cube", {0.85, kGoalY, 0.3}).success);
  EXPECT_TRUE(Place(*env_, "cube", {0.85, kGoalY, 0.035}, {0.05, 0, 0}).success);
}

TEST_F(ThrowReward, FartherThanTheStartEarnsNothing) {
  EXPECT_EQ(Place(*env_, "cube", {0.85, kGoalY - 0.6, 0.025}).reward, 0.0);
  EXPECT_EQ(Place(*env_, "cube", {0.45, 0.0, 0.025}).reward, 0.0);  // where it started
}

class PickReward : public ::testing::Test {
 protected:
  void SetUp() override {
    env_ = MakeJacoEnv("pick", 1);
    obs_.resize(23);
    env_->Reset(std::vector<double>{0.6, 0.2}, obs_);
    hand_ = env_->FingerCentre();  // the start pose: 0.15 m above the range's middle
  }
  std::unique_ptr<JacoEnv> env_;
  std::vector<double> obs_;
  std::array<double, 3> hand_{};
};

TEST_F(PickReward, CubeInTheHandEarnsItsHeight) {
  ASSERT_GT(hand_[2], 0.1);
  const StepResult r = Place(*env_, "cube", hand_);
  EXPECT_TRUE(r.success);
  EXPECT_DOUBLE_EQ(r.reward, hand_[2]);
}

TEST_F(PickReward, LiftedButOutOfTheHand) {
  // 0.12 m from the finger centre: beyond the reward's 0.1 m, within the
  // success's 0.15 m.
  const StepResult near = Place(*env_, "cube", {hand_[0], hand_[1] + 0.12, hand_[2]});
  EXPECT_EQ(near.reward, 0.0);
  EXPECT_TRUE(near.success);
  const StepResult far = Place(*env_, "cube", {hand_[0], hand_[1] + 0.2, hand_[2]});
  EXPECT_EQ(far.reward, 0.0);
  EXPECT_FALSE(far.success);
}

TEST_F(PickReward, NotHighEnough) {
  // 0.07 m up, 0.08 m under the finger centre: near the hand, below 0.08 m.
  const StepResult r = Place(*env_, "cube", {hand_[0], hand_[1], 0.07});
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(Place(*env_, "cube", {0.6, 0.2, 0.025}).success);  // on the floor
}

class CatchReward : public ::testing::Test {
 protected:
  void SetUp() override {
    env_ = MakeJacoEnv("catch", 1);
    obs_.resize(23);
    env_->Reset(std::vector<double>{0.1, 1.7}, obs_);
    hand_ = env_->FingerCentre();
  }
  std::unique_ptr<JacoEnv> env_;
  std::vector<double> obs_;
  std::array<double, 3> hand_{};
};

TEST_F(CatchReward, BallInTheHand) {
  const StepResult r = Place(*env_, "ball", {hand_[0] - 0.02, hand_[1], hand_[2] - 0.02});
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_TRUE(r.success);
}

TEST_F(CatchReward, BallPassingByOrOnTheFloor) {
  EXPECT_EQ(Place(*env_, "ball", {hand_[0], hand_[1] + 0.16, hand_[2]}).reward, 0.0);
  EXPECT_EQ(Place(*env_, "ball", {hand_[0], hand_[1] + 0.14, hand_[2]}).reward, 1.0);
  const StepResult floor = Place(*env_, "ball", {0.4, 0.1, 0.035});
  EXPECT_EQ(floor.reward, 0.0);
  EXPECT_FALSE(floor.success);
}

TEST(CatchStart, TheBallIsLaunchedFromItsContext) {
  auto env = MakeJacoEnv("catch", 1);
  std::vector<double> obs(23);
  env->Reset(std::vector<double>{-0.05, 1.85}, obs);
  EXPECT_EQ(obs[17], 3.0);
  EXPECT_EQ(obs[18], -0.05);
  EXPECT_EQ(obs[19], 1.85);
  EXPECT_EQ(obs[20], -7.0);
  EXPECT_EQ(obs[21], 0.0);
  EXPECT_EQ(obs[22], 0.0);
  env->Step(std::vector<double>(7, 0.0), obs);
  // 0.05 s of free flight (5 semi-implicit Euler steps of 0.01 s).
  EXPECT_NEAR(obs[17], 3.0 - 7 * 0.05, 1e-12);
  EXPECT_NEAR(obs[22], -9.81 * 0.05, 1e-9);
}

}  // namespace
}  // namespace hndp::rl
