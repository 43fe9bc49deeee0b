// Conv weight packing (at load) and scratch sizing.
#include <cstring>

#include "kernels/kernels.h"
#include "kernels/winograd.h"

namespace hndp::kernels {

size_t PackedConvWeightsFloats(const ConvShape& s) noexcept {
  if (detail::UseWinograd(s)) return detail::WinogradWeightsFloats(s);
  const size_t blocks = (size_t(s.out_c) + kConvBlock - 1) / kConvBlock;
  return blocks * s.kernel_h * s.kernel_w * s.in_c * kConvBlock;
}

namespace {

// U = G g G^T for one (output, input) channel pair, in double, into
// [36][block][round16(in_c)][16].
void PackWinograd(const ConvShape& s, const float* ohwi, float* packed) {
  static constexpr double kG[6][5] = {{1.0 / 4, 0, 0, 0, 0},
                                      {-1.0 / 6, -1.0 / 6, -1.0 / 6, -1.0 / 6, -1.0 / 6},
                                      {-1.0 / 6, 1.0 / 6, -1.0 / 6, 1.0 / 6, -1.0 / 6},
                                      {1.0 / 24, 1.0 / 12, 1.0 / 6, 1.0 / 3, 2.0 / 3},
                                      {1.0 / 24, -1.0 / 12, 1.0 / 6, -1.0 / 3, 2.0 / 3},
                                      {0, 0, 0, 0, 1}};
  const int icp = detail::Round16(s.in_c), blocks = detail::Round16(s.out_c) / kConvBlock;
  std::memset(packed, 0, sizeof(float) * detail::WinogradWeightsFloats(s));
  for (int o = 0; o < s.out_c; ++o)
    for (int i = 0; i < s.in_c; ++i) {
      double gg[6][5] = {};  // G g
      for (int a = 0; a < 6; ++a)
        for (int kw = 0; kw < 5; ++kw)
          for (int kh = 0; kh < 5; ++kh)
            gg[a][kw] += kG[a][kh] * ohwi[((size_t(o) * 5 + kh) * 5 + kw) * s.in_c + i];
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) {
          double u = 0;  // (G g G^T)[a][b]
          for (int kw = 0; kw < 5; ++kw) u += gg[a][kw] * kG[b][kw];
          const size_t xi = size_t(a) * 6 + b;
          packed[((xi * blocks + o / kConvBlock) * icp + i) * kConvBlock + o % kConvBlock] =
              float(u);
        }
    }
}

}  // namespace

void PackConvWeights(const ConvShape& s, const float* ohwi, float* packed) noexcept {
  if (detail::UseWinograd(s)) return PackWinograd(s, ohwi, packed);
  const size_t run = size_t(s.kernel_h) * s.kernel_w * s.in_c;  // one output channel's weights
  std::memset(packed, 0, sizeof(float) * PackedConvWeightsFloats(s));
  for (int o = 0; o < s.out_c; ++o) {
    float* dst = packed + size_t(o / kConvBlock) * run * kConvBlock + o % kConvBlock;
    const float* src = ohwi + size_t(o) * run;
    for (size_t k = 0; k < run; ++k) dst[k * kConvBlock] = src[k];
  }
}

size_t ConvScratchFloats(const ConvShape& s) noexcept {
  const size_t padded = s.pad == 0 ? 0 : size_t(s.in_h + 2 * s.pad) * (s.in_w + 2 * s.pad) * s.in_c;
  return padded + (detail::UseWinograd(s) ? detail::WinogradScratchFloats(s) : 0);
}

double ConvExecutedFlops(const ConvShape& s) noexcept {
  const double icp = detail::Round16(s.in_c), ocp = detail::Round16(s.out_c);
  if (!detail::UseWinograd(s))
    return 2.0 * s.out_h() * s.out_w() * s.kernel_h * s.kernel_w * s.in_c * ocp;
  const double tiles = double((s.out_h() + 1) / 2) * ((s.out_w() + 1) / 2);
  // Per tile: 12 six-point input transforms (WinoBt, 24 operations each) per
  // input lane; 8 two-point output transforms (WinoAt, 9 each) + the bias per
  // output lane; the 36 GEMMs 2 * icp * ocp each.
  return tiles * (detail::kWinoPoints * 2.0 * icp * ocp + 12 * 24 * icp + (8 * 9 + 4) * ocp);
}

}  // namespace hndp::kernels
