// The judges of scooping and pouring, exercised by the experts: every
// expert demo succeeds at every train and test location and respects every
// Panda limit; the expert planned for an object 5 cm away fails; holding
// still fails.
#include <gtest/gtest.h>

#include <cmath>

#include "hndp/constants.h"
#include "hndp/kinematics.h"
#include "hndp/trainer/tabletop.h"
#include "hndp/trainer/task.h"
#include "hndp/trainer/trajectory_check.h"

namespace {

using hndp::kPi;
using hndp::trainer::JointTrajectory;
using hndp::trainer::Scene;
using hndp::trainer::Split;

std::string Reasons(const hndp::trainer::Verdict& v) {
  std::string s;
  for (const auto& r : v.reasons) s += r + "; ";
  return s;
}

class TabletopTask : public ::testing::TestWithParam<std::string> {};

TEST_P(TabletopTask, ExpertSucceedsEverywhereWithinLimits) {
  const auto task = hndp::trainer::MakeTask(GetParam());
  for (Split split : {Split::kTrain, Split::kTest}) {
    for (int r = 0; r < task->RegionCount(split); ++r) {
      // A perturbed scene: the expert plans for the object where it really is.
      const Scene scene = task->SampleScene(split, r, 1, 42);
      const JointTrajectory demo = task->ExpertDemo(scene);
      ASSERT_EQ(demo.points(), hndp::trainer::kDemoPoints);
      ASSERT_EQ(demo.dof, 7);
      const auto limits =
          hndp::trainer::CheckJointLimits(task->Robot(), scene.start_q.data(), demo);
      EXPECT_TRUE(limits.ok) << SplitName(split) << " " << r << ": " << limits.violations[0];
      EXPECT_LT(limits.final_speed, 1e-3) << "does not end at rest";
      EXPECT_LT(limits.acceleration_ratio, 0.9) << SplitName(split) << " " << r;
      EXPECT_LT(limits.jerk_ratio, 0.9);
      const auto verdict = task->Judge(scene, demo);
      EXPECT_TRUE(verdict.success) << SplitName(split) << " " << r << ": " << Reasons(verdict);
    }
  }
}

TEST_P(TabletopTask, ExpertForAnObjectFiveCentimetresAwayFails) {
  const auto task = hndp::trainer::MakeTask(GetParam());
  int checked = 0;
  for (Split split : {Split::kTrain, Split::kTest}) {
    for (int r = 0; r < task->RegionCount(split); r += 3) {
      const Scene real = task->NominalScene(split, r);
      for (int dir = 0; dir < 4; ++dir) {
        Scene moved = real;
        moved.object.x += 0.05 * std::cos(dir * kPi / 2);
        moved.object.y += 0.05 * std::sin(dir * kPi / 2);
        const auto verdict = task->Judge(real, task->ExpertDemo(moved));
        EXPECT_FALSE(verdict.success) << SplitName(split) << " " << r << " dir " << dir;
        EXPECT_FALSE(verdict.reasons.empty());
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20);
}

TEST_P(TabletopTask, HoldingStillFails) {
  const auto task = hndp::trainer::MakeTask(GetParam());
  const Scene scene = task->NominalScene(Split::kTest, 4);
  JointTrajectory still;
  still.dof = 7;
  for (int k = 0; k < hndp::trainer::kDemoPoints; ++k) {
    still.q.insert(still.q.end(), scene.start_q.begin(), scene.start_q.end());
  }
  const auto verdict = task->Judge(scene, still);
  EXPECT_FALSE(verdict.success);
  ASSERT_FALSE(verdict.reasons.empty());
}

TEST_P(TabletopTask, MalformedTrajectoriesFailWithAReasonInsteadOfThrowing) {
  const auto task = hndp::trainer::MakeTask(GetParam());
  const Scene scene = task->NominalScene(Split::kTrain, 0);
  JointTrajectory demo = task->ExpertDemo(scene);
  JointTrajectory short_one = demo;
  short_one.q.resize(7 * 100);
  auto v = task->Judge(scene, short_one);
  EXPECT_FALSE(v.success);
  EXPECT_EQ(v.reasons.at(0), "trajectory has 100 points of 7 joints, expected 350 of 7");
  demo.q[7 * 200 + 3] = std::nan("");
  v = task->Judge(scene, demo);
  EXPECT_FALSE(v.success);
  EXPECT_NE(v.reasons.at(0).find("not finite"), std::string::npos) << v.reasons.at(0);
  // A jump of 0.3 rad on j1 at one point: rejected like the robot would.
  demo = task->ExpertDemo(scene);
  demo.point(100)[0] += 0.3;
  v = task->Judge(scene, demo);
  EXPECT_FALSE(v.success);
  EXPECT_EQ(v.reasons.at(0).rfind("rejected by the joint-limit check: j1", 0), 0u)
      << v.reasons.at(0);
}

TEST_P(TabletopTask, RegionsMatchThePaperAndTestLocationsAreHeldOut) {
  const auto task = hndp::trainer::MakeTask(GetParam());
  EXPECT_EQ(task->RegionCount(Split::kTrain), GetParam() == "scoop" ? 18 : 16);
  EXPECT_EQ(task->RegionCount(Split::kTest), 10);
  for (int t = 0; t < 10; ++t) {
    const auto test = task->GetRegion(Split::kTest, t).object;
    for (int r = 0; r < task->RegionCount(Split::kTrain); ++r) {
      const auto train = task->GetRegion(Split::kTrain, r).object;
      EXPECT_GT(std::hypot(test.x - train.x, test.y - train.y), 0.05);
    }
  }
  EXPECT_THROW(task->GetRegion(Split::kTest, 10), std::out_of_range);
}

TEST_P(TabletopTask, ScenesAreDeterministicBySeedAndPerturbedWithinBounds) {
  const auto task = hndp::trainer::MakeTask(GetParam());
  const Scene a = task->SampleScene(Split::kTrain, 3, 2, 7);
  const Scene b = task->SampleScene(Split::kTrain, 3, 2, 7);
  const Scene c = task->SampleScene(Split::kTrain, 3, 2, 8);
  EXPECT_EQ(a.object.x, b.object.x);
  EXPECT_EQ(a.perturbation.camera_shift[1], b.perturbation.camera_shift[1]);
  EXPECT_NE(a.object.x, c.object.x);
  const auto nominal = task->GetRegion(Split::kTrain, 3).object;
  EXPECT_LE(std::abs(a.object.x - nominal.x), 0.01);
  for (double s : a.perturbation.camera_shift) EXPECT_LE(std::abs(s), 0.01);
  for (double r : a.perturbation.camera_rotate) EXPECT_LE(std::abs(r), 3.14159265 / 180);
}

INSTANTIATE_TEST_SUITE_P(Tasks, TabletopTask, ::testing::Values("scoop", "pour"),
                         [](const auto& info) { return info.param; });

// Every scene (and so every kept Table I cell) is drawn from these seeds: a
// change to the hash would silently make another experiment. Reference values
// from an independent implementation of the hash as first written.
TEST(SceneSeed, StaysWhatTheKeptCellsWereDrawnFrom) {
  using hndp::trainer::MixSeed;
  EXPECT_EQ(MixSeed("scoop", Split::kTrain, 0, 0, 1), 0x95dc0bf30d40e723ull);
  EXPECT_EQ(MixSeed("pour", Split::kTest, 7, 3, 1), 0x9a72159f023ec1fcull);
  EXPECT_EQ(MixSeed("write", Split::kTrain, -1, 2, 0xdeadbeef), 0x0934265e4c57facbull);
}

}  // namespace
