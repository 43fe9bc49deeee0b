// Winograd F(2x2, 5x5) for 5x5 stride-1 convolutions (conv2, conv3 of the
// default net: 82 % of its FLOPs). A 2x2 output tile is computed from a 6x6
// input tile with 36 multiplies per (input, output channel) instead of 100:
//   Y = A^T [ (G g G^T) .* (B^T d B) ] A
// with the interpolation points 0, 1, -1, 2, -2, inf. The weight transform
// U = G g G^T is done at load (PackConvWeights); per inference the input
// transform V = B^T d B, 36 small GEMMs (tiles x in_c) * (in_c x out_c) with
// the direct conv's register tiles, and the output transform.
// Float error ~1e-6 of sum |w x| (vs ~1e-7 for direct), well inside the 1e-5
// the tests demand of every fast kernel.
#pragma once

#include "kernels/kernels.h"

namespace hndp::kernels::detail {
// Internal linkage: also compiled into the ISA-specific translation units.
namespace {

constexpr int kWinoTile = 6;  // input tile; 2x2 outputs
constexpr int kWinoPoints = kWinoTile * kWinoTile;
// Most tiles one GEMM register tile holds (the AVX-512 pixel count); sizes
// the scratch identically for every ISA.
constexpr int kWinoMaxTiles = 14;

inline bool UseWinograd(const ConvShape& s) {
  return s.kernel_h == 5 && s.kernel_w == 5 && s.stride == 1;
}
inline int Round16(int n) { return (n + kConvBlock - 1) / kConvBlock * kConvBlock; }

// Packed Winograd weights: [36][ceil(out_c/16)][round16(in_c)][16].
inline size_t WinogradWeightsFloats(const ConvShape& s) {
  return size_t(kWinoPoints) * Round16(s.out_c) * Round16(s.in_c);
}
// Scratch: V [36][tiles][round16(in_c)] and M [36][tiles][round16(out_c)].
inline size_t WinogradScratchFloats(const ConvShape& s) {
  return size_t(kWinoPoints) * kWinoMaxTiles * (Round16(s.in_c) + Round16(s.out_c));
}

}  // namespace
}  // namespace hndp::kernels::detail
