#include "hndp/trainer/nn/conv2d.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "hndp/trainer/nn/gemm.h"

namespace hndp::trainer::nn {

template <typename S>
Conv2d<S>::Conv2d(const Conv2dShape& s) : shape_(s) {
  if (s.in_h <= 0 || s.in_w <= 0 || s.in_c <= 0 || s.out_c <= 0 || s.kernel <= 0 || s.stride <= 0 ||
      s.pad < 0 || s.out_h() <= 0 || s.out_w() <= 0) {
    throw std::invalid_argument("conv2d: invalid shape " + std::to_string(s.in_h) + "x" +
                                std::to_string(s.in_w) + "x" + std::to_string(s.in_c) + " kernel " +
                                std::to_string(s.kernel) + " stride " + std::to_string(s.stride) +
                                " pad " + std::to_string(s.pad));
  }
  // Keep one im2col block around 1 MiB so it stays in L2 between the copy and the GEMM.
  const int bytes_per_row = s.patch() * static_cast<int>(sizeof(S));
  block_rows_ = std::clamp((1 << 20) / std::max(bytes_per_row, 1), 16, 1024);
}

template <typename S>
void Conv2d<S>::Im2Col(const S* in, int row0, int rows, S* col) const {
  const Conv2dShape& s = shape_;
  const int ow = s.out_w(), k = s.kernel, c = s.in_c, run = k * c;
  for (int r = 0; r < rows; ++r) {
    const int p = row0 + r, oy = p / ow, ox = p % ow;
    S* dst = col + static_cast<long>(r) * s.patch();
    const int iy0 = oy * s.stride - s.pad, ix0 = ox * s.stride - s.pad;
    const bool inside = iy0 >= 0 && ix0 >= 0 && iy0 + k <= s.in_h && ix0 + k <= s.in_w;
    for (int ky = 0; ky < k; ++ky) {
      const int iy = iy0 + ky;
      S* row = dst + ky * run;
      if (inside) {
        std::memcpy(row, in + (static_cast<long>(iy) * s.in_w + ix0) * c, sizeof(S) * run);
        continue;
      }
      for (int kx = 0; kx < k; ++kx) {
        const int ix = ix0 + kx;
        if (iy < 0 || iy >= s.in_h || ix < 0 || ix >= s.in_w) {
          std::fill(row + kx * c, row + (kx + 1) * c, S(0));
        } else {
          std::memcpy(row + kx * c, in + (static_cast<long>(iy) * s.in_w + ix) * c, sizeof(S) * c);
        }
      }
    }
  }
}

template <typename S>
void Conv2d<S>::Col2ImAdd(const S* col, int row0, int rows, S* din) const {
  const Conv2dShape& s = shape_;
  const int ow = s.out_w(), k = s.kernel, c = s.in_c;
  for (int r = 0; r < rows; ++r) {
    const int p = row0 + r, oy = p / ow, ox = p % ow;
    const S* src = col + static_cast<long>(r) * s.patch();
    const int iy0 = oy * s.stride - s.pad, ix0 = ox * s.stride - s.pad;
    for (int ky = 0; ky < k; ++ky) {
      const int iy = iy0 + ky;
      if (iy < 0 || iy >= s.in_h) continue;
      for (int kx = 0; kx < k; ++kx) {
        const int ix = ix0 + kx;
        if (ix < 0 || ix >= s.in_w) continue;
        S* dst = din + (static_cast<long>(iy) * s.in_w + ix) * c;
        const S* from = src + (ky * k + kx) * c;
        for (int i = 0; i < c; ++i) dst[i] += from[i];
      }
    }
  }
}

template <typename S>
void Conv2d<S>::Forward(const S* params, const S* in, S* out, std::vector<S>& scratch) const {
  const Conv2dShape& s = shape_;
  const int positions = s.out_h() * s.out_w(), patch = s.patch();
  const S* weights = params;
  const S* bias = params + s.weight_count();
  scratch.resize(static_cast<size_t>(block_rows_) * patch);
  for (int row0 = 0; row0 < positions; row0 += block_rows_) {
    const int rows = std::min(block_rows_, positions - row0);
    S* o = out + static_cast<long>(row0) * s.out_c;
    for (int r = 0; r < rows; ++r) std::memcpy(o + r * s.out_c, bias, sizeof(S) * s.out_c);
    Im2Col(in, row0, rows, scratch.data());
    // out[rows x O] += col[rows x patch] * W^T, W is O x patch.
    Gemm<S>(Op::kNone, Op::kTranspose, rows, s.out_c, patch, S(1), scratch.data(), patch, weights,
            patch, S(1), o, s.out_c);
  }
}

template <typename S>
void Conv2d<S>::Backward(const S* params, const S* in, const S* dout, S* din, S* dparams,
                         std::vector<S>& scratch) const {
  const Conv2dShape& s = shape_;
  const int positions = s.out_h() * s.out_w(), patch = s.patch();
  const S* weights = params;
  S* dweights = dparams;
  S* dbias = dparams + s.weight_count();
  const size_t block = static_cast<size_t>(block_rows_) * patch;
  scratch.resize(din ? 2 * block : block);
  S* col = scratch.data();
  S* dcol = col + block;
  if (din) std::fill(din, din + s.in_size(), S(0));
  for (int row0 = 0; row0 < positions; row0 += block_rows_) {
    const int rows = std::min(block_rows_, positions - row0);
    const S* g = dout + static_cast<long>(row0) * s.out_c;
    for (int r = 0; r < rows; ++r)
      for (int o = 0; o < s.out_c; ++o) dbias[o] += g[r * s.out_c + o];
    Im2Col(in, row0, rows, col);
    // dW[O x patch] += g^T[O x rows] * col[rows x patch]
    Gemm<S>(Op::kTranspose, Op::kNone, s.out_c, patch, rows, S(1), g, s.out_c, col, patch, S(1),
            dweights, patch);
    if (din) {
      // dcol[rows x patch] = g[rows x O] * W[O x patch]
      Gemm<S>(Op::kNone, Op::kNone, rows, patch, s.out_c, S(1), g, s.out_c, weights, patch, S(0),
              dcol, patch);
      Col2ImAdd(dcol, row0, rows, din);
    }
  }
}

template class Conv2d<float>;
template class Conv2d<double>;

}  // namespace hndp::trainer::nn
