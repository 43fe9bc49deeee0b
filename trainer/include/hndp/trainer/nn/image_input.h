// Camera image -> network input, with the runtime's numerics (NETWORK.md):
// bilinear resize with half-pixel centres (cv::resize INTER_LINEAR on floats,
// no antialias; a no-op when the image already has the model's size), then per
// channel x = (p/255 - mean[c]) / std[c], HWC float. Gray = 1 channel, colour
// = 3 channels in RGB order (what the runtime and PNG reading use).
#ifndef HNDP_TRAINER_NN_IMAGE_INPUT_H_
#define HNDP_TRAINER_NN_IMAGE_INPUT_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hndp/trainer/nn/network_spec.h"

namespace hndp::trainer::nn {

// row_bytes 0 = tightly packed. Throws std::invalid_argument if the channel
// count differs from the spec's or the image is empty.
std::vector<float> PrepareImage(const uint8_t* data, int width, int height, int channels,
                                size_t row_bytes, const NetworkSpec& spec);

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_IMAGE_INPUT_H_
