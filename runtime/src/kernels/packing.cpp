// Conv weight packing (at load) and scratch sizing.
#include <cstring>

#include "kernels/kernels.h"

namespace hndp::kernels {

size_t PackedConvWeightsFloats(const ConvShape& s) noexcept {
  const size_t blocks = (size_t(s.out_c) + kConvBlock - 1) / kConvBlock;
  return blocks * s.kernel_h * s.kernel_w * s.in_c * kConvBlock;
}

void PackConvWeights(const ConvShape& s, const float* ohwi, float* packed) noexcept {
  const size_t run = size_t(s.kernel_h) * s.kernel_w * s.in_c;  // one output channel's weights
  std::memset(packed, 0, sizeof(float) * PackedConvWeightsFloats(s));
  for (int o = 0; o < s.out_c; ++o) {
    float* dst = packed + size_t(o / kConvBlock) * run * kConvBlock + o % kConvBlock;
    const float* src = ohwi + size_t(o) * run;
    for (size_t k = 0; k < run; ++k) dst[k * kConvBlock] = src[k];
  }
}

size_t ConvScratchFloats(const ConvShape& s) noexcept {
  if (s.pad == 0) return 0;
  return size_t(s.in_h + 2 * s.pad) * (s.in_w + 2 * s.pad) * s.in_c;
}

}  // namespace hndp::kernels
