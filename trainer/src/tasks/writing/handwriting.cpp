// The handwriting generator (see handwriting.h for the pipeline).
#include "hndp/trainer/writing/handwriting.h"

#include "hndp/trainer/writing/digit_image.h"
#include "hndp/trainer/rng.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hndp::trainer::writing {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr int kCoarse = 4;  // elastic field grid: one node per kCoarse px

Rng DigitRng(int digit, std::uint64_t seed) {
  return Rng(seed ^ (0xD1B54A32D192ED03ull * static_cast<std::uint64_t>(digit + 1)));
}

void CheckDigit(int digit) {
  if (digit < 0 || digit >= kDigitCount)
    throw std::invalid_argument("digit " + std::to_string(digit) + " is not in 0..9");
}

// Stroke-space variation; consumes a fixed number of draws from `rng` (for
// given params) so the image-space draws that follow do not depend on the
// stroke geometry.
DigitStrokes VaryStrokes(int digit, Rng& rng, const HandwritingParams& p) {
  struct Mode {
    double amplitude, fx, fy, phase;
  };
  Mode modes[2][3];
  for (auto& axis : modes)
    for (Mode& m : axis) {
      m.amplitude = rng.Uniform(-p.wobble, p.wobble);
      m.fx = rng.Uniform(0.5, 1.5) * (rng.Uniform() < 0.5 ? -1 : 1);
      m.fy = rng.Uniform(0.5, 1.5) * (rng.Uniform() < 0.5 ? -1 : 1);
      m.phase = rng.Uniform(0, kTwoPi);
    }
  const double angle = rng.Uniform(-p.rotation, p.rotation);
  const double shear = rng.Uniform(-p.shear, p.shear);
  const double scale_x = rng.Uniform(p.scale_x_min, p.scale_x_max);
  Eigen::Matrix2d rot;
  rot << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  Eigen::Matrix2d shear_scale;
  shear_scale << scale_x, shear, 0, 1;
  const Eigen::Matrix2d affine = rot * shear_scale;
  const Eigen::Vector2d centre(0.5, 0.5);

  // After the fixed draws above, only when asked: streams without variants
  // keep the images they had.
  int form = 0;
  if (p.variant_probability > 0 && rng.Uniform() < p.variant_probability &&
      DigitVariantCount(digit) > 1)
    form = 1 + int(rng.Next() % std::uint64_t(DigitVariantCount(digit) - 1));
  DigitStrokes strokes = DigitVariant(digit, form);
  for (Stroke& s : strokes)
    for (Eigen::Vector2d& q : s.points) {
      Eigen::Vector2d d = Eigen::Vector2d::Zero();
      for (int axis = 0; axis < 2; ++axis)
        for (const Mode& m : modes[axis])
          d[axis] += m.amplitude * std::sin(kTwoPi * (m.fx * q.x() + m.fy * q.y()) + m.phase);
      q = centre + affine * (q + d - centre);
    }
  return strokes;
}

}  // namespace

HandwritingParams PolicyPretrainHandwriting() {
  HandwritingParams p;
  p.variant_probability = 0.5;
  // Wider and heavier hands than the demonstrator's narrow digits: printed
  // and round handwriting is up to 1.5x as wide.
  p.scale_x_min = 0.75;
  p.scale_x_max = 1.5;
  p.stroke_width_min = 5;
  p.stroke_width_max = 14;
  return p;
}

HandwritingParams HandwritingParams::None() {
  HandwritingParams p;
  p.rotation = p.shear = p.wobble = 0;
  p.scale_x_min = p.scale_x_max = 1;
  p.stroke_width_min = p.stroke_width_max = DigitImageOptions{}.stroke_width;
  p.scale_min = p.scale_max = 1;
  p.translation = p.elastic_alpha = p.blur_sigma_max = p.noise_sigma_max = 0;
  return p;
}

DigitStrokes HandwrittenStrokes(int digit, std::uint64_t seed, const HandwritingParams& params) {
  CheckDigit(digit);
  Rng rng = DigitRng(digit, seed);
  return VaryStrokes(digit, rng, params);
}

cv::Mat GenerateHandwrittenDigit(int digit, std::uint64_t seed, const HandwritingParams& p) {
  CheckDigit(digit);
  if (p.size < 8) throw std::invalid_argument("handwriting: image size must be >= 8");
  Rng rng = DigitRng(digit, seed);
  const DigitStrokes strokes = VaryStrokes(digit, rng, p);

  DigitImageOptions render;
  render.size = p.size;
  render.stroke_width = rng.Uniform(p.stroke_width_min, p.stroke_width_max);
  const cv::Mat clean = RenderDigitImage(strokes, render);

  // Image-space: one remap for scale + translation + elastic displacement,
  // so the image is interpolated once.
  const double scale = rng.Uniform(p.scale_min, p.scale_max);
  const double tx = rng.Uniform(-p.translation, p.translation);
  const double ty = rng.Uniform(-p.translation, p.translation);
  // The displacement field is drawn on a grid kCoarse times coarser and
  // upsampled: a Gaussian of sigma/kCoarse there is the same low-pass field
  // as Simard's sigma at full size, at 1/kCoarse^3 of the cost. The white
  // noise of a k-times coarser grid has k times the smoothed amplitude, hence
  // the 1/kCoarse on alpha.
  const int coarse = std::max(2, p.size / kCoarse);
  cv::Mat dx(coarse, coarse, CV_32F), dy(coarse, coarse, CV_32F);
  for (int r = 0; r < coarse; ++r)
    for (int c = 0; c < coarse; ++c) {
      dx.at<float>(r, c) = static_cast<float>(rng.Uniform(-1, 1));
      dy.at<float>(r, c) = static_cast<float>(rng.Uniform(-1, 1));
    }
  double alpha = 0;
  if (p.elastic_alpha > 0 && p.elastic_sigma > 0) {
    const double s = p.elastic_sigma / kCoarse;
    cv::GaussianBlur(dx, dx, cv::Size(), s, s, cv::BORDER_REFLECT);
    cv::GaussianBlur(dy, dy, cv::Size(), s, s, cv::BORDER_REFLECT);
    alpha = p.elastic_alpha / kCoarse;
  }
  cv::resize(dx, dx, cv::Size(p.size, p.size), 0, 0, cv::INTER_LINEAR);
  cv::resize(dy, dy, cv::Size(p.size, p.size), 0, 0, cv::INTER_LINEAR);
  const double centre = (p.size - 1) / 2.0;
  cv::Mat map_x(p.size, p.size, CV_32F), map_y(p.size, p.size, CV_32F);
  for (int r = 0; r < p.size; ++r)
    for (int c = 0; c < p.size; ++c) {
      const double x = c + alpha * dx.at<float>(r, c);
      const double y = r + alpha * dy.at<float>(r, c);
      map_x.at<float>(r, c) = static_cast<float>(centre + (x - centre - tx) / scale);
      map_y.at<float>(r, c) = static_cast<float>(centre + (y - centre - ty) / scale);
    }
  cv::Mat warped;
  cv::remap(clean, warped, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));

  const double blur = rng.Uniform(0, p.blur_sigma_max);
  if (blur > 0.05) cv::GaussianBlur(warped, warped, cv::Size(), blur, blur);

  const double noise = rng.Uniform(0, p.noise_sigma_max);
  cv::Mat out(p.size, p.size, CV_8UC1);
  const int n = p.size * p.size;
  const std::uint8_t* src = warped.ptr<std::uint8_t>();
  std::uint8_t* dst = out.ptr<std::uint8_t>();
  if (noise <= 0) {
    std::copy(src, src + n, dst);
  } else {
    for (int i = 0; i < n; i += 2) {
      double a, b;
      rng.NormalPair(&a, &b);
      dst[i] = cv::saturate_cast<std::uint8_t>(src[i] + noise * a);
      if (i + 1 < n) dst[i + 1] = cv::saturate_cast<std::uint8_t>(src[i + 1] + noise * b);
    }
  }
  return out;
}

std::uint64_t StreamSeed(HandwritingStream stream, std::uint64_t index) {
  std::uint64_t state = (static_cast<std::uint64_t>(stream) << 48) ^ index;
  return SplitMix64(state);
}

}  // namespace hndp::trainer::writing
