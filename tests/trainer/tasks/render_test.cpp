#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "hndp/trainer/task.h"

namespace {

using hndp::trainer::Split;

TEST(TabletopRender, SameSeedSamePixelsOtherSeedOtherPixels) {
  const auto task = hndp::trainer::MakeTask("scoop");
  const auto a = task->RenderObservation(task->SampleScene(Split::kTrain, 2, 0, 5));
  const auto b = task->RenderObservation(task->SampleScene(Split::kTrain, 2, 0, 5));
  const auto c = task->RenderObservation(task->SampleScene(Split::kTrain, 2, 0, 6));
  ASSERT_EQ(a.type(), CV_8UC3);
  ASSERT_EQ(a.cols, 224);
  ASSERT_EQ(a.rows, 224);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1) / (224.0 * 224 * 3), 1.0);
}

TEST(TabletopRender, TheBowlIsWhereItIsOnTheTable) {
  // Moving the bowl between two far-apart locations changes the image mostly
  // around the bowl, not the arm: compare nominal scenes pixel by pixel.
  const auto task = hndp::trainer::MakeTask("scoop");
  const auto left = task->RenderObservation(task->NominalScene(Split::kTrain, 0));
  const auto right = task->RenderObservation(task->NominalScene(Split::kTrain, 5));
  cv::Mat diff;
  cv::absdiff(left, right, diff);
  cv::Mat gray;
  cv::extractChannel(diff, gray, 2);
  // A bowl covers a visible patch (hundreds of pixels) in 224x224.
  EXPECT_GT(cv::countNonZero(gray > 40), 300);
}

}  // namespace
