// The one way the trainer and `hndp` read an image file: the bytes are
// checked before decoding (regular file, size and header dimensions under a
// ceiling, PNG chunks complete with good CRCs, JPEG ending in its EOI marker,
// BMP and PGM/PPM holding all their pixels), so a truncated or hostile image
// is one clear error naming the file, never a half-grey picture, an
// OpenCV/libpng warning or a 120 GB allocation (docs/FORMATS.md, "Images").
// TIFF and WebP are refused with a message saying so: no check of ours stands
// in front of their decoders.
#pragma once

#include <opencv2/core.hpp>

#include <stdexcept>
#include <string>
#include "hndp/io/error.h"
#include "hndp/model.h"

namespace hndp::trainer {

struct ImageFileError : hndp::InputError {
  using hndp::InputError::InputError;
};

inline constexpr int kMaxImageFileSide = hndp::kMaxImageSide;  // pixels, either side (8192)
inline constexpr long long kMaxImagePixels = 64LL << 20;       // 64 Mpixel
inline constexpr long long kMaxImageFileBytes = 256LL << 20;

struct ImageFileHeader {
  int width = 0, height = 0;
  int channels = 0;  // colour channels the file stores: 1 (gray) or 3 (colour); alpha not counted
};

// The header of a PNG/JPEG/BMP/PGM/PPM file, with every check above. Throws
// ImageFileError "path: ...".
ImageFileHeader CheckImageFile(const std::string& path);

// CheckImageFile, then decode with `imread_flags` (cv::IMREAD_COLOR gives
// BGR, as cv::imread). Throws ImageFileError "path: ...".
cv::Mat ReadImageFile(const std::string& path, int imread_flags);

}  // namespace hndp::trainer
