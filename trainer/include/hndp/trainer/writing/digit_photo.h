// A digit image from outside the simulator (a photo of the whiteboard or of
// paper, a scan, an MNIST PNG) turned into the writing task's observation:
// the format every writing model was trained on (docs/WRITING.md, Images).
//
//   grey -> ink made white on black (the border decides which side is paper)
//   -> background subtracted, contrast stretched -> cropped to the ink, fitted
//   into the 20/28 box keeping the aspect ratio -> strokes thinner than the
//   training pen thickened -> centred by mass.
//
// The robot's camera pipeline must hand the runtime the same image; this is
// the reference for it.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hndp/trainer/writing/digit_image.h"

namespace hndp::trainer::writing {

// `image`: CV_8U or CV_16U, 1 (grey), 3 (BGR, as cv::imread gives) or 4
// (BGRA; transparent counts as white paper) channels, at least 8 x 8. Returns CV_8UC1 size x size.
// Throws std::invalid_argument saying why when there is no digit to see (blank or flat image).
cv::Mat DigitObservationFromImage(const cv::Mat& image, int size = kDigitImageSize);

// Reads `path` (any format OpenCV reads) and converts it as above. Throws
// std::runtime_error starting with the path.
cv::Mat LoadDigitObservation(const std::string& path, int size = kDigitImageSize);

// Pen width of a white-on-black digit image in pixels, estimated as
// 2 x ink area / ink perimeter (exact for a long uniform stroke).
double EstimatePenWidth(const cv::Mat& image);

// A folder of digit images, labelled by name: DIR/<digit>/<any>.png (an
// image-folder export) or DIR/<digit>_<any>.png (also '-' or '.' after the
// digit). Formats: png, jpg/jpeg, bmp, pgm/ppm; other files are ignored.
// Sorted by path. Throws std::runtime_error naming the file for an image
// whose digit the name does not tell, a TIFF or WebP file (not read, see
// image_file.h), an image that resolves outside `dir` (a symlink), and for a
// folder without any image or over the ceilings below, checked while listing.
struct DigitImageFile {
  std::string path;      // as found under the folder
  std::string relative;  // "3/a.png", "7_b.jpg"
  int digit = 0;
};
inline constexpr int kMaxDigitImages = 100000;                // MNIST's 70 000 fit
inline constexpr long long kMaxDigitFolderEntries = 1000000;  // files and folders walked
std::vector<DigitImageFile> ListDigitImages(const std::string& dir);

}  // namespace hndp::trainer::writing
