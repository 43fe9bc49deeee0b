#include "hndp/trainer/writing/font_digits.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "hndp/trainer/rng.h"

namespace hndp::trainer::writing {
namespace {

struct Font {
  const char* name;
  int face;
};
constexpr Font kFonts[] = {
    {"simplex", cv::FONT_HERSHEY_SIMPLEX},
    {"plain", cv::FONT_HERSHEY_PLAIN},
    {"duplex", cv::FONT_HERSHEY_DUPLEX},
    {"complex", cv::FONT_HERSHEY_COMPLEX},
    {"triplex", cv::FONT_HERSHEY_TRIPLEX},
    {"complex-small", cv::FONT_HERSHEY_COMPLEX_SMALL},
    {"script", cv::FONT_HERSHEY_SCRIPT_SIMPLEX},
    {"script-complex", cv::FONT_HERSHEY_SCRIPT_COMPLEX},
};
static_assert(2 * (sizeof kFonts / sizeof kFonts[0]) == kFontStyles);

void CheckStyle(int style) {
  if (style < 0 || style >= kFontStyles)
    throw std::invalid_argument("font style " + std::to_string(style) + " is not 0.." +
                                std::to_string(kFontStyles - 1));
}

}  // namespace

std::string FontStyleName(int style) {
  CheckStyle(style);
  return std::string(kFonts[style / 2].name) + (style % 2 ? "-it" : "");
}

cv::Mat FontDigitPhoto(int digit, int style, std::uint64_t seed) {
  CheckStyle(style);
  if (digit < 0 || digit > 9) throw std::invalid_argument("digit must be 0..9");
  constexpr int kW = 320, kH = 240;
  Rng rng(seed ^ (std::uint64_t(digit) << 40) ^ (std::uint64_t(style) << 48));
  const int face = kFonts[style / 2].face | (style % 2 ? cv::FONT_ITALIC : 0);
  const double scale =
      rng.Uniform(3.0, 5.5) * (kFonts[style / 2].face == cv::FONT_HERSHEY_PLAIN ? 2 : 1);
  const int pen = 2 + int(rng.Next() % 7);  // 2..8 px
  const std::string text(1, char('0' + digit));
  int base = 0;
  const cv::Size size = cv::getTextSize(text, face, scale, pen, &base);
  const int x = int(rng.Uniform(10, std::max(11, kW - size.width - 10)));
  const int y = int(rng.Uniform(size.height + 10, std::max(size.height + 11, kH - 10)));
  cv::Mat ink(kH, kW, CV_8UC1, cv::Scalar(0));
  cv::putText(ink, text, cv::Point(x, y), face, scale, cv::Scalar(255), pen, cv::LINE_AA);
  const cv::Mat turn =
      cv::getRotationMatrix2D(cv::Point2f(kW / 2.f, kH / 2.f), rng.Uniform(-10, 10), 1.0);
  cv::warpAffine(ink, ink, turn, ink.size());
  // Paper, marker darkness and sensor noise.
  const double paper = rng.Uniform(170, 235), marker = rng.Uniform(20, 70);
  cv::Mat a, photo(kH, kW, CV_32F);
  ink.convertTo(a, CV_32F, 1.0 / 255);
  for (int r = 0; r < kH; ++r)
    for (int c = 0; c < kW; ++c) {
      double n1, n2;
      rng.NormalPair(&n1, &n2);
      const float k = a.at<float>(r, c);
      photo.at<float>(r, c) = float((paper + 4 * n1) * (1 - k) + marker * k);
    }
  const double blur = rng.Uniform(0.3, 1.2);
  cv::GaussianBlur(photo, photo, cv::Size(), blur, blur);
  cv::Mat out;
  photo.convertTo(out, CV_8U);
  return out;
}

}  // namespace hndp::trainer::writing
