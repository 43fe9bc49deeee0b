// Outside digit images (photos of paper or a board, MNIST PNGs) become the
// writing task's observation format, and a folder of them is labelled by name.
#include "hndp/trainer/writing/digit_photo.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "hndp/trainer/task.h"
#include "hndp/trainer/writing/digit_recogniser.h"
#include "hndp/trainer/writing/digit_strokes.h"
#include "hndp/trainer/writing/font_digits.h"
#include "image_compare.h"
#include "scratch_dir.h"

namespace hndp::trainer::writing {
namespace {

namespace fs = std::filesystem;

// The template digit written with a fine dark pen on grey paper, small and
// off-centre in a 320 x 240 photo with sensor noise.
cv::Mat PhotoOfDigit(int digit, uint32_t seed) {
  std::mt19937 rng(seed);
  DigitImageOptions o;
  o.size = 120;
  o.stroke_width = 3;  // 2.5 % of the digit box: a fine marker
  o.centre_of_mass = false;
  const cv::Mat ink = RenderDigitImage(DigitTemplate(digit), o);
  cv::Mat photo(240, 320, CV_32F, cv::Scalar(200));
  const int x = 30 + int(rng() % 150), y = 20 + int(rng() % 90);
  cv::Mat a;
  ink.convertTo(a, CV_32F, 1.0 / 255);
  cv::Mat roi = photo(cv::Rect(x, y, o.size, o.size));
  roi = roi.mul(1 - a) + 40 * a;
  cv::Mat noise(photo.size(), CV_32F);
  cv::randn(noise, 0, 5);
  photo += noise;
  cv::Mat out;
  photo.convertTo(out, CV_8U);
  return out;
}

TEST(DigitPhoto, DarkInkOnPaperBecomesTheTrainingImage) {
  const DigitRecogniser& judge = JudgeRecogniser();
  for (int d = 0; d < 10; ++d) {
    const cv::Mat obs = DigitObservationFromImage(PhotoOfDigit(d, 17 + d));
    ASSERT_EQ(obs.type(), CV_8UC1);
    ASSERT_EQ(obs.rows, kDigitImageSize);
    ASSERT_EQ(obs.cols, kDigitImageSize);
    const cv::Mat training = RenderDigitImage(DigitTemplate(d));
    // White on black, the digit where the training image has it, at its
    // pen width (a 3 px hairline after the fit is ~20 grey levels off).
    EXPECT_LT(hndp::test::MeanAbsDiff(obs, training), 12.0) << d;
    EXPECT_NEAR(EstimatePenWidth(obs), EstimatePenWidth(training), 2.0) << d;
    EXPECT_EQ(judge.Recognise(obs).digit, d);
  }
}

TEST(DigitPhoto, MnistStyleImageComesBackAsCloseAsUpsamplingAllows) {
  const DigitRecogniser& judge = JudgeRecogniser();
  for (int d = 0; d < 10; ++d) {
    const cv::Mat training = RenderDigitImage(DigitTemplate(d));
    cv::Mat mnist, up;
    cv::resize(training, mnist, cv::Size(28, 28), 0, 0, cv::INTER_AREA);
    const cv::Mat obs = DigitObservationFromImage(mnist);
    // 28 -> 100 px blurs every edge: the best any conversion can do is a
    // plain resize of the already normalised image.
    cv::resize(mnist, up, training.size(), 0, 0, cv::INTER_LINEAR);
    EXPECT_LT(hndp::test::MeanAbsDiff(obs, training), hndp::test::MeanAbsDiff(up, training) + 2.5)
        << d;
    EXPECT_EQ(judge.Recognise(obs).digit, d);
    cv::Mat bgr;  // colour files (BGR from imread) and 16-bit ones too
    cv::cvtColor(mnist, bgr, cv::COLOR_GRAY2BGR);
    EXPECT_LT(hndp::test::MeanAbsDiff(DigitObservationFromImage(bgr), obs), 1.0) << d;
    // A black digit on a transparent canvas (an editor's PNG) is ink on paper.
    cv::Mat bgra(mnist.size(), CV_8UC4, cv::Scalar(0, 0, 0, 0));
    std::vector<cv::Mat> ch;
    cv::split(bgra, ch);
    ch[3] = mnist.clone();
    cv::merge(ch, bgra);
    EXPECT_LT(hndp::test::MeanAbsDiff(DigitObservationFromImage(bgra), obs), 1.0) << d;
    cv::Mat wide;
    mnist.convertTo(wide, CV_16U, 257);
    EXPECT_LT(hndp::test::MeanAbsDiff(DigitObservationFromImage(wide), obs), 1.0) << d;
  }
}

TEST(DigitPhoto, PenWidthEstimateFollowsThePen) {
  for (double w : {4.0, 8.0, 12.0}) {
    DigitImageOptions o;
    o.stroke_width = w;
    EXPECT_NEAR(EstimatePenWidth(RenderDigitImage(DigitTemplate(3), o)), w, 1.5) << w;
  }
}

TEST(DigitPhoto, BlankOrTinyImageIsAnErrorSayingWhy) {
  cv::Mat grey(100, 100, CV_8UC1, cv::Scalar(180));
  cv::Mat noise(grey.size(), CV_8UC1);
  cv::randn(noise, 0, 3);
  grey += noise;
  try {
    DigitObservationFromImage(grey);
    ADD_FAILURE() << "a blank page gave a digit";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no digit in the image: ink and background differ by"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(DigitObservationFromImage(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0))),
               std::invalid_argument);
  const hndp::test::ScratchDir scratch("hndp_digit_photo_test");
  const std::string path = scratch / "not_an_image.png";
  std::ofstream(path) << "text";
  try {
    LoadDigitObservation(path);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": not a PNG, JPEG, BMP or PGM/PPM image");
  }
}

TEST(DigitImages, FolderOrNamePrefixTellsTheDigit) {
  const hndp::test::ScratchDir scratch("hndp_digit_images");
  const fs::path dir = scratch.path();
  fs::create_directories(dir / "3");
  const cv::Mat img = RenderDigitImage(DigitTemplate(3));
  cv::imwrite((dir / "3" / "board.png").string(), img);
  cv::imwrite((dir / "7_scan.jpg").string(), img);
  cv::imwrite((dir / "0-x.PNG").string(), img);
  std::ofstream(dir / "README.txt") << "not an image";
  const std::vector<DigitImageFile> files = ListDigitImages(dir.string());
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].relative, "0-x.PNG");
  EXPECT_EQ(files[0].digit, 0);
  EXPECT_EQ(files[1].relative, "3/board.png");
  EXPECT_EQ(files[1].digit, 3);
  EXPECT_EQ(files[2].relative, "7_scan.jpg");
  EXPECT_EQ(files[2].digit, 7);

  cv::imwrite((dir / "seven.png").string(), img);
  try {
    ListDigitImages(dir.string());
    ADD_FAILURE() << "an unlabelled image was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "seven.png").string() +
                                         ": cannot tell which digit it shows: name it "
                                         "<digit>_<name>.png or put it in " +
                                         dir.string() + "/<digit>/");
  }
  fs::remove(dir / "seven.png");
  fs::create_directories(dir / "empty");
  EXPECT_THROW(ListDigitImages((dir / "empty").string()), std::runtime_error);
  EXPECT_THROW(ListDigitImages((dir / "none").string()), std::runtime_error);
}

TEST(DigitImages, WriteSceneFromAnImageShowsItAndJudgesItsDigit) {
  const std::unique_ptr<Task> task = MakeTask("write");
  const hndp::test::ScratchDir scratch("hndp_photo_test");
  const std::string path = scratch / "photo_5.png";
  cv::imwrite(path, PhotoOfDigit(5, 3));
  const Scene s = task->SceneFromImage(path, 5);
  EXPECT_EQ(s.split, Split::kTest);
  EXPECT_EQ(s.label, 5);
  EXPECT_EQ(hndp::test::MeanAbsDiff(task->RenderObservation(s), LoadDigitObservation(path)), 0.0);
  // The expert writes the digit of the label; writing another digit fails.
  EXPECT_TRUE(task->Judge(s, task->ExpertDemo(s)).success);
  EXPECT_FALSE(task->Judge(s, task->ExpertDemo(task->SceneFromImage(path, 3))).success);
  EXPECT_THROW(task->SceneFromImage(path, 10), std::invalid_argument);
  EXPECT_THROW(MakeTask("scoop")->SceneFromImage(path, 5), std::invalid_argument);
}

}  // namespace
}  // namespace hndp::trainer::writing

namespace hndp::trainer::writing {
namespace {

TEST(FontDigits, PhotosAreDeterministicAndEveryOneIsADigitToSee) {
  EXPECT_EQ(FontStyleName(0), "simplex");
  EXPECT_EQ(FontStyleName(kFontStyles - 1), "script-complex-it");
  EXPECT_THROW(FontStyleName(kFontStyles), std::invalid_argument);
  EXPECT_THROW(FontDigitPhoto(10, 0, 1), std::invalid_argument);
  for (int d = 0; d < 10; ++d)
    for (int s = 0; s < kFontStyles; ++s) {
      const cv::Mat photo = FontDigitPhoto(d, s, 5);
      ASSERT_EQ(photo.type(), CV_8UC1);
      ASSERT_EQ(photo.size(), cv::Size(320, 240));
      EXPECT_EQ(cv::countNonZero(photo != FontDigitPhoto(d, s, 5)), 0);
      // Grey paper with dark ink: the converter finds the digit in every one.
      const cv::Mat obs = DigitObservationFromImage(photo);
      EXPECT_GT(cv::countNonZero(obs > 127), 300) << d << " " << FontStyleName(s);
    }
  EXPECT_GT(hndp::test::MeanAbsDiff(FontDigitPhoto(9, 0, 5), FontDigitPhoto(9, 6, 5)), 1.0);
  EXPECT_GT(hndp::test::MeanAbsDiff(FontDigitPhoto(9, 0, 5), FontDigitPhoto(9, 0, 6)), 1.0);
}

}  // namespace
}  // namespace hndp::trainer::writing
