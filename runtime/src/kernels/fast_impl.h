// Fast kernels, written once with GCC vector extensions and compiled per ISA.
//
// Included by fast_<isa>.cpp only, each compiled with its own -m flags and
// defining before inclusion:
//   HNDP_KERNELS_ISA          the Isa enumerator of this translation unit
//   HNDP_KERNELS_TABLE        name of the KernelSet accessor to define
//   HNDP_CONV_PIXELS_1/2      output pixels per register tile for 1 / 2
//                             blocks of 16 output channels
// Everything here has internal linkage (anonymous namespace) so that no code
// compiled with wider instructions leaks into other translation units; only
// the accessor is exported. Use no inline function of the standard library
// (its out-of-line copy has external linkage): builtins only.
//
// The vector type is 16 floats: one zmm on AVX-512, split by the compiler
// into 2 ymm (AVX2), 4 xmm (SSE2) or 4 NEON q registers. Multiply-adds are
// contracted to FMA (-ffp-contract=fast on these files).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "kernels/kernels.h"
#include "kernels/resize_geometry.h"
#include "kernels/winograd.h"

namespace hndp::kernels::detail {
namespace {

typedef float V __attribute__((vector_size(64)));
typedef int32_t VI __attribute__((vector_size(64)));
constexpr int kL = 16;  // lanes of V
static_assert(kL == kConvBlock, "a packed conv block is one vector");

inline V Load(const float* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void Store(float* p, V v) { std::memcpy(p, &v, sizeof v); }
// x - 0 (not x + 0) folds to a plain broadcast, even as an FMA memory operand.
inline V Splat(float x) { return x - V{}; }
inline V Max(V a, V b) { return a > b ? a : b; }

// ---- conv2d -----------------------------------------------------------------------
// Direct convolution over HWC with the packed weights [block][kh][kw][ic][16].
// A register tile is P consecutive output pixels of one row times NB blocks of
// 16 output channels (P*NB accumulators). Because the input is HWC and pad was
// removed beforehand, for a fixed kernel row kh the reduction over (kw, ic) is
// one contiguous run of kw*in_c floats starting at each pixel's first input,
// and the packed weights of that kernel row are contiguous as well.
struct ConvGeometry {
  const float* in;  // unpadded (or padded copy) input
  size_t in_row;    // floats between input rows
  size_t px_step;   // floats between the inputs of neighbouring output pixels
  int kernel_h;
  int run;            // kernel_w * in_c
  size_t block_step;  // floats between packed weight blocks
  int out_c;
  int stride;
};

template <int P, int NB>
inline void ConvTile(const ConvGeometry& g, int oh, int ow, int block, const float* packed,
                     const float* bias, bool relu, float* out_px) {
  V acc[P][NB];
  for (int b = 0; b < NB; ++b) {
    const int o0 = (block + b) * kL;
    V bv = V{};
    if (bias) {
      if (o0 + kL <= g.out_c) {
        bv = Load(bias + o0);
      } else {
        for (int l = 0; o0 + l < g.out_c; ++l) bv[l] = bias[o0 + l];
      }
    }
#pragma GCC unroll 32
    for (int p = 0; p < P; ++p) acc[p][b] = bv;
  }
  const float* x0 = g.in + size_t(oh) * g.stride * g.in_row + size_t(ow) * g.px_step;
  const float* w0 = packed + size_t(block) * g.block_step;
  for (int kh = 0; kh < g.kernel_h; ++kh) {
    const float* x = x0 + kh * g.in_row;
    const float* w = w0 + size_t(kh) * g.run * kL;
    for (int r = 0; r < g.run; ++r) {
      V wv[NB];
#pragma GCC unroll 8
      for (int b = 0; b < NB; ++b) wv[b] = Load(w + b * g.block_step + size_t(r) * kL);
#pragma GCC unroll 32
      for (int p = 0; p < P; ++p) {
        const V xv = Splat(x[p * g.px_step + r]);
#pragma GCC unroll 8
        for (int b = 0; b < NB; ++b) acc[p][b] += xv * wv[b];
      }
    }
  }
#pragma GCC unroll 32
  for (int p = 0; p < P; ++p) {
    float* o = out_px + size_t(p) * g.out_c;
#pragma GCC unroll 8
    for (int b = 0; b < NB; ++b) {
      V v = relu ? Max(acc[p][b], V{}) : acc[p][b];
      const int o0 = (block + b) * kL;
      if (o0 + kL <= g.out_c) {
        Store(o + o0, v);
      } else {
        for (int l = 0; o0 + l < g.out_c; ++l) o[o0 + l] = v[l];
      }
    }
  }
}

// Remainder tiles: one instantiation per pixel count below P.
template <int NB, int P>
inline void ConvTileN(int n, const ConvGeometry& g, int oh, int ow, int block, const float* packed,
                      const float* bias, bool relu, float* out_px) {
  if constexpr (P > 0) {
    if (n == P) return ConvTile<P, NB>(g, oh, ow, block, packed, bias, relu, out_px);
    return ConvTileN<NB, P - 1>(n, g, oh, ow, block, packed, bias, relu, out_px);
  }
}

template <int NB, int P>
void ConvBlocks(const ConvGeometry& g, int out_h, int out_w, int block, const float* packed,
                const float* bias, bool relu, float* out) {
  // Split each row into tiles of nearly equal width (e.g. 105 = 7 x 13 + 14)
  // rather than full tiles plus one thin remainder, which runs at low FMA
  // utilisation.
  const int tiles = (out_w + P - 1) / P;
  const int narrow = out_w / tiles, wide_tiles = out_w % tiles;
  for (int oh = 0; oh < out_h; ++oh) {
    float* out_row = out + size_t(oh) * out_w * g.out_c;
    int ow = 0;
    for (int t = 0; t < tiles; ++t) {
      const int n = narrow + (t < wide_tiles ? 1 : 0);
      float* o = out_row + size_t(ow) * g.out_c;
      if (n == P)
        ConvTile<P, NB>(g, oh, ow, block, packed, bias, relu, o);
      else
        ConvTileN<NB, P - 1>(n, g, oh, ow, block, packed, bias, relu, o);
      ow += n;
    }
  }
}

// ---- Winograd F(2x2, 5x5) (winograd.h) ----------------------------------------------
// B^T of the points 0, 1, -1, 2, -2, inf applied to d[0], d[k], ..., d[5k].
inline void WinoBt(const V* d, int k, V* o, int ko) {
  const V d0 = d[0], d1 = d[k], d2 = d[2 * k], d3 = d[3 * k], d4 = d[4 * k], d5 = d[5 * k];
  o[0] = 4.0f * d0 - 5.0f * d2 + d4;
  o[ko] = d3 + d4 - 4.0f * (d1 + d2);
  o[2 * ko] = 4.0f * (d1 - d2) - d3 + d4;
  o[3 * ko] = 2.0f * (d3 - d1) - d2 + d4;
  o[4 * ko] = 2.0f * (d1 - d3) - d2 + d4;
  o[5 * ko] = 4.0f * d1 - 5.0f * d3 + d5;
}
// A^T: the two outputs of a 6-point transform.
inline void WinoAt(const V* m, int k, V* y0, V* y1) {
  const V m1 = m[k], m2 = m[2 * k], m3 = m[3 * k], m4 = m[4 * k];
  *y0 = m[0] + m1 + m2 + m3 + m4;
  *y1 = m1 - m2 + 2.0f * (m3 - m4) + m[5 * k];
}

// One chunk of n tiles of tile row ty: input transform into V [36][n][icp],
// 36 GEMMs into M [36][n][ocp], output transform into out.
template <int P>
void WinogradChunk(const ConvShape& s, const float* in, int ty, int tx0, int n, const float* u,
                   const float* bias, bool relu, float* v_buf, float* m_buf, float* out) {
  const int icp = Round16(s.in_c), ocp = Round16(s.out_c), blocks = ocp / kL;
  const int out_h = s.in_h - 4, out_w = s.in_w - 4;
  for (int t = 0; t < n; ++t) {
    const int y0 = 2 * ty, x0 = 2 * (tx0 + t);
    const bool inside = y0 + kWinoTile <= s.in_h && x0 + kWinoTile <= s.in_w;
    for (int c0 = 0; c0 < icp; c0 += kL) {
      const int lanes = s.in_c - c0 < kL ? s.in_c - c0 : kL;
      // Rows first (d B), straight from the input, then columns (B^T .).
      V r[kWinoPoints];
      for (int i = 0; i < kWinoTile; ++i) {
        V d[kWinoTile];
        const float* p = in + (size_t(y0 + i) * s.in_w + x0) * s.in_c + c0;
        if (inside && lanes == kL) {
          for (int j = 0; j < kWinoTile; ++j) d[j] = Load(p + j * s.in_c);
        } else {
          for (int j = 0; j < kWinoTile; ++j) {
            d[j] = V{};
            if (y0 + i < s.in_h && x0 + j < s.in_w)  // beyond: the zero of an odd size
              for (int l = 0; l < lanes; ++l) d[j][l] = p[j * s.in_c + l];
          }
        }
        WinoBt(d, 1, r + i * kWinoTile, 1);
      }
      float* v = v_buf + size_t(t) * icp + c0;
      const size_t v_step = size_t(n) * icp;  // between transform points
      for (int b = 0; b < kWinoTile; ++b) {
        V col[kWinoTile];
        WinoBt(r + b, kWinoTile, col, 1);
        for (int a = 0; a < kWinoTile; ++a) Store(v + (a * kWinoTile + b) * v_step, col[a]);
      }
    }
  }
  ConvGeometry g{nullptr, 0, size_t(icp), 1, icp, size_t(icp) * kL, ocp, 1};
  for (int xi = 0; xi < kWinoPoints; ++xi) {
    g.in = v_buf + size_t(xi) * n * icp;
    const float* w = u + size_t(xi) * blocks * icp * kL;
    float* m = m_buf + size_t(xi) * n * ocp;
    int b = 0;
    for (; b + 2 <= blocks; b += 2) ConvTileN<2, P>(n, g, 0, 0, b, w, nullptr, false, m);
    if (b < blocks) ConvTileN<1, P>(n, g, 0, 0, b, w, nullptr, false, m);
  }
  for (int t = 0; t < n; ++t) {
    const int y0 = 2 * ty, x0 = 2 * (tx0 + t);
    for (int b = 0; b < blocks; ++b) {
      const int o0 = b * kL;
      V m[kWinoPoints];
      for (int xi = 0; xi < kWinoPoints; ++xi)
        m[xi] = Load(m_buf + (size_t(xi) * n + t) * ocp + o0);
      V row[2][kWinoTile];
      for (int j = 0; j < kWinoTile; ++j) WinoAt(m + j, kWinoTile, &row[0][j], &row[1][j]);
      V bv = V{};
      if (bias) {
        if (o0 + kL <= s.out_c)
          bv = Load(bias + o0);
        else
          for (int l = 0; o0 + l < s.out_c; ++l) bv[l] = bias[o0 + l];
      }
      for (int a = 0; a < 2; ++a) {
        if (y0 + a >= out_h) break;
        V y[2];
        WinoAt(row[a], 1, &y[0], &y[1]);
        for (int c = 0; c < 2; ++c) {
          if (x0 + c >= out_w) break;
          V r = y[c] + bv;
          if (relu) r = Max(r, V{});
          float* o = out + (size_t(y0 + a) * out_w + x0 + c) * s.out_c + o0;
          if (o0 + kL <= s.out_c)
            Store(o, r);
          else
            for (int l = 0; o0 + l < s.out_c; ++l) o[l] = r[l];
        }
      }
    }
  }
}

// s: the shape of the (already padded) input, pad 0.
void ConvWinograd(const ConvShape& s, const float* in, const float* u, const float* bias, bool relu,
                  float* v_buf, float* m_buf, float* out) {
  constexpr int P = HNDP_CONV_PIXELS_2 < kWinoMaxTiles ? HNDP_CONV_PIXELS_2 : kWinoMaxTiles;
  const int tiles_h = (s.out_h() + 1) / 2, tiles_w = (s.out_w() + 1) / 2;
  const int chunks = (tiles_w + P - 1) / P;
  const int narrow = tiles_w / chunks, wide = tiles_w % chunks;
  for (int ty = 0; ty < tiles_h; ++ty) {
    int tx = 0;
    for (int c = 0; c < chunks; ++c) {
      const int n = narrow + (c < wide ? 1 : 0);
      WinogradChunk<P>(s, in, ty, tx, n, u, bias, relu, v_buf, m_buf, out);
      tx += n;
    }
  }
}

void Conv2d(const ConvShape& s, const float* in, const float* packed, const float* bias, bool relu,
            float* scratch, float* out) noexcept {
  int in_h = s.in_h, in_w = s.in_w;
  if (s.pad > 0) {
    // Copy into a zero-bordered image so that the tiles need no bounds checks.
    in_h += 2 * s.pad;
    in_w += 2 * s.pad;
    std::memset(scratch, 0, sizeof(float) * size_t(in_h) * in_w * s.in_c);
    for (int y = 0; y < s.in_h; ++y)
      std::memcpy(scratch + (size_t(y + s.pad) * in_w + s.pad) * s.in_c,
                  in + size_t(y) * s.in_w * s.in_c, sizeof(float) * size_t(s.in_w) * s.in_c);
    in = scratch;
    scratch += size_t(in_h) * in_w * s.in_c;
  }
  if (UseWinograd(s)) {
    const ConvShape padded{in_h, in_w, s.in_c, s.out_c, 5, 5, 1, 0};
    float* v_buf = scratch;
    float* m_buf = v_buf + size_t(kWinoPoints) * kWinoMaxTiles * Round16(s.in_c);
    return ConvWinograd(padded, in, packed, bias, relu, v_buf, m_buf, out);
  }
  const ConvGeometry g{in,
                       size_t(in_w) * s.in_c,
                       size_t(s.stride) * s.in_c,
                       s.kernel_h,
                       s.kernel_w * s.in_c,
                       size_t(s.kernel_h) * s.kernel_w * s.in_c * kL,
                       s.out_c,
                       s.stride};
  const int blocks = (s.out_c + kL - 1) / kL;
  int block = 0;
  for (; block + 2 <= blocks; block += 2)
    ConvBlocks<2, HNDP_CONV_PIXELS_2>(g, s.out_h(), s.out_w(), block, packed, bias, relu, out);
  if (block < blocks)
    ConvBlocks<1, HNDP_CONV_PIXELS_1>(g, s.out_h(), s.out_w(), block, packed, bias, relu, out);
}

// ---- dense ------------------------------------------------------------------------
void Dense(int in_n, int out_n, const float* x, const float* w, const float* b, bool relu,
           float* y) noexcept {
  for (int o = 0; o < out_n; ++o) {
    const float* wr = w + size_t(o) * in_n;
    V acc = V{};
    int i = 0;
    for (; i + kL <= in_n; i += kL) acc += Load(wr + i) * Load(x + i);
    float sum = b ? b[o] : 0.0f;
    for (int l = 0; l < kL; ++l) sum += acc[l];
    for (; i < in_n; ++i) sum += wr[i] * x[i];
    y[o] = relu && sum < 0.0f ? 0.0f : sum;
  }
}

// ---- spatial softmax ----------------------------------------------------------------
// exp for x <= 0 (arguments are shifted by the maximum): Cody-Waite reduction
// x = n ln2 + r, |r| <= ln2/2, degree-6 polynomial for e^r, 2^n via the
// exponent bits; results below ~1e-38 flush to 0. Max relative error ~2 ulp.
inline V ExpNonPositive(V x) {
  const V kLog2e = Splat(1.44269504088896341f);
  const V kLn2Hi = Splat(0.693359375f), kLn2Lo = Splat(-2.12194440e-4f);
  const V y = x * kLog2e + 0.5f;
  VI n = __builtin_convertvector(y, VI);     // truncates toward zero ...
  n += (__builtin_convertvector(n, V) > y);  // ... so fix to floor (true is -1)
  const V nf = __builtin_convertvector(n, V);
  V r = x - nf * kLn2Hi;
  r = r - nf * kLn2Lo;
  V p = Splat(1.9875691500e-4f);
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  p = p * (r * r) + r + 1.0f;
  const VI bits = (n + 127) << 23;
  V scale;
  std::memcpy(&scale, &bits, sizeof scale);
  V e = p * scale;
  return x < -87.0f ? V{} : e;
}

void SpatialSoftmax(int h, int w, int c, float temperature, const float* in, float* out) noexcept {
  const size_t n = size_t(h) * w;
  // x * (1/t) instead of x / t: within 1 ulp, and no division per element.
  const float inv_t = 1.0f / temperature;
  // Channels in groups of 16 lanes; the order of the sums over pixels is the
  // reference's, only exp() differs.
  for (int c0 = 0; c0 < c; c0 += kL) {
    const int lanes = c - c0 < kL ? c - c0 : kL;
    auto load = [&](size_t i) {
      const float* p = in + i * c + c0;
      if (lanes == kL) return Load(p);
      V v = V{};
      for (int l = 0; l < lanes; ++l) v[l] = p[l];
      return v;
    };
    V peak = Splat(-__builtin_inff());
    for (size_t i = 0; i < n; ++i) peak = Max(peak, load(i) * inv_t);
    V sum = V{}, sum_x = V{}, sum_y = V{};
    for (int yy = 0; yy < h; ++yy) {
      const float pos_y = h > 1 ? -1.0f + 2.0f * float(yy) / float(h - 1) : 0.0f;
      for (int xx = 0; xx < w; ++xx) {
        const float pos_x = w > 1 ? -1.0f + 2.0f * float(xx) / float(w - 1) : 0.0f;
        const V e = ExpNonPositive(load(size_t(yy) * w + xx) * inv_t - peak);
        sum += e;
        sum_x += e * pos_x;
        sum_y += e * pos_y;
      }
    }
    const V ex = sum_x / sum, ey = sum_y / sum;
    for (int l = 0; l < lanes; ++l) {
      out[c0 + l] = ex[l];
      out[c + c0 + l] = ey[l];
    }
  }
}

// ---- resize + normalise ---------------------------------------------------------------
// Same arithmetic as the reference; the column taps are computed once per
// chunk of columns (on the stack) instead of once per pixel.
struct ColumnTap {
  int a, b;  // byte offsets of the two source pixels in a row
  float f;
};

template <int kCh>
inline void ResizeColumns(const ColumnTap* taps, int n, const uint8_t* row0, const uint8_t* row1,
                          float fy, const float* scale, const float* offset, float* d) {
  for (int i = 0; i < n; ++i) {
    const ColumnTap& t = taps[i];
#pragma GCC unroll 4
    for (int c = 0; c < kCh; ++c) {
      const float top = float(row0[t.a + c]) * (1.0f - t.f) + float(row0[t.b + c]) * t.f;
      const float bottom = float(row1[t.a + c]) * (1.0f - t.f) + float(row1[t.b + c]) * t.f;
      const float p = top * (1.0f - fy) + bottom * fy;
      d[i * kCh + c] = p * scale[c] - offset[c];
    }
  }
}

void ResizeNormalize(const ImageU8& src, int dst_w, int dst_h, const float* mean,
                     const float* std_dev, float* dst) noexcept {
  const int ch_n = src.channels;
  if (ch_n < 1 || ch_n > 4) return;  // gray, RGB (or RGBA); validated at load
  float scale[4], offset[4];
  for (int c = 0; c < ch_n; ++c) {
    scale[c] = 1.0f / (255.0f * std_dev[c]);
    offset[c] = mean[c] / std_dev[c];
  }
  constexpr int kChunk = 256;
  ColumnTap taps[kChunk];
  for (int x0 = 0; x0 < dst_w; x0 += kChunk) {
    const int n = dst_w - x0 < kChunk ? dst_w - x0 : kChunk;
    for (int i = 0; i < n; ++i) {
      const Tap t = ResizeTap(x0 + i, src.width, dst_w);
      taps[i] = ColumnTap{t.i0 * ch_n, t.i1 * ch_n, t.f};
    }
    for (int dy = 0; dy < dst_h; ++dy) {
      const Tap ty = ResizeTap(dy, src.height, dst_h);
      const uint8_t* row0 = src.data + size_t(ty.i0) * src.row_bytes;
      const uint8_t* row1 = src.data + size_t(ty.i1) * src.row_bytes;
      float* d = dst + (size_t(dy) * dst_w + x0) * ch_n;
      switch (ch_n) {
        case 1:
          ResizeColumns<1>(taps, n, row0, row1, ty.f, scale, offset, d);
          break;
        case 3:
          ResizeColumns<3>(taps, n, row0, row1, ty.f, scale, offset, d);
          break;
        case 2:
          ResizeColumns<2>(taps, n, row0, row1, ty.f, scale, offset, d);
          break;
        default:
          ResizeColumns<4>(taps, n, row0, row1, ty.f, scale, offset, d);
          break;
      }
    }
  }
}

void Relu(float* x, size_t n) noexcept {
  size_t i = 0;
  for (; i + kL <= n; i += kL) Store(x + i, Max(Load(x + i), V{}));
  for (; i < n; ++i) x[i] = x[i] < 0.0f ? 0.0f : x[i];
}

}  // namespace

const KernelSet& HNDP_KERNELS_TABLE() noexcept {
  static constexpr KernelSet kSet{HNDP_KERNELS_ISA, Conv2d,          Dense,
                                  SpatialSoftmax,   ResizeNormalize, Relu};
  return kSet;
}

}  // namespace hndp::kernels::detail
