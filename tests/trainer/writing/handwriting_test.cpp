#include "hndp/trainer/writing/handwriting.h"
#include "hndp/trainer/writing/digit_image.h"
#include "image_compare.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <string>

namespace hndp::trainer::writing {
namespace {

using hndp::test::MeanAbsDiff;

TEST(Handwriting, SameSeedGivesBitIdenticalImages) {
  for (int d = 0; d < kDigitCount; ++d) {
    const cv::Mat a = GenerateHandwrittenDigit(d, 1234);
    const cv::Mat b = GenerateHandwrittenDigit(d, 1234);
    ASSERT_EQ(a.size(), cv::Size(100, 100));
    EXPECT_EQ(cv::countNonZero(a != b), 0) << d;
  }
}

TEST(Handwriting, DifferentSeedsOrDigitsGiveDifferentImages) {
  const cv::Mat a = GenerateHandwrittenDigit(3, 1);
  EXPECT_GT(MeanAbsDiff(a, GenerateHandwrittenDigit(3, 2)), 5.0);
  EXPECT_GT(MeanAbsDiff(a, GenerateHandwrittenDigit(8, 1)), 5.0);
}

TEST(Handwriting, NoVariationReproducesTheTemplateImage) {
  for (int d = 0; d < kDigitCount; ++d) {
    const cv::Mat generated = GenerateHandwrittenDigit(d, 99, HandwritingParams::None());
    const cv::Mat rendered = RenderDigitImage(DigitTemplate(d));
    EXPECT_EQ(cv::countNonZero(generated != rendered), 0) << d;
  }
}

TEST(Handwriting, OtherFormsAreDrawnAsOftenAsAsked) {
  // The 9's tail ends bottom right in the template, bottom left curled.
  auto curled = [](std::uint64_t seed, const HandwritingParams& p) {
    return HandwrittenStrokes(9, seed, p).back().points.back().x() < 0.46;
  };
  int with = 0, without = 0;
  for (std::uint64_t i = 0; i < 60; ++i) {
    with += curled(StreamSeed(HandwritingStream::kPolicyPretrain, i), PolicyPretrainHandwriting());
    without += curled(StreamSeed(HandwritingStream::kTaskTest, i), HandwritingParams{});
  }
  EXPECT_EQ(without, 0);  // the held-out writers write the demonstrator's forms
  EXPECT_GT(with, 18);    // half of 60, +- 4 standard deviations
  EXPECT_LT(with, 42);
}

TEST(Handwriting, VariationStaysADigitSizedCentredShape) {
  for (int d = 0; d < kDigitCount; ++d)
    for (std::uint64_t i = 0; i < 20; ++i) {
      const cv::Mat img = GenerateHandwrittenDigit(d, StreamSeed(HandwritingStream::kTaskTest, i));
      const cv::Mat ink = img > 100;
      const cv::Rect box = cv::boundingRect(ink);
      // Never clipped at the border, never vanishing, roughly centred.
      EXPECT_GT(box.x, 0);
      EXPECT_GT(box.y, 0);
      EXPECT_LT(box.br().x, 100);
      EXPECT_LT(box.br().y, 100);
      EXPECT_GT(box.height, 45) << d << " " << i;
      const cv::Moments m = cv::moments(ink, true);
      EXPECT_NEAR(m.m10 / m.m00, 49.5, 10) << d << " " << i;
      EXPECT_NEAR(m.m01 / m.m00, 49.5, 10) << d << " " << i;
    }
}

TEST(Handwriting, StreamsAreDisjoint) {
  EXPECT_NE(StreamSeed(HandwritingStream::kRecogniserTrain, 0),
            StreamSeed(HandwritingStream::kTaskTest, 0));
  EXPECT_NE(StreamSeed(HandwritingStream::kRecogniserTrain, 1),
            StreamSeed(HandwritingStream::kRecogniserTrain, 0));
  EXPECT_EQ(StreamSeed(HandwritingStream::kTaskTest, 7),
            StreamSeed(HandwritingStream::kTaskTest, 7));
}

// Contact sheets for a person to look at (docs/images/writing_*.png are
// copies): row 0 the templates, rows 1..4 generator samples.
TEST(Handwriting, WritesContactSheet) {
  const int rows = 5;
  cv::Mat sheet(rows * 100, kDigitCount * 100, CV_8UC1, cv::Scalar(0));
  for (int d = 0; d < kDigitCount; ++d) {
    RenderDigitImage(DigitTemplate(d)).copyTo(sheet(cv::Rect(d * 100, 0, 100, 100)));
    for (int r = 1; r < rows; ++r)
      GenerateHandwrittenDigit(d, StreamSeed(HandwritingStream::kTaskTest, r - 1))
          .copyTo(sheet(cv::Rect(d * 100, r * 100, 100, 100)));
  }
  const std::string path = std::string(HNDP_BINARY_DIR) + "/writing_digits_sheet.png";
  EXPECT_TRUE(cv::imwrite(path, sheet));
}

}  // namespace
}  // namespace hndp::trainer::writing
