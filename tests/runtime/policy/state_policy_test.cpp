// Policy::InferState behaviour: zero allocations, the input-kind gate, named
// argument errors, where the plan starts, the plan-chunk safety check.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "alloc_counter.h"
#include "hndp/kinematics.h"
#include "hndp/policy.h"
#include "model_test_util.h"
#include "state_model_test_util.h"

namespace hndp {
namespace {

// 30 observation values: q at 3..9, dq at 12..18, the rest object/goal state.
constexpr int kSize = 30, kPos = 3, kVel = 12;

ModelSpec PaperStateSpec(uint64_t seed = 3) {
  ModelSpec spec = StateModelSpec(PandaRobotSpec(), kSize, kPos, kVel);
  FillRandomWeights(&spec, seed);
  return spec;
}

// A network whose plan only moves `joint`, to a goal `goal` rad away (the head's
// bias; 6 outputs per joint: goal then 5 weights), without forcing.
ModelSpec GoalOnlySpec(int joint, float goal, double a_z = 25) {
  ModelSpec spec = PaperStateSpec();
  spec.head.a_z = a_z;
  spec.head.goal_scale.assign(7, 0.f);
  spec.head.goal_scale[size_t(joint)] = 1.f;
  LayerSpec& head = spec.layers.back();
  std::fill(head.weights.begin(), head.weights.end(), 0.f);
  std::fill(head.bias.begin(), head.bias.end(), 0.f);
  head.bias[size_t(joint) * 6] = goal;
  return spec;
}

using test::MakePolicy;

// An observation with the Panda at home (+ offset), moving at `dq`.
std::vector<double> Observation(double offset = 0, const double* dq = nullptr) {
  std::vector<double> s(kSize, 0.0);
  for (int i = 0; i < kSize; ++i) s[size_t(i)] = 0.1 * std::sin(i + offset);
  for (int d = 0; d < 7; ++d) {
    s[size_t(kPos + d)] = kPandaHome[d] + offset;
    s[size_t(kVel + d)] = dq ? dq[d] : 0.0;
  }
  return s;
}

// The per-step action head (schema v3, one action per plan), its outputs
// small enough for the plan-chunk check.
ModelSpec ActionStateSpec() {
  ModelSpec spec = PaperStateSpec();
  test::UseActionHead(&spec, 1, 0.05);
  FillRandomWeights(&spec, 4);
  for (float& w : spec.layers.back().weights) w *= 0.1f;
  for (float& b : spec.layers.back().bias) b *= 0.1f;
  return spec;
}

void ExpectThousandsOfInfersAllocateNothing(const ModelSpec& spec) {
  auto policy = MakePolicy(spec);
  ASSERT_TRUE(policy);
  std::vector<double> s = Observation();
  std::vector<double> nan = s;
  nan[20] = NAN;
  TrajectoryView plan;
  int ok = 0, refused = 0;
  test::AllocationScope scope;
  for (int n = 0; n < 5000; ++n) {
    for (int d = 0; d < 7; ++d) {
      s[size_t(kPos + d)] = kPandaHome[d] + 1e-3 * (n % 97);
      s[size_t(kVel + d)] = 0.01 * ((n + d) % 11 - 5);
    }
    ok += policy->InferState(StateView{s.data(), kSize}, &plan).ok();
    if (n % 100 == 0) {  // failures take the same path: no allocation either
      refused += !policy->InferState(StateView{nan.data(), kSize}, &plan).ok();
      refused += !policy->InferState(StateView{s.data(), kSize - 1}, &plan).ok();
    }
  }
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_EQ(ok, 5000);
  EXPECT_EQ(refused, 100);
  EXPECT_EQ(plan.points, spec.head.points);
  EXPECT_EQ(plan.dof, 7);
  EXPECT_DOUBLE_EQ(plan.period, 0.05);
}

TEST(StatePolicy, ThousandsOfInfersAllocateNothing) {
  ExpectThousandsOfInfersAllocateNothing(PaperStateSpec());
}

TEST(StatePolicy, ThousandsOfActionHeadInfersAllocateNothing) {
  ExpectThousandsOfInfersAllocateNothing(ActionStateSpec());
}

TEST(StatePolicy, EachInputKindRefusesTheOtherInfer) {
  auto state_policy = MakePolicy(PaperStateSpec());
  auto image_policy = MakePolicy(test::SmallSpec());
  ASSERT_TRUE(state_policy && image_policy);
  const auto img = test::TestImage(16, 16, 3, 1);
  TrajectoryView t;
  Status s = state_policy->Infer(ImageView{img.data(), 16, 16, 3, 0},
                                 JointState{kPandaHome, nullptr, 7}, &t);
  EXPECT_EQ(s.code(), StatusCode::kInputKindMismatch);
  EXPECT_STREQ(s.message(),
               "infer: model 'state-ndp' takes a state vector of 30 values, not an image (use "
               "InferState)");
  const std::vector<double> obs = Observation();
  s = image_policy->InferState(StateView{obs.data(), kSize}, &t);
  EXPECT_EQ(s.code(), StatusCode::kInputKindMismatch);
  EXPECT_STREQ(s.message(),
               "infer_state: model 'small' takes a 16x16x3 image, not a state vector (use Infer)");
  EXPECT_EQ(t.position, nullptr);
  EXPECT_STREQ(StatusCodeName(StatusCode::kInputKindMismatch), "input_kind_mismatch");
  EXPECT_EQ(static_cast<int>(StatusCode::kInputKindMismatch), 47);
}

TEST(StatePolicy, ArgumentErrorsAreNamed) {
  auto policy = MakePolicy(PaperStateSpec());
  ASSERT_TRUE(policy);
  std::vector<double> s = Observation();
  TrajectoryView t;
  Status st = policy->InferState(StateView{s.data(), kSize}, nullptr);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_STREQ(st.message(), "infer_state: plan is null");
  st = policy->InferState(StateView{s.data(), 29}, &t);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_STREQ(st.message(), "infer_state: the state has 29 values, the model takes 30");
  st = policy->InferState(StateView{nullptr, kSize}, &t);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_STREQ(st.message(), "infer_state: the state has 0 values, the model takes 30");
  s[17] = -INFINITY;
  st = policy->InferState(StateView{s.data(), kSize}, &t);
  EXPECT_EQ(st.code(), StatusCode::kNonFiniteInput);
  EXPECT_STREQ(st.message(), "infer_state: state value 17 is Inf");
  s[17] = NAN;
  st = policy->InferState(StateView{s.data(), kSize}, &t);
  EXPECT_STREQ(st.message(), "infer_state: state value 17 is NaN");
}

TEST(StatePolicy, PlanStartsAtTheJointStateInsideTheObservation) {
  // Head weights zero: goal = y0 and no forcing, so the DMP only carries the
  // measured velocity on and brakes it: the first point lies between y0 and
  // where dq alone would take it in one period.
  ModelSpec spec = PaperStateSpec();
  std::fill(spec.layers.back().weights.begin(), spec.layers.back().weights.end(), 0.f);
  PolicyOptions o;
  auto policy = MakePolicy(spec, o);
  ASSERT_TRUE(policy);
  const double dq[7] = {0.3, -0.2, 0.1, 0, 0.05, -0.4, 0.25};
  const std::vector<double> s = Observation(0.1, dq);
  TrajectoryView t;
  const Status st = policy->InferState(StateView{s.data(), kSize}, &t);
  ASSERT_TRUE(st.ok()) << st.message();
  for (int d = 0; d < 7; ++d) {
    EXPECT_NEAR(policy->dmp_goal()[d], s[size_t(kPos + d)], 1e-6) << d;
    // Moving on at the measured velocity, then braking: never faster than dq.
    if (dq[d] != 0) {
      EXPECT_GT((t.q(0, d) - s[size_t(kPos + d)]) / dq[d], 0.0) << d;
      EXPECT_LT((t.q(0, d) - s[size_t(kPos + d)]) / dq[d], 0.05) << d;
    }
    for (int j = 0; j < t.points; ++j)
      EXPECT_LE(std::fabs(t.velocity[j * 7 + d]), std::fabs(dq[d]) + 1e-6) << j << " " << d;
  }
}

TEST(StatePolicy, AChunkMayStartMovingWhereAWholeMotionMayNot) {
  const double dq[7] = {0.5, -0.3, 0.2, 0.4, -0.5, 0.3, 0.6};
  const std::vector<double> s = Observation(0, dq);
  auto policy = MakePolicy(PaperStateSpec());
  ASSERT_TRUE(policy);
  TrajectoryView t;
  Status st = policy->InferState(StateView{s.data(), kSize}, &t);
  ASSERT_TRUE(st.ok()) << st.message();
  // The same plan judged as a whole motion (libfranka's rule): refused.
  SafetyReport whole;
  EXPECT_FALSE(CheckTrajectory(policy->model().robot(), t, s.data() + kPos, s.data() + kVel,
                               SafetyOptions{}, &whole));
  EXPECT_EQ(whole.violations[0].kind, ViolationKind::kStartNotAtRest);
  // Asking for the whole-motion checks on chunks refuses the same call.
  PolicyOptions strict;
  strict.plan_safety = SafetyOptions{};
  auto strict_policy = MakePolicy(PaperStateSpec(), strict);
  st = strict_policy->InferState(StateView{s.data(), kSize}, &t);
  EXPECT_EQ(st.code(), StatusCode::kUnsafeTrajectory);
  EXPECT_EQ(strict_policy->safety_report().violations[0].kind, ViolationKind::kStartNotAtRest);
}

TEST(StatePolicy, AChunkMayEndMovingWhereAWholeMotionMayNot) {
  // a_z = 5 (the throwing task's), a 0.5 rad goal: after 0.25 s joint 0 still
  // moves at ~1 rad/s, which no stop within one 50 ms period can absorb
  // (a_max 15 rad/s^2), and the next chunk continues it anyway.
  auto policy = MakePolicy(GoalOnlySpec(0, 0.5f, 5));
  ASSERT_TRUE(policy);
  const std::vector<double> s = Observation();
  TrajectoryView t;
  const Status st = policy->InferState(StateView{s.data(), kSize}, &t);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_GT(t.velocity[(t.points - 1) * 7], 0.8);
  SafetyReport whole;
  EXPECT_FALSE(CheckTrajectory(policy->model().robot(), t, s.data() + kPos, s.data() + kVel,
                               SafetyOptions{}, &whole));
  // Refused only by the rules a chunk is exempt from: accelerations at 20 Hz
  // (from rest into the plan, and the stop after it), never a position or a velocity.
  bool end_not_at_rest = false;
  for (int i = 0; i < whole.reported; ++i) {
    const Violation& v = whole.violations[i];
    EXPECT_EQ(v.joint, 0);
    EXPECT_GE(v.derivative, 2) << ViolationKindName(v.kind) << " at point " << v.point;
    end_not_at_rest |= v.kind == ViolationKind::kEndNotAtRest && v.point >= t.points;
  }
  EXPECT_TRUE(end_not_at_rest);
}

TEST(StatePolicy, ChunksAreCheckedForPositionAndVelocityLimits) {
  // A joint 1 mrad below q_max with a goal 0.1 rad further: the plan leaves the range.
  ModelSpec spec = GoalOnlySpec(3, 0.1f);
  auto policy = MakePolicy(spec);
  ASSERT_TRUE(policy);
  std::vector<double> s = Observation();
  const JointLimits& lim = policy->model().robot().limits[3];
  s[size_t(kPos + 3)] = lim.q_max - 1e-3;
  TrajectoryView t;
  Status st = policy->InferState(StateView{s.data(), kSize}, &t);
  ASSERT_EQ(st.code(), StatusCode::kUnsafeTrajectory);
  const Violation& v = policy->safety_report().violations[0];
  EXPECT_EQ(v.kind, ViolationKind::kPositionAboveMax);
  EXPECT_EQ(v.joint, 3);
  EXPECT_NE(std::string(st.message()).find("unsafe plan: "), std::string::npos) << st.message();
  EXPECT_NE(std::string(st.message()).find("joint 3 (j4)"), std::string::npos) << st.message();
  EXPECT_GT(t.q(t.points - 1, 3), lim.q_max);  // filled for inspection

  // Far from the limits, a 1 rad goal in 0.25 s is over the velocity limit.
  s[size_t(kPos + 3)] = 0.5 * (lim.q_min + lim.q_max);
  spec = GoalOnlySpec(3, -1.f);
  policy = MakePolicy(spec);
  st = policy->InferState(StateView{s.data(), kSize}, &t);
  ASSERT_EQ(st.code(), StatusCode::kUnsafeTrajectory);
  const SafetyReport& r = policy->safety_report();
  for (int i = 0; i < r.reported; ++i) {
    EXPECT_EQ(r.violations[i].joint, 3);
    EXPECT_TRUE(r.violations[i].kind == ViolationKind::kVelocity ||
                r.violations[i].kind == ViolationKind::kStartJump)
        << ViolationKindName(r.violations[i].kind);
    EXPECT_EQ(r.violations[i].derivative, 1);  // velocity: a/j are not checked on chunks
  }
  // The gate can be turned off (offline analysis), the numbers are the same.
  PolicyOptions open;
  open.check_safety = false;
  auto unchecked = MakePolicy(spec, open);
  TrajectoryView u;
  EXPECT_TRUE(unchecked->InferState(StateView{s.data(), kSize}, &u).ok());
  for (int i = 0; i < u.points * u.dof; ++i) EXPECT_EQ(u.position[i], t.position[i]) << i;
}

TEST(StatePolicy, ARandomInitModelGivesSafeChunksAllOverTheWorkspace) {
  // The bring-up model (FillRandomWeights) is safe to run: plans from states
  // across the joint ranges at moderate speed pass the chunk check.
  auto policy = MakePolicy(PaperStateSpec(11));
  ASSERT_TRUE(policy);
  trainer::Rng rng(4);
  const RobotModel& r = policy->model().robot();
  TrajectoryView t;
  for (int n = 0; n < 200; ++n) {
    std::vector<double> s(kSize);
    for (double& x : s) x = rng.Uniform(-3, 3);
    for (int d = 0; d < 7; ++d) {
      s[size_t(kPos + d)] = rng.Uniform(0.9 * r.limits[d].q_min + 0.1 * r.limits[d].q_max,
                                        0.1 * r.limits[d].q_min + 0.9 * r.limits[d].q_max);
      s[size_t(kVel + d)] = rng.Uniform(-0.5, 0.5) * r.limits[d].v_max;
    }
    const Status st = policy->InferState(StateView{s.data(), kSize}, &t);
    ASSERT_TRUE(st.ok()) << n << ": " << st.message();
  }
}

}  // namespace
}  // namespace hndp
