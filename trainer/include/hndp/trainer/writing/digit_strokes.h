// Digit stroke templates for the writing task: how a person writes 0-9 with a
// marker, as pen-down strokes in a unit box.
//
// Coordinates: the unit box [0,1] x [0,1] on the writing surface, x to the
// writer's right, y up (as seen when facing the board). A digit is a list of
// strokes; between strokes the pen is lifted. Inside a stroke the pen stays
// down; `stops` marks the corners where the hand comes to rest before turning
// (the top of a 7, the corner of a 4), so an expert can time each smooth
// section separately instead of whipping through the corner.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace hndp::trainer::writing {

inline constexpr int kDigitCount = 10;

struct Stroke {
  // Pen-down polyline, resampled at (about) uniform arc length.
  std::vector<Eigen::Vector2d> points;
  // Interior indices into `points` where the pen stops (stays down) at a corner.
  // Strictly increasing, each in [1, points.size() - 2].
  std::vector<std::size_t> stops;
};

using DigitStrokes = std::vector<Stroke>;

// The template of `digit` (0..9); throws std::invalid_argument otherwise.
// Point spacing is about 0.005 of the box. The same object on every call.
const DigitStrokes& DigitTemplate(int digit);

// Other common forms of a digit, which the demonstrator does not write (a
// closed 4, a crossed 7, a two-loop 8, a 9 with a curled tail, a 1 with flag
// and foot...): form 0 is DigitTemplate, 1..DigitVariantCount-1 the others.
// The generator draws them for writers unlike the demonstrator
// (HandwritingParams::variant_probability). Throws std::invalid_argument.
int DigitVariantCount(int digit);
const DigitStrokes& DigitVariant(int digit, int variant);

// Total pen-down length [box units] and the axis-aligned bounds of all points.
double PenDownLength(const DigitStrokes& strokes);
void StrokeBounds(const DigitStrokes& strokes, Eigen::Vector2d* lo, Eigen::Vector2d* hi);

}  // namespace hndp::trainer::writing
