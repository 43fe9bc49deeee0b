// MNIST-like digit images from pen strokes: white strokes on black, anti-
// aliased, the digit scaled to fit a box (20/28 of the image, as MNIST does)
// keeping its aspect ratio, then shifted so its centre of mass is the image
// centre. Used for the task's observation images (the digit the robot is asked
// to write), for the generator, and by the judge for the drawn path.
#pragma once

#include "hndp/trainer/writing/digit_strokes.h"

#include <opencv2/core.hpp>

namespace hndp::trainer::writing {

inline constexpr int kDigitImageSize = 100;  // the paper's writing input: 100 x 100

struct DigitImageOptions {
  int size = kDigitImageSize;         // output is size x size, CV_8UC1
  double box_fraction = 20.0 / 28.0;  // the digit (with its stroke) fits this fraction
  double stroke_width = 8.0;          // [px at `size`] pen width
  double intensity = 255.0;           // grey level of a fully covered pixel
  bool centre_of_mass = true;         // MNIST: centre by mass, not by bounding box
};

// Renders `strokes` (any units, y up) as described above. A stroke with a
// single point draws a dot. Empty input gives a black image.
cv::Mat RenderDigitImage(const DigitStrokes& strokes, const DigitImageOptions& options = {});

// Shifts `image` (CV_8UC1) by a sub-pixel translation so its centre of mass is
// the image centre; a black image is returned unchanged.
cv::Mat CentreByMass(const cv::Mat& image);

}  // namespace hndp::trainer::writing
