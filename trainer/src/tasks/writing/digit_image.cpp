// Rasterisation: supersampled anti-aliased polylines, area-averaged down to
// the output size (smooth edges like MNIST's anti-aliasing), then the MNIST
// centre-of-mass shift.
#include "hndp/trainer/writing/digit_image.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace hndp::trainer::writing {
namespace {
constexpr int kSuper = 4;                  // supersampling factor
constexpr int kShift = 4;                  // fractional bits for cv::polylines coordinates
constexpr double kMinStep = 0.5 * kSuper;  // [supersampled px] vertex spacing
}  // namespace

cv::Mat CentreByMass(const cv::Mat& image) {
  const cv::Moments m = cv::moments(image, false);
  if (m.m00 <= 0) return image.clone();
  const double cx = m.m10 / m.m00, cy = m.m01 / m.m00;
  const double tx = (image.cols - 1) / 2.0 - cx, ty = (image.rows - 1) / 2.0 - cy;
  const cv::Matx23d shift(1, 0, tx, 0, 1, ty);
  cv::Mat out;
  cv::warpAffine(image, out, shift, image.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  return out;
}

cv::Mat RenderDigitImage(const DigitStrokes& strokes, const DigitImageOptions& o) {
  const int big = o.size * kSuper;
  cv::Mat canvas(big, big, CV_8UC1, cv::Scalar(0));
  Eigen::Vector2d lo, hi;
  StrokeBounds(strokes, &lo, &hi);
  if (strokes.empty() || !(hi.x() >= lo.x())) {
    return cv::Mat(o.size, o.size, CV_8UC1, cv::Scalar(0));
  }
  // Fit the centre line into the box minus one stroke width, so the inked
  // digit (centre line + half a width on each side) fills the box.
  const double box = std::max(1.0, o.box_fraction * o.size - o.stroke_width);
  const Eigen::Vector2d extent = hi - lo;
  const double span = std::max({extent.x(), extent.y(), 1e-9});
  const double scale = box / span * kSuper;
  const Eigen::Vector2d mid = (lo + hi) / 2;
  const double c = big / 2.0;
  const int thickness = std::max(1, static_cast<int>(std::lround(o.stroke_width * kSuper)));
  const double fixed = 1 << kShift;
  for (const Stroke& s : strokes) {
    if (s.points.empty()) continue;
    // Keep a vertex only every ~half output pixel: thick round-capped
    // segments cost per vertex, and finer steps change nothing visible.
    std::vector<cv::Point> pts;
    pts.reserve(s.points.size());
    Eigen::Vector2d last(1e300, 1e300);
    for (size_t i = 0; i < s.points.size(); ++i) {
      const Eigen::Vector2d q(c + (s.points[i].x() - mid.x()) * scale,
                              c - (s.points[i].y() - mid.y()) * scale);  // rows grow downwards
      if (i + 1 < s.points.size() && (q - last).norm() < kMinStep) continue;
      last = q;
      pts.emplace_back(static_cast<int>(std::lround(q.x() * fixed)),
                       static_cast<int>(std::lround(q.y() * fixed)));
    }
    if (pts.size() == 1) pts.push_back(pts.front());
    // Supersampling already anti-aliases; LINE_8 at 4x is several times faster.
    cv::polylines(canvas, pts, false, cv::Scalar(255), thickness, cv::LINE_8, kShift);
  }
  cv::Mat small;
  cv::resize(canvas, small, cv::Size(o.size, o.size), 0, 0, cv::INTER_AREA);
  if (o.intensity != 255.0) small.convertTo(small, CV_8UC1, o.intensity / 255.0);
  return o.centre_of_mass ? CentreByMass(small) : small;
}

}  // namespace hndp::trainer::writing
