// The judges' rate-limit check and its diagnostic off switch
// (Task::SetRateLimitCheck, `hndp eval --ignore-rate-limits`), on every
// built-in task: an expert made shaky fails on its acceleration; with the
// check off the same motion is judged on what it does, while a NaN or a
// position outside its range still fails.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hndp/trainer/task.h"

namespace {

using hndp::trainer::JointTrajectory;
using hndp::trainer::Scene;
using hndp::trainer::Split;
using hndp::trainer::Verdict;

double Metric(const Verdict& v, const std::string& name) {
  for (const auto& [k, x] : v.metrics)
    if (k == name) return x;
  return NAN;
}

std::string First(const Verdict& v) { return v.reasons.empty() ? "" : v.reasons.front(); }

class RateLimitCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(RateLimitCheck, OffJudgesTheMotionButNeverABadPath) {
  const auto task = hndp::trainer::MakeTask(GetParam());
  const Scene scene = task->SampleScene(Split::kTest, 2, 0, 5);
  const JointTrajectory expert = task->ExpertDemo(scene);
  const Verdict smooth = task->Judge(scene, expert);
  ASSERT_TRUE(smooth.success) << First(smooth);
  EXPECT_EQ(Metric(smooth, "rate_limits_ok"), 1);
  // j2 +-1 mrad every 20 ms: 10 rad/s^2 against its 7.5, the tool moves < 1 mm.
  JointTrajectory shaky = expert;
  for (int k = 0; k < shaky.points(); ++k) shaky.point(k)[1] += k % 2 ? 1e-3 : -1e-3;
  Verdict v = task->Judge(scene, shaky);
  EXPECT_FALSE(v.success);
  EXPECT_EQ(First(v).rfind("rejected by the joint-limit check: j2 acceleration", 0), 0u)
      << First(v);
  EXPECT_EQ(Metric(v, "rate_limits_ok"), 0);

  ASSERT_TRUE(task->RateLimitCheck());
  task->SetRateLimitCheck(false);
  v = task->Judge(scene, shaky);
  EXPECT_TRUE(v.success) << First(v);
  EXPECT_EQ(Metric(v, "rate_limits_ok"), 0);  // still reported
  JointTrajectory bad = shaky;
  bad.point(100)[3] = std::nan("");
  v = task->Judge(scene, bad);
  EXPECT_FALSE(v.success);
  EXPECT_NE(First(v).find("not finite"), std::string::npos) << First(v);
  bad = shaky;
  bad.point(100)[0] = 3.2;  // j1's range ends at 2.8973 rad
  v = task->Judge(scene, bad);
  EXPECT_FALSE(v.success);
  EXPECT_EQ(First(v).rfind("rejected by the joint-limit check: ", 0), 0u) << First(v);
}

INSTANTIATE_TEST_SUITE_P(EveryTask, RateLimitCheck, ::testing::Values("scoop", "pour", "write"));

}  // namespace
