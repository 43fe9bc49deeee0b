// The ten digit templates, drawn from lines, cubic Bezier curves and elliptic
// arcs in the unit box (x right, y up). Shapes follow the common handwritten
// forms seen in MNIST: an open-top 4 with two strokes, a 5 with a separate top
// bar, a single-stroke 8, a 9 with a straight stem.
#include "hndp/trainer/writing/digit_strokes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hndp/constants.h"

namespace hndp::trainer::writing {
namespace {

using Eigen::Vector2d;
constexpr double kSpacing = 0.005;  // resampling step [box units]

// A stroke under construction: a dense polyline plus the indices where the
// pen stops. Pieces are appended end to end; `Stop()` marks a corner.
class StrokeBuilder {
 public:
  explicit StrokeBuilder(Vector2d start) { dense_.push_back(start); }

  StrokeBuilder& Line(Vector2d to) {
    const Vector2d from = dense_.back();
    for (int i = 1; i <= 64; ++i) dense_.push_back(from + (to - from) * (i / 64.0));
    return *this;
  }
  StrokeBuilder& Cubic(Vector2d c1, Vector2d c2, Vector2d to) {
    const Vector2d p0 = dense_.back();
    for (int i = 1; i <= 128; ++i) {
      const double t = i / 128.0, s = 1 - t;
      dense_.push_back(s * s * s * p0 + 3 * s * s * t * c1 + 3 * s * t * t * c2 + t * t * t * to);
    }
    return *this;
  }
  // Elliptic arc about `centre` from the current point's angle to `to_deg`
  // (counter-clockwise if to_deg > current angle).
  StrokeBuilder& Arc(Vector2d centre, double rx, double ry, double from_deg, double to_deg) {
    for (int i = 1; i <= 256; ++i) {
      const double a = (from_deg + (to_deg - from_deg) * (i / 256.0)) * kPi / 180.0;
      dense_.push_back(centre + Vector2d(rx * std::cos(a), ry * std::sin(a)));
    }
    return *this;
  }
  StrokeBuilder& Stop() {
    stop_dense_.push_back(dense_.size() - 1);
    return *this;
  }

  // Uniform arc-length resampling that keeps every stop as a sample.
  Stroke Build() const {
    Stroke out;
    std::size_t section_begin = 0;
    std::vector<std::size_t> ends = stop_dense_;
    ends.push_back(dense_.size() - 1);
    out.points.push_back(dense_.front());
    for (std::size_t e = 0; e < ends.size(); ++e) {
      const std::size_t section_end = ends[e];
      double length = 0;
      for (std::size_t i = section_begin; i < section_end; ++i)
        length += (dense_[i + 1] - dense_[i]).norm();
      const int n = std::max(1, static_cast<int>(std::lround(length / kSpacing)));
      // Walk the dense polyline and emit n samples at arc lengths k*length/n.
      std::size_t i = section_begin;
      double walked = 0;
      for (int k = 1; k <= n; ++k) {
        const double target = length * k / n;
        while (i < section_end && walked + (dense_[i + 1] - dense_[i]).norm() < target) {
          walked += (dense_[i + 1] - dense_[i]).norm();
          ++i;
        }
        if (i >= section_end) {
          out.points.push_back(dense_[section_end]);
          continue;
        }
        const double seg = (dense_[i + 1] - dense_[i]).norm();
        const double f = seg > 0 ? (target - walked) / seg : 0.0;
        out.points.push_back(dense_[i] + f * (dense_[i + 1] - dense_[i]));
      }
      out.points.back() = dense_[section_end];
      if (e + 1 < ends.size()) out.stops.push_back(out.points.size() - 1);
      section_begin = section_end;
    }
    return out;
  }

 private:
  std::vector<Vector2d> dense_;
  std::vector<std::size_t> stop_dense_;
};

Vector2d P(double x, double y) { return Vector2d(x, y); }

DigitStrokes Zero() {
  // One closed oval, started near the top and drawn counter-clockwise with a
  // small overlap, as most people write it.
  return {StrokeBuilder(P(0.5, 0.5) + Vector2d(0.28 * std::cos(100 * kPi / 180),
                                               0.46 * std::sin(100 * kPi / 180)))
              .Arc(P(0.5, 0.5), 0.28, 0.46, 100, 475)
              .Build()};
}

DigitStrokes One() {
  return {StrokeBuilder(P(0.36, 0.78)).Line(P(0.54, 0.98)).Stop().Line(P(0.52, 0.02)).Build()};
}

DigitStrokes Two() {
  return {StrokeBuilder(P(0.24, 0.74))
              .Cubic(P(0.28, 1.02), P(0.80, 1.04), P(0.76, 0.70))
              .Cubic(P(0.72, 0.45), P(0.35, 0.25), P(0.20, 0.02))
              .Stop()
              .Line(P(0.82, 0.03))
              .Build()};
}

DigitStrokes Three() {
  return {StrokeBuilder(P(0.24, 0.86))
              .Cubic(P(0.40, 1.04), P(0.80, 1.00), P(0.74, 0.74))
              .Cubic(P(0.70, 0.56), P(0.52, 0.53), P(0.42, 0.53))
              .Stop()  // the cusp in the middle: the pen turns back
              .Cubic(P(0.95, 0.50), P(0.88, -0.04), P(0.46, 0.02))
              .Cubic(P(0.36, 0.03), P(0.26, 0.07), P(0.20, 0.14))
              .Build()};
}

DigitStrokes Four() {
  return {StrokeBuilder(P(0.50, 0.98)).Line(P(0.16, 0.34)).Stop().Line(P(0.84, 0.34)).Build(),
          StrokeBuilder(P(0.66, 0.78)).Line(P(0.66, 0.00)).Build()};
}

DigitStrokes Five() {
  return {StrokeBuilder(P(0.30, 0.97))
              .Line(P(0.27, 0.58))
              .Stop()
              .Cubic(P(0.55, 0.70), P(0.86, 0.56), P(0.80, 0.28))
              .Cubic(P(0.74, -0.02), P(0.36, -0.04), P(0.20, 0.12))
              .Build(),
          StrokeBuilder(P(0.30, 0.97)).Line(P(0.78, 0.98)).Build()};
}

DigitStrokes Six() {
  return {StrokeBuilder(P(0.70, 0.96))
              .Cubic(P(0.42, 0.90), P(0.22, 0.55), P(0.24, 0.28))
              .Cubic(P(0.26, -0.04), P(0.76, -0.04), P(0.76, 0.24))
              .Cubic(P(0.76, 0.52), P(0.32, 0.54), P(0.25, 0.30))
              .Build()};
}

DigitStrokes Seven() {
  return {StrokeBuilder(P(0.20, 0.97)).Line(P(0.80, 0.97)).Stop().Line(P(0.42, 0.02)).Build()};
}

DigitStrokes Eight() {
  // One stroke: over the top to the left, down through the waist, round the
  // bottom and back up through the waist to the start.
  return {StrokeBuilder(P(0.70, 0.88))
              .Cubic(P(0.62, 1.02), P(0.28, 1.00), P(0.30, 0.80))
              .Cubic(P(0.32, 0.62), P(0.72, 0.56), P(0.74, 0.30))
              .Cubic(P(0.76, 0.04), P(0.24, 0.02), P(0.24, 0.28))
              .Cubic(P(0.24, 0.50), P(0.70, 0.62), P(0.71, 0.89))
              .Build()};
}

DigitStrokes Nine() {
  return {StrokeBuilder(P(0.76, 0.86))
              .Cubic(P(0.66, 1.02), P(0.24, 0.98), P(0.26, 0.74))
              .Cubic(P(0.28, 0.50), P(0.70, 0.50), P(0.76, 0.72))
              .Line(P(0.76, 0.86))
              .Stop()
              .Line(P(0.70, 0.00))
              .Build()};
}

// Other common forms of the digits (print and handwriting), for the
// generator's variant styles: what a writer who does not write like the
// demonstrator puts on the page.
std::vector<DigitStrokes> Variants(int digit) {
  switch (digit) {
    case 1:
      return {// a bare stem; a flag and a foot (print)
              {StrokeBuilder(P(0.52, 0.98)).Line(P(0.50, 0.02)).Build()},
              {StrokeBuilder(P(0.30, 0.80)).Line(P(0.54, 0.98)).Stop().Line(P(0.54, 0.02)).Build(),
               StrokeBuilder(P(0.30, 0.02)).Line(P(0.78, 0.02)).Build()}};
    case 2:
      return {// a round-bottomed 2 that ends in a wave
              {StrokeBuilder(P(0.22, 0.76))
                   .Cubic(P(0.26, 1.04), P(0.82, 1.04), P(0.76, 0.66))
                   .Cubic(P(0.70, 0.38), P(0.20, 0.20), P(0.22, 0.06))
                   .Cubic(P(0.40, 0.12), P(0.60, -0.04), P(0.84, 0.10))
                   .Build()}};
    case 3:
      return {// flat-topped 3
              {StrokeBuilder(P(0.22, 0.97))
                   .Line(P(0.78, 0.97))
                   .Stop()
                   .Line(P(0.44, 0.58))
                   .Stop()
                   .Cubic(P(0.96, 0.62), P(0.90, -0.04), P(0.46, 0.02))
                   .Cubic(P(0.36, 0.03), P(0.26, 0.07), P(0.20, 0.14))
                   .Build()}};
    case 4:
      return {// closed 4: the diagonal starts at the top of the stem
              {StrokeBuilder(P(0.64, 0.98)).Line(P(0.14, 0.32)).Stop().Line(P(0.86, 0.32)).Build(),
               StrokeBuilder(P(0.64, 0.98)).Line(P(0.64, 0.00)).Build()}};
    case 6:
      return {// a straight-backed 6 with a round bowl
              {StrokeBuilder(P(0.66, 0.98))
                   .Line(P(0.28, 0.36))
                   .Cubic(P(0.16, 0.00), P(0.78, -0.06), P(0.76, 0.26))
                   .Cubic(P(0.74, 0.56), P(0.30, 0.56), P(0.28, 0.36))
                   .Build()}};
    case 7:
      return {// crossed 7; a 7 with a curved stem
              {StrokeBuilder(P(0.20, 0.97)).Line(P(0.80, 0.97)).Stop().Line(P(0.42, 0.02)).Build(),
               StrokeBuilder(P(0.38, 0.50)).Line(P(0.76, 0.50)).Build()},
              {StrokeBuilder(P(0.18, 0.96))
                   .Line(P(0.82, 0.97))
                   .Stop()
                   .Cubic(P(0.60, 0.70), P(0.44, 0.36), P(0.44, 0.02))
                   .Build()}};
    case 8:
      return {// two stacked loops
              {StrokeBuilder(P(0.50, 0.56)).Arc(P(0.50, 0.77), 0.20, 0.21, -90, 270).Build(),
               StrokeBuilder(P(0.50, 0.56)).Arc(P(0.50, 0.29), 0.25, 0.27, 90, 450).Build()}};
    case 9:
      return {// a 9 whose tail curls to the left (print, most fonts)
              {StrokeBuilder(P(0.76, 0.86))
                   .Cubic(P(0.66, 1.02), P(0.24, 0.98), P(0.26, 0.74))
                   .Cubic(P(0.28, 0.50), P(0.70, 0.50), P(0.76, 0.72))
                   .Line(P(0.76, 0.86))
                   .Stop()
                   .Cubic(P(0.78, 0.40), P(0.70, 0.02), P(0.40, 0.02))
                   .Cubic(P(0.32, 0.02), P(0.26, 0.06), P(0.22, 0.12))
                   .Build()},
              // a big round loop over a short curled tail (print: Helvetica, Hershey)
              {StrokeBuilder(P(0.78, 0.70))
                   .Arc(P(0.50, 0.68), 0.28, 0.30, 4, 364)
                   .Stop()
                   .Cubic(P(0.80, 0.30), P(0.70, 0.02), P(0.46, 0.02))
                   .Cubic(P(0.36, 0.02), P(0.28, 0.06), P(0.24, 0.14))
                   .Build()}};
    default:
      return {};
  }
}

}  // namespace

const std::vector<DigitStrokes>& OtherForms(int digit) {
  static const std::array<std::vector<DigitStrokes>, kDigitCount> kVariants = {
      Variants(0), Variants(1), Variants(2), Variants(3), Variants(4),
      Variants(5), Variants(6), Variants(7), Variants(8), Variants(9)};
  if (digit < 0 || digit >= kDigitCount)
    throw std::invalid_argument("digit " + std::to_string(digit) + " is not in 0..9");
  return kVariants[static_cast<std::size_t>(digit)];
}

int DigitVariantCount(int digit) { return 1 + int(OtherForms(digit).size()); }

const DigitStrokes& DigitVariant(int digit, int variant) {
  if (variant == 0) return DigitTemplate(digit);
  const std::vector<DigitStrokes>& v = OtherForms(digit);
  if (variant < 0 || variant > int(v.size()))
    throw std::invalid_argument("digit " + std::to_string(digit) + " has no form " +
                                std::to_string(variant));
  return v[size_t(variant - 1)];
}

const DigitStrokes& DigitTemplate(int digit) {
  static const std::array<DigitStrokes, kDigitCount> kTemplates = {
      Zero(), One(), Two(), Three(), Four(), Five(), Six(), Seven(), Eight(), Nine()};
  if (digit < 0 || digit >= kDigitCount)
    throw std::invalid_argument("digit " + std::to_string(digit) + " is not in 0..9");
  return kTemplates[static_cast<std::size_t>(digit)];
}

double PenDownLength(const DigitStrokes& strokes) {
  double length = 0;
  for (const Stroke& s : strokes)
    for (std::size_t i = 1; i < s.points.size(); ++i)
      length += (s.points[i] - s.points[i - 1]).norm();
  return length;
}

void StrokeBounds(const DigitStrokes& strokes, Eigen::Vector2d* lo, Eigen::Vector2d* hi) {
  Eigen::Vector2d l = Eigen::Vector2d::Constant(1e300), h = Eigen::Vector2d::Constant(-1e300);
  for (const Stroke& s : strokes)
    for (const Eigen::Vector2d& p : s.points) {
      l = l.cwiseMin(p);
      h = h.cwiseMax(p);
    }
  if (lo) *lo = l;
  if (hi) *hi = h;
}

}  // namespace hndp::trainer::writing
