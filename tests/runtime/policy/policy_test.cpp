// Policy behaviour: zero allocations, argument errors, physical units of the
// returned trajectory, the safety gate.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.h"
#include "hndp/kinematics.h"
#include "hndp/policy.h"
#include "model_test_util.h"

namespace hndp {
namespace {

using test::MakePolicy;

TEST(Policy, ThousandsOfInfersAllocateNothing) {
  auto policy = MakePolicy(test::SmallSpec());
  ASSERT_TRUE(policy);
  // Several native sizes (resize paths), strided rows, moving joints.
  std::vector<std::vector<uint8_t>> images;
  const int sizes[][2] = {{16, 16}, {64, 48}, {7, 5}, {255, 3}};
  for (int i = 0; i < 4; ++i) images.push_back(test::TestImage(sizes[i][0], sizes[i][1], 3, i));
  double q[7];
  TrajectoryView traj;
  int ok = 0;
  test::AllocationScope scope;
  for (int n = 0; n < 5000; ++n) {
    const int i = n % 4;
    for (int d = 0; d < 7; ++d) q[d] = kPandaHome[d] + 1e-4 * (n % 97);
    const Status s =
        policy->Infer(ImageView{images[size_t(i)].data(), sizes[i][0], sizes[i][1], 3, 0},
                      JointState{q, nullptr, 7}, &traj);
    ok += s.ok();
  }
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_EQ(ok, 5000);
}

TEST(Policy, FullSizeInfersAllocateNothing) {
  auto policy = MakePolicy(test::FullSpec(Task::kScoop, 2));
  ASSERT_TRUE(policy);
  const auto img = test::TestImage(640, 480, 3, 1);
  TrajectoryView traj;
  Status s;
  test::AllocationScope scope;
  for (int n = 0; n < 3; ++n)
    s = policy->Infer(ImageView{img.data(), 640, 480, 3, 0}, JointState{kPandaHome, nullptr, 7},
                      &traj);
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(traj.points, 350);
  EXPECT_EQ(traj.dof, 7);
  EXPECT_DOUBLE_EQ(traj.period, 0.02);
}

TEST(Policy, FailuresAllocateNothingEither) {
  ModelSpec spec = test::SmallSpec();
  spec.head.goal_scale.assign(7, 500.f);  // goals far beyond the limits
  auto policy = MakePolicy(spec);
  ASSERT_TRUE(policy);
  const auto img = test::TestImage(16, 16, 3, 1);
  TrajectoryView traj;
  test::AllocationScope scope;
  Status s =
      policy->Infer(ImageView{img.data(), 16, 16, 3, 0}, JointState{kPandaHome, nullptr, 7}, &traj);
  Status t =
      policy->Infer(ImageView{img.data(), 16, 16, 1, 0}, JointState{kPandaHome, nullptr, 7}, &traj);
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_EQ(s.code(), StatusCode::kUnsafeTrajectory);
  EXPECT_EQ(t.code(), StatusCode::kImageChannelMismatch);
}

TEST(Policy, ArgumentErrorsAreNamed) {
  auto policy = MakePolicy(test::SmallSpec());
  ASSERT_TRUE(policy);
  const auto img = test::TestImage(300, 20, 3, 1);
  const JointState js{kPandaHome, nullptr, 7};
  TrajectoryView traj;
  Status s = policy->Infer(ImageView{img.data(), 300, 20, 3, 0}, js, &traj);
  EXPECT_EQ(s.code(), StatusCode::kImageTooLarge);
  EXPECT_NE(std::string(s.message()).find("at most 256x256"), std::string::npos) << s.message();
  s = policy->Infer(ImageView{img.data(), 16, 16, 1, 0}, js, &traj);
  EXPECT_EQ(s.code(), StatusCode::kImageChannelMismatch);
  s = policy->Infer(ImageView{nullptr, 16, 16, 3, 0}, js, &traj);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  s = policy->Infer(ImageView{img.data(), 16, 16, 3, 10}, js, &traj);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  s = policy->Infer(ImageView{img.data(), 16, 16, 3, 0}, JointState{kPandaHome, nullptr, 6}, &traj);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message()).find("has 6 joints"), std::string::npos) << s.message();
  double q[7] = {0, 0, NAN, -1, 0, 1, 0};
  s = policy->Infer(ImageView{img.data(), 16, 16, 3, 0}, JointState{q, nullptr, 7}, &traj);
  EXPECT_EQ(s.code(), StatusCode::kNonFiniteInput);
  EXPECT_NE(std::string(s.message()).find("j3"), std::string::npos) << s.message();

  std::unique_ptr<Policy> none;
  EXPECT_EQ(Policy::Create(std::make_shared<Model>(), &none).code(), StatusCode::kNotLoaded);
}

TEST(Policy, VelocityAndAccelerationAreInPhysicalUnits) {
  ModelSpec spec = test::SmallSpec(3);
  spec.head.goal_scale.assign(7, 1.f);
  auto policy = MakePolicy(spec);
  ASSERT_TRUE(policy);
  const auto img = test::TestImage(16, 16, 3, 4);
  TrajectoryView t;
  const Status s =
      policy->Infer(ImageView{img.data(), 16, 16, 3, 0}, JointState{kPandaHome, nullptr, 7}, &t);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_NE(t.velocity, nullptr);
  ASSERT_NE(t.acceleration, nullptr);
  // Explicit Euler with l = 1: y[j+1] = y[j] + v[j] * period exactly (in
  // physical time), and v[j+1] - v[j] = a[j] * period up to the forcing's
  // change of phase within the step.
  double moved = 0;
  for (int j = 0; j + 1 < t.points; ++j)
    for (int d = 0; d < t.dof; ++d) {
      const double fd = (t.q(j + 1, d) - t.q(j, d)) / t.period;
      EXPECT_NEAR(t.velocity[j * t.dof + d], fd, 1e-4 + 1e-3 * std::fabs(fd)) << j << " " << d;
      moved = std::max(moved, std::fabs(double(t.q(j, d)) - kPandaHome[d]));
    }
  EXPECT_GT(moved, 1e-3);  // the test would be vacuous on a trajectory that stands still
  for (int d = 0; d < t.dof; ++d) {
    const double fd = (t.velocity[t.dof + d] - t.velocity[d]) / t.period;
    EXPECT_NEAR(t.acceleration[d], fd, 0.05 * std::fabs(fd) + 1e-3) << d;
  }
}

TEST(Policy, MeasuredVelocityStartsTheRollout) {
  PolicyOptions o;
  o.safety.require_start_at_rest = false;
  auto policy = MakePolicy(test::SmallSpec(5), o);
  ASSERT_TRUE(policy);
  const auto img = test::TestImage(16, 16, 3, 5);
  const double dq[7] = {0.1, -0.05, 0, 0.02, 0, 0, -0.1};
  TrajectoryView t;
  Status s = policy->Infer(ImageView{img.data(), 16, 16, 3, 0}, JointState{kPandaHome, dq, 7}, &t);
  ASSERT_TRUE(s.ok()) << s.message();
  // First Euler step: y_1 = y_0 + dq * period.
  for (int d = 0; d < 7; ++d) EXPECT_NEAR(t.q(0, d), kPandaHome[d] + dq[d] * 0.02, 1e-6) << d;
  // With the default options the robot must be at rest.
  auto strict = MakePolicy(test::SmallSpec(5));
  s = strict->Infer(ImageView{img.data(), 16, 16, 3, 0}, JointState{kPandaHome, dq, 7}, &t);
  EXPECT_EQ(s.code(), StatusCode::kUnsafeTrajectory);
  EXPECT_EQ(strict->safety_report().violations[0].kind, ViolationKind::kStartNotAtRest);
}

TEST(Policy, UnsafeTrajectoryIsRefusedButStillReturnedForInspection) {
  ModelSpec spec = test::SmallSpec();
  spec.head.goal_scale.assign(7, 500.f);
  auto policy = MakePolicy(spec);
  ASSERT_TRUE(policy);
  const auto img = test::TestImage(16, 16, 3, 1);
  TrajectoryView t;
  Status s =
      policy->Infer(ImageView{img.data(), 16, 16, 3, 0}, JointState{kPandaHome, nullptr, 7}, &t);
  ASSERT_EQ(s.code(), StatusCode::kUnsafeTrajectory);
  EXPECT_NE(std::string(s.message()).find("violation"), std::string::npos) << s.message();
  EXPECT_FALSE(policy->safety_report().safe);
  EXPECT_GT(policy->safety_report().violation_count, 0);
  EXPECT_EQ(t.points, 100);
  ASSERT_NE(t.position, nullptr);
  // Without the gate the same call succeeds (for offline analysis tools).
  PolicyOptions o;
  o.check_safety = false;
  auto open = MakePolicy(spec, o);
  EXPECT_TRUE(
      open->Infer(ImageView{img.data(), 16, 16, 3, 0}, JointState{kPandaHome, nullptr, 7}, &t)
          .ok());
}

TEST(Policy, RandomInitModelsAreSafeAtHomeForManyImages) {
  for (Task task : {Task::kScoop, Task::kWrite}) {
    auto policy = MakePolicy(test::FullSpec(task, 42));
    ASSERT_TRUE(policy);
    const int c = task == Task::kWrite ? 1 : 3;
    for (uint32_t k = 0; k < 3; ++k) {
      const auto img = test::TestImage(160 + 40 * int(k), 120, c, k);
      TrajectoryView t;
      Status s = policy->Infer(ImageView{img.data(), 160 + 40 * int(k), 120, c, 0},
                               JointState{kPandaHome, nullptr, 7}, &t);
      EXPECT_TRUE(s.ok()) << TaskName(task) << " image " << k << ": " << s.message();
    }
  }
}

TEST(Policy, TwoPoliciesShareOneModelAcrossThreads) {
  auto model = test::MustLoad(test::SmallSpec(8));
  ASSERT_TRUE(model);
  std::unique_ptr<Policy> a, b;
  ASSERT_TRUE(Policy::Create(model, &a).ok());
  ASSERT_TRUE(Policy::Create(model, &b).ok());
  const auto img = test::TestImage(32, 32, 3, 8);
  std::vector<float> ya, yb;
  auto run = [&](Policy* p, std::vector<float>* out) {
    TrajectoryView t;
    for (int n = 0; n < 200; ++n)
      if (!p->Infer(ImageView{img.data(), 32, 32, 3, 0}, JointState{kPandaHome, nullptr, 7}, &t)
               .ok())
        return;
    out->assign(t.position, t.position + t.points * t.dof);
  };
  std::thread ta(run, a.get(), &ya), tb(run, b.get(), &yb);
  ta.join();
  tb.join();
  ASSERT_EQ(ya.size(), 700u);
  EXPECT_EQ(ya, yb);
}

}  // namespace
}  // namespace hndp
