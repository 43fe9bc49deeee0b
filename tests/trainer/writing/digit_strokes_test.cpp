#include "hndp/trainer/writing/digit_strokes.h"
#include "hndp/trainer/writing/digit_image.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>
#include <string>

namespace hndp::trainer::writing {
namespace {

TEST(DigitTemplate, EveryDigitAndFormIsInsideTheUnitBoxWithUniformSpacing) {
  for (int d = 0; d < kDigitCount; ++d)
    for (int form = 0; form < DigitVariantCount(d); ++form) {
      SCOPED_TRACE("form " + std::to_string(form));
      const DigitStrokes& strokes = DigitVariant(d, form);
      ASSERT_FALSE(strokes.empty()) << d;
      Eigen::Vector2d lo, hi;
      StrokeBounds(strokes, &lo, &hi);
      EXPECT_GE(lo.minCoeff(), -0.05) << d;
      EXPECT_LE(hi.maxCoeff(), 1.05) << d;
      // Digits are taller than wide and fill most of the height.
      EXPECT_GT(hi.y() - lo.y(), 0.85) << d;
      EXPECT_LT(hi.x() - lo.x(), 0.75) << d;
      for (const Stroke& s : strokes) {
        ASSERT_GE(s.points.size(), 20u) << d;
        for (size_t i = 1; i < s.points.size(); ++i) {
          const double step = (s.points[i] - s.points[i - 1]).norm();
          EXPECT_GT(step, 0.001) << "digit " << d << " point " << i;
          EXPECT_LT(step, 0.0075) << "digit " << d << " point " << i;
        }
        size_t previous = 0;
        for (size_t stop : s.stops) {
          EXPECT_GT(stop, previous);
          EXPECT_LT(stop + 1, s.points.size());
          previous = stop;
        }
      }
    }
}

TEST(DigitTemplate, OtherFormsAreOtherShapes) {
  // 1: bare stem, flag and foot; 2: wave; 3: flat top; 4: closed; 6: straight
  // back; 7: crossed, curved; 8: two loops; 9: curled tail, big loop.
  const int forms[kDigitCount] = {1, 3, 2, 2, 2, 1, 2, 3, 2, 3};
  for (int d = 0; d < kDigitCount; ++d) {
    ASSERT_EQ(DigitVariantCount(d), forms[d]) << d;
    EXPECT_EQ(&DigitVariant(d, 0), &DigitTemplate(d));
    const cv::Mat base = RenderDigitImage(DigitTemplate(d));
    for (int f = 1; f < forms[d]; ++f) {
      cv::Mat diff;
      cv::absdiff(RenderDigitImage(DigitVariant(d, f)), base, diff);
      EXPECT_GT(cv::mean(diff)[0], 8.0) << d << " form " << f << " looks like the template";
    }
    EXPECT_THROW(DigitVariant(d, forms[d]), std::invalid_argument);
  }
  EXPECT_EQ(DigitVariant(8, 1).size(), 2u);  // two loops, two strokes
}

TEST(DigitTemplate, StrokeCountsMatchHowPeopleWrite) {
  // Pen lifts: 4 and 5 take two strokes, everything else one.
  const size_t expected[kDigitCount] = {1, 1, 1, 1, 2, 2, 1, 1, 1, 1};
  for (int d = 0; d < kDigitCount; ++d) EXPECT_EQ(DigitTemplate(d).size(), expected[d]) << d;
  // Corners where the pen stops: the top of the 7 and of the 1, the 4's corner.
  EXPECT_EQ(DigitTemplate(7)[0].stops.size(), 1u);
  EXPECT_EQ(DigitTemplate(1)[0].stops.size(), 1u);
  EXPECT_EQ(DigitTemplate(4)[0].stops.size(), 1u);
  EXPECT_TRUE(DigitTemplate(0)[0].stops.empty());
  // The 7's stop is at its top-right corner.
  const Stroke& seven = DigitTemplate(7)[0];
  EXPECT_NEAR(seven.points[seven.stops[0]].x(), 0.80, 1e-9);
  EXPECT_NEAR(seven.points[seven.stops[0]].y(), 0.97, 1e-9);
}

TEST(DigitTemplate, RejectsDigitsOutsideZeroToNine) {
  EXPECT_THROW(DigitTemplate(10), std::invalid_argument);
  EXPECT_THROW(DigitTemplate(-1), std::invalid_argument);
}

TEST(DigitImage, IsMnistLikeWhiteOnBlackCentredByMass) {
  for (int d = 0; d < kDigitCount; ++d) {
    const cv::Mat img = RenderDigitImage(DigitTemplate(d));
    ASSERT_EQ(img.type(), CV_8UC1);
    ASSERT_EQ(img.rows, 100);
    ASSERT_EQ(img.cols, 100);
    const cv::Moments m = cv::moments(img, false);
    EXPECT_NEAR(m.m10 / m.m00, 49.5, 0.6) << d;
    EXPECT_NEAR(m.m01 / m.m00, 49.5, 0.6) << d;
    // Ink fills the 20/28 box in the tall direction (MNIST: 20 of 28 px).
    const cv::Rect ink = cv::boundingRect(img > 0);
    EXPECT_NEAR(ink.height, 100.0 * 20 / 28, 3.0) << d;
    // Background black, strokes saturated, anti-aliased edges in between.
    EXPECT_EQ(img.at<uint8_t>(0, 0), 0);
    double peak = 0;
    cv::minMaxLoc(img, nullptr, &peak);
    EXPECT_EQ(peak, 255);
    const int grey = cv::countNonZero((img > 0) & (img < 255));
    EXPECT_GT(grey, 50) << d;
    // Mostly black, as MNIST (ink covers roughly 10-25 %).
    const double ink_fraction = cv::countNonZero(img > 127) / 10000.0;
    EXPECT_GT(ink_fraction, 0.05) << d;
    EXPECT_LT(ink_fraction, 0.30) << d;
  }
}

TEST(DigitImage, EmptyStrokesGiveABlackImage) {
  const cv::Mat img = RenderDigitImage({});
  EXPECT_EQ(cv::countNonZero(img), 0);
}

}  // namespace
}  // namespace hndp::trainer::writing
