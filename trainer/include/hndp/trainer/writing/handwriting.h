// A handwriting generator: digit images that look like different people
// wrote them, for the writing task's held-out test images and for training
// the judge's recogniser. Deterministic by seed on every platform (own
// SplitMix64/xoshiro-style stream and own uniform/normal conversions; no
// std:: distributions, whose output is implementation-defined).
//
// Pipeline, in this order:
//  1. the digit's template strokes (unit box, y up);
//  2. stroke-space shape variation: a smooth random displacement field (sum of
//     low-frequency sine modes, "wobble"), then a random affine map about the
//     box centre: rotation, shear (slant) and anisotropic scale;
//  3. rendering with a random pen width (MNIST-like normalisation, see
//     digit_image.h);
//  4. image-space variation: scale and translation of the normalised digit,
//     elastic distortion (Simard et al. 2003: per-pixel uniform displacement
//     smoothed by a Gaussian of sigma, times alpha), optional blur, additive
//     Gaussian pixel noise.
#pragma once

#include "hndp/trainer/writing/digit_strokes.h"

#include <opencv2/core.hpp>

#include <cstdint>

namespace hndp::trainer::writing {

struct HandwritingParams {
  // Stroke space (box units / radians). Each drawn uniformly in [-x, x]
  // unless noted.
  double rotation = 0.20;                         // [rad] ~11.5 deg
  double shear = 0.30;                            // x += shear * (y - 0.5)
  double scale_x_min = 0.80, scale_x_max = 1.20;  // width relative to height
  double wobble = 0.030;  // amplitude of each of 3 sine modes per axis [box]
  // Rendering.
  double stroke_width_min = 6.0, stroke_width_max = 12.0;  // [px at 100]
  // Image space (pixels at the output size).
  double scale_min = 0.85, scale_max = 1.0;  // of the MNIST-normalised digit
  double translation = 3.0;                  // [px]
  double elastic_alpha = 120.0;              // [px] displacement scale
  double elastic_sigma = 12.0;               // [px] smoothing of the displacement field
  double blur_sigma_max = 1.0;               // [px] uniform in [0, max]; 0 disables
  double noise_sigma_max = 12.0;             // [grey levels] uniform in [0, max]
  int size = 100;
  // Chance that the writer uses another common form of the digit
  // (DigitVariant) instead of the demonstrator's; 0 draws nothing, so
  // streams without it keep their images.
  double variant_probability = 0;

  // All variation off: the template rendered as-is.
  static HandwritingParams None();
};

// The template of `digit` with the stroke-space variation of `params`
// applied (what the writer's pen traced). Same seed -> same strokes.
DigitStrokes HandwrittenStrokes(int digit, std::uint64_t seed,
                                const HandwritingParams& params = {});

// A CV_8UC1 image params.size x params.size of `digit` in someone's hand.
// Same (digit, seed, params) -> bit-identical image.
cv::Mat GenerateHandwrittenDigit(int digit, std::uint64_t seed,
                                 const HandwritingParams& params = {});

// The hands the global policy's trunk is pretrained on (kPolicyPretrain):
// the default variation, digits up to 1.5x as wide and pens of 5-14 px, and
// half the writers use another form of the digit. The held-out test writers
// and the judge's recogniser keep the defaults (scene extra.hands =
// "pretrain" asks the writing task for these).
HandwritingParams PolicyPretrainHandwriting();

// Seeds of the generator's disjoint streams: the recogniser trains on
// kTrainStream, its accuracy is measured on kValidationStream, the task's
// held-out test images come from kTestStream. Seed = StreamSeed(stream, i).
enum class HandwritingStream : std::uint64_t {
  kRecogniserTrain = 1,
  kRecogniserValidation = 2,
  kTaskTest = 3,
  kPolicyPretrain = 4,  // the global policy's trunk pretraining and extra observations
};
std::uint64_t StreamSeed(HandwritingStream stream, std::uint64_t index);

}  // namespace hndp::trainer::writing
