// The judge's recogniser: accuracy on held-out generator images (a stream it
// never trained on), the templates, and rejection of non-digits.
#include "hndp/trainer/writing/digit_recogniser.h"
#include "hndp/trainer/writing/digit_image.h"
#include "hndp/trainer/writing/handwriting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace hndp::trainer::writing {
namespace {

// Measured: 99.7 % (2991/3000) on 300 validation images per digit with the
// default 200 training images per digit; 100 per digit here keeps the test
// fast, the threshold leaves margin for other platforms' float rounding.
TEST(DigitRecogniser, AccuracyOnHeldOutGeneratorImagesAbove98Percent) {
  const DigitRecogniser& r = JudgeRecogniser();
  int correct = 0, total = 0;
  for (std::uint64_t i = 0; i < 100; ++i)
    for (int d = 0; d < kDigitCount; ++d) {
      const cv::Mat img =
          GenerateHandwrittenDigit(d, StreamSeed(HandwritingStream::kRecogniserValidation, i));
      correct += r.Recognise(img).digit == d;
      ++total;
    }
  const double accuracy = static_cast<double>(correct) / total;
  RecordProperty("accuracy", std::to_string(accuracy));
  EXPECT_GE(accuracy, 0.98) << correct << "/" << total;
}

TEST(DigitRecogniser, ReadsTheTemplatesAndTheTaskTestImagesConfidently) {
  const DigitRecogniser& r = JudgeRecogniser();
  for (int d = 0; d < kDigitCount; ++d) {
    const Recognition t = r.Recognise(RenderDigitImage(DigitTemplate(d)));
    EXPECT_EQ(t.digit, d);
    EXPECT_GT(t.score, 0.8) << d;
    EXPECT_GT(t.margin, 0.5) << d;
    EXPECT_LT(t.novelty, 1.0) << d;
    const Recognition h =
        r.Recognise(GenerateHandwrittenDigit(d, StreamSeed(HandwritingStream::kTaskTest, d)));
    EXPECT_EQ(h.digit, d);
  }
}

TEST(DigitRecogniser, ALineIsNoDigit) {
  // A straight horizontal line wins the linear vote for some digit, but
  // nothing like it is in the training data.
  DigitStrokes line(1);
  for (int k = 0; k <= 100; ++k) line[0].points.emplace_back(0.01 * k, 0.5);
  const Recognition r = JudgeRecogniser().Recognise(RenderDigitImage(line));
  EXPECT_GT(r.novelty, 3.0) << "read as " << r.digit;
}

TEST(DigitRecogniser, BlankImageIsNothing) {
  const Recognition r = JudgeRecogniser().Recognise(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)));
  EXPECT_EQ(r.digit, -1);
  EXPECT_THROW(JudgeRecogniser().Recognise(cv::Mat(100, 100, CV_32F)), std::invalid_argument);
}

TEST(DigitRecogniser, WorksOnOtherImageSizes) {
  // The 28 x 28 MNIST size: the same digit, read the same.
  for (int d = 0; d < kDigitCount; ++d) {
    DigitImageOptions o;
    o.size = 28;
    o.stroke_width = 2.2;
    EXPECT_EQ(JudgeRecogniser().Recognise(RenderDigitImage(DigitTemplate(d), o)).digit, d);
  }
}

TEST(DigitRecogniser, TrainingIsDeterministic) {
  RecogniserTraining small;
  small.images_per_digit = 10;
  const DigitRecogniser a = DigitRecogniser::Train(small), b = DigitRecogniser::Train(small);
  const cv::Mat img = GenerateHandwrittenDigit(6, 5);
  const Recognition ra = a.Recognise(img), rb = b.Recognise(img);
  EXPECT_EQ(ra.digit, rb.digit);
  EXPECT_EQ(ra.score, rb.score);
  EXPECT_EQ(ra.novelty, rb.novelty);
}

}  // namespace
}  // namespace hndp::trainer::writing
