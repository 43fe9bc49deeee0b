// Photographed digits in a hand the writing models never learn from: OpenCV's
// eight Hershey fonts (upright and italic: serifed 1s, curled 9s, open 4s,
// script), dark ink of a random pen on grey paper, off-centre, rotated,
// blurred and noisy. `hndp sim digit-photos` writes a labelled folder of them
// for `hndp eval --task write --images` (docs/WRITING.md, "Outside images").
// Nothing in training draws from these glyphs, so the score on them says how
// a model does on handwriting unlike the generator's.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace hndp::trainer::writing {

inline constexpr int kFontStyles = 16;  // 8 Hershey fonts x {upright, italic}

// "simplex", "simplex-it", ... for style 0..kFontStyles-1.
std::string FontStyleName(int style);

// A 320 x 240 grey photo (CV_8UC1) of `digit` in font `style`; every nuisance
// drawn from `seed` (deterministic on one build).
cv::Mat FontDigitPhoto(int digit, int style, std::uint64_t seed);

}  // namespace hndp::trainer::writing
