// The writing task end to end: expert demos through the judge, and the ways
// a trajectory must fail.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "hndp/kinematics.h"
#include "hndp/trainer/task.h"
#include "hndp/trainer/trajectory_check.h"
#include "hndp/trainer/writing/digit_strokes.h"
#include "hndp/trainer/writing/handwriting.h"
#include "hndp/trainer/writing/pen_writing.h"

namespace hndp::trainer {
namespace {

using writing::WritingBoard;

std::string Reasons(const Verdict& v) {
  std::string s;
  for (const auto& r : v.reasons) s += r + "; ";
  return s;
}

double Metric(const Verdict& v, const std::string& name) {
  for (const auto& [k, x] : v.metrics)
    if (k == name) return x;
  return NAN;
}

class WriteTaskTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    task_ = MakeTask("write").release();
    for (int d = 0; d < 10; ++d)
      demos_[d] = task_->ExpertDemo(task_->NominalScene(Split::kTrain, d));
  }
  static void TearDownTestSuite() { delete task_; }
  static Task* task_;
  static JointTrajectory demos_[10];
};
Task* WriteTaskTest::task_ = nullptr;
JointTrajectory WriteTaskTest::demos_[10];

TEST_F(WriteTaskTest, ExpertWritesEveryDigitWithinPandaLimits) {
  for (int d = 0; d < 10; ++d) {
    const Scene s = task_->NominalScene(Split::kTrain, d);
    const JointTrajectory& demo = demos_[d];
    ASSERT_EQ(demo.points(), kDemoPoints);
    ASSERT_EQ(demo.dof, 7);
    const LimitCheck c = CheckJointLimits(task_->Robot(), s.start_q.data(), demo);
    EXPECT_TRUE(c.ok) << d << ": " << (c.violations.empty() ? "" : c.violations.front());
    EXPECT_LT(c.velocity_ratio, 0.8) << d;
    EXPECT_LT(c.acceleration_ratio, 0.8) << d;
    EXPECT_LT(c.jerk_ratio, 0.8) << d;
    EXPECT_LT(c.final_speed, 1e-3) << d;  // ends at rest
    // Starts at rest: the first step is tiny.
    double first = 0;
    for (int j = 0; j < 7; ++j) first = std::max(first, std::abs(demo.point(0)[j] - s.start_q[j]));
    EXPECT_LT(first, 1e-3) << d;
  }
}

TEST_F(WriteTaskTest, ExpertSucceedsForEveryDigitOnBothSplits) {
  for (Split split : {Split::kTrain, Split::kTest})
    for (int d = 0; d < 10; ++d) {
      const Scene s = task_->SampleScene(split, d, 2, 17);
      const JointTrajectory demo = split == Split::kTrain ? demos_[d] : task_->ExpertDemo(s);
      const Verdict v = task_->Judge(s, demo);
      EXPECT_TRUE(v.success) << SplitName(split) << " digit " << d << ": " << Reasons(v);
      EXPECT_EQ(Metric(v, "recognised_digit"), d);
      EXPECT_GT(Metric(v, "recognition_score"), 0.7) << d;
      // The pen lands and draws a digit of the expert's size (18 cm box).
      EXPECT_GT(Metric(v, "drawn_height_m"), 0.14) << d;
      EXPECT_LT(Metric(v, "drawn_height_m"), 0.19) << d;
      EXPECT_LT(Metric(v, "closest_to_board_m"), 0.0) << d;
      EXPECT_GT(Metric(v, "closest_to_board_m"), -writing::kMaxPressDepth) << d;
    }
}

TEST_F(WriteTaskTest, PenStrokesMatchTheTemplate) {
  // 4 and 5 are written with two strokes, so the judge sees two pen-down runs.
  for (int d = 0; d < 10; ++d) {
    const Verdict v = task_->Judge(task_->NominalScene(Split::kTrain, d), demos_[d]);
    EXPECT_EQ(Metric(v, "pen_strokes"), writing::DigitTemplate(d).size()) << d;
    // Ink length = template length at 18 cm per unit (within sampling error).
    EXPECT_NEAR(Metric(v, "ink_length_m"), writing::PenDownLength(writing::DigitTemplate(d)) * 0.18,
                0.01)
        << d;
  }
}

TEST_F(WriteTaskTest, JudgeReadsOtherHandwritingNotOnlyTheTemplates) {
  // The expert tracing generator strokes (someone else's 0..9) still writes
  // the right digit: the judge has not memorised the templates.
  for (int d = 0; d < 10; ++d)
    for (std::uint64_t seed : {1000u, 1001u}) {
      const Scene s = task_->NominalScene(Split::kTrain, d);
      const JointTrajectory demo =
          writing::WritingDemo(task_->Robot(), WritingBoard::FromPose(s.object),
                               writing::HandwrittenStrokes(d, seed), s.start_q.data());
      const Verdict v = task_->Judge(s, demo);
      EXPECT_TRUE(v.success) << d << " seed " << seed << ": " << Reasons(v);
    }
}

TEST_F(WriteTaskTest, AScribbleOnTheBoardFails) {
  // A pen-down zig-zag across the board (a policy that lost the digit).
  writing::DigitStrokes zigzag(1);
  for (int k = 0; k <= 200; ++k)
    zigzag[0].points.emplace_back(0.2 + 0.6 * k / 200.0,
                                  (k / 25) % 2 ? 0.3 + 0.004 * (k % 25) : 0.7 - 0.004 * (k % 25));
  const Scene s = task_->NominalScene(Split::kTrain, 5);
  const JointTrajectory demo = writing::WritingDemo(
      task_->Robot(), WritingBoard::FromPose(s.object), zigzag, s.start_q.data());
  bool any_success = false;
  for (int d = 0; d < 10; ++d)
    any_success |= task_->Judge(task_->NominalScene(Split::kTrain, d), demo).success;
  EXPECT_FALSE(any_success);
}

TEST_F(WriteTaskTest, HoldingStillFails) {
  const Scene s = task_->NominalScene(Split::kTrain, 1);
  JointTrajectory still;
  still.dof = 7;
  for (int k = 0; k < kDemoPoints; ++k)
    still.q.insert(still.q.end(), s.start_q.begin(), s.start_q.end());
  const Verdict v = task_->Judge(s, still);
  EXPECT_FALSE(v.success);
  ASSERT_EQ(v.reasons.size(), 1u);
  EXPECT_NE(v.reasons[0].find("pen never touches the board"), std::string::npos) << v.reasons[0];
}

TEST_F(WriteTaskTest, AnotherDigitFails) {
  for (int d = 0; d < 10; ++d)
    for (int want : {(d + 1) % 10, (d + 5) % 10}) {
      const Verdict v = task_->Judge(task_->NominalScene(Split::kTest, want), demos_[d]);
      EXPECT_FALSE(v.success) << "wrote " << d << " for " << want;
      ASSERT_FALSE(v.reasons.empty());
      EXPECT_NE(v.reasons[0].find("reads as " + std::to_string(d)), std::string::npos)
          << v.reasons[0];
    }
  // The case from the issue: the expert's 3 is not an 8.
  const Verdict v = task_->Judge(task_->NominalScene(Split::kTrain, 8), demos_[3]);
  EXPECT_FALSE(v.success);
  EXPECT_EQ(Metric(v, "recognised_digit"), 3);
}

// The expert planned for a board that is not where the real one is.
JointTrajectory DemoForBoard(const Task& task, int digit, const Eigen::Vector3d& shift) {
  Scene s = task.NominalScene(Split::kTrain, digit);
  s.object.x += shift.x();
  s.object.y += shift.y();
  s.object.z += shift.z();
  return task.ExpertDemo(s);
}

TEST_F(WriteTaskTest, ExpertFiveCentimetresOffTheBoardNeverTouchesIt) {
  // Board normal is -x: 5 cm toward the robot is writing in the air.
  const Scene s = task_->NominalScene(Split::kTrain, 2);
  const Verdict v = task_->Judge(s, DemoForBoard(*task_, 2, {-0.05, 0, 0}));
  EXPECT_FALSE(v.success);
  ASSERT_EQ(v.reasons.size(), 1u) << Reasons(v);
  EXPECT_NE(v.reasons[0].find("pen never touches the board (closest 4.6 cm"), std::string::npos)
      << v.reasons[0];
}

TEST_F(WriteTaskTest, ExpertFiveCentimetresIntoTheBoardHitsIt) {
  const Scene s = task_->NominalScene(Split::kTrain, 2);
  const Verdict v = task_->Judge(s, DemoForBoard(*task_, 2, {0.05, 0, 0}));
  EXPECT_FALSE(v.success);
  ASSERT_FALSE(v.reasons.empty());
  EXPECT_NE(v.reasons[0].find("pen pushes 5.4 cm into the board"), std::string::npos)
      << v.reasons[0];
}

TEST_F(WriteTaskTest, ShiftAlongTheBoardIsFineUntilThePenRunsOffIt) {
  // A digit 5 cm to the side is still the right digit on the board ...
  const Scene s = task_->NominalScene(Split::kTrain, 7);
  const Verdict moved = task_->Judge(s, DemoForBoard(*task_, 7, {0, 0.05, 0}));
  EXPECT_TRUE(moved.success) << Reasons(moved);
  // ... but 25 cm down the lower 7 cm of the digit would be below the 45 cm
  // board: the pen runs into the bottom of the board frame.
  const Verdict off = task_->Judge(s, DemoForBoard(*task_, 7, {0, 0, -0.25}));
  EXPECT_FALSE(off.success);
  ASSERT_FALSE(off.reasons.empty());
  EXPECT_NE(off.reasons[0].find("pen runs into the board frame"), std::string::npos)
      << off.reasons[0];
}

TEST_F(WriteTaskTest, MalformedTrajectoriesFailWithAReason) {
  const Scene s = task_->NominalScene(Split::kTrain, 0);
  JointTrajectory short_one = demos_[0];
  short_one.q.resize(7 * 100);
  Verdict v = task_->Judge(s, short_one);
  EXPECT_FALSE(v.success);
  EXPECT_NE(Reasons(v).find("trajectory has 100 points of 7 joints, expected 350"),
            std::string::npos)
      << Reasons(v);
  JointTrajectory nan = demos_[0];
  nan.q[7 * 20 + 3] = NAN;
  v = task_->Judge(s, nan);
  EXPECT_FALSE(v.success);
  EXPECT_NE(Reasons(v).find("joint-limit check"), std::string::npos) << Reasons(v);
  // Twice as fast: the same path in half the samples violates the limits.
  JointTrajectory jump = demos_[0];
  for (int k = 0; k < 175; ++k)
    for (int j = 0; j < 7; ++j) jump.point(k)[j] = demos_[0].point(2 * k + 1)[j];
  v = task_->Judge(s, jump);
  EXPECT_FALSE(v.success);
}

TEST_F(WriteTaskTest, ObservationsAreDeterministicDigitImages) {
  EXPECT_EQ(task_->Image().width, 100);
  EXPECT_EQ(task_->Image().channels, 1);
  for (Split split : {Split::kTrain, Split::kTest}) {
    const Scene a = task_->SampleScene(split, 4, 1, 99), b = task_->SampleScene(split, 4, 1, 99);
    EXPECT_EQ(a.extra, b.extra);
    const cv::Mat ia = task_->RenderObservation(a), ib = task_->RenderObservation(b);
    ASSERT_EQ(ia.type(), CV_8UC1);
    ASSERT_EQ(ia.size(), cv::Size(100, 100));
    EXPECT_EQ(cv::countNonZero(ia != ib), 0);
    const cv::Mat other = task_->RenderObservation(task_->SampleScene(split, 4, 2, 99));
    EXPECT_GT(cv::countNonZero(ia != other), 100);
  }
  // Held-out images differ from the training template of the same digit.
  cv::Mat diff;
  cv::absdiff(task_->RenderObservation(task_->NominalScene(Split::kTrain, 5)),
              task_->RenderObservation(task_->NominalScene(Split::kTest, 5)), diff);
  EXPECT_GT(cv::mean(diff)[0], 10.0);
}

TEST_F(WriteTaskTest, EveryHeldOutSceneIsAnotherWriter) {
  // Test trials judge new handwriting each time; training scenes are always
  // the demonstrator's template (only the photo nuisance changes).
  const Scene nominal = task_->NominalScene(Split::kTest, 3);
  const Scene a = task_->SampleScene(Split::kTest, 3, 0, 1),
              b = task_->SampleScene(Split::kTest, 3, 0, 2);
  EXPECT_NE(a.extra["handwriting_seed"], b.extra["handwriting_seed"]);
  EXPECT_NE(a.extra["handwriting_seed"], nominal.extra["handwriting_seed"]);
  cv::Mat diff;
  cv::absdiff(task_->RenderObservation(a), task_->RenderObservation(b), diff);
  EXPECT_GT(cv::mean(diff)[0], 10.0);
  EXPECT_FALSE(task_->SampleScene(Split::kTrain, 3, 0, 1).extra.contains("handwriting_seed"));
}

TEST_F(WriteTaskTest, RegionsAreTheTenDigits) {
  EXPECT_EQ(task_->RegionCount(Split::kTrain), 10);
  EXPECT_EQ(task_->RegionCount(Split::kTest), 10);
  EXPECT_EQ(task_->GetRegion(Split::kTest, 6).label, 6);
  EXPECT_EQ(task_->GetRegion(Split::kTest, 6).name, "test-digit-6");
  EXPECT_THROW(task_->GetRegion(Split::kTrain, 10), std::out_of_range);
  EXPECT_EQ(task_->Metadata()["object"]["kind"], "whiteboard");
}

TEST_F(WriteTaskTest, OutcomePictureShowsInputAndDrawing) {
  const Scene s = task_->NominalScene(Split::kTest, 4);
  const cv::Mat img = task_->RenderOutcome(s, task_->ExpertDemo(s));
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_TRUE(cv::imwrite(std::string(HNDP_BINARY_DIR) + "/writing_outcome.png", img));
}

}  // namespace
}  // namespace hndp::trainer
