#include "hndp/trainer/nn/conv2d.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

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

namespace {

// The patch rows [row0, row0 + rows) of `in` as runs: put(r, j, src, len)
// writes `len` values of patch row r from column j (src null: zeros, the
// padding). A row inside the image is `kernel` runs of kernel * in_c values.
template <typename S, typename Put>
void PatchRuns(const Conv2dShape& s, const S* in, int row0, int rows, Put&& put) {
  const int ow = s.out_w(), k = s.kernel, c = s.in_c, run = k * c;
  for (int r = 0; r < rows; ++r) {
    const int p = row0 + r, oy = p / ow, ox = p % ow;
    const int iy0 = oy * s.stride - s.pad, ix0 = ox * s.stride - s.pad;
    const bool inside = iy0 >= 0 && ix0 >= 0 && iy0 + k <= s.in_h && ix0 + k <= s.in_w;
    for (int ky = 0; ky < k; ++ky) {
      const int iy = iy0 + ky;
      if (inside) {
        put(r, ky * run, in + (static_cast<long>(iy) * s.in_w + ix0) * c, run);
        continue;
      }
      for (int kx = 0; kx < k; ++kx) {
        const int ix = ix0 + kx;
        const bool pad = iy < 0 || iy >= s.in_h || ix < 0 || ix >= s.in_w;
        put(r, ky * run + kx * c, pad ? nullptr : in + (static_cast<long>(iy) * s.in_w + ix) * c,
            c);
      }
    }
  }
}

template <typename S>
void CopyOrZero(S* dst, const S* src, int len) {
  if (src)
    std::memcpy(dst, src, sizeof(S) * len);
  else
    std::fill(dst, dst + len, S(0));
}

// The weight gradient's im2col block written straight into the float
// kernel's packed layout `l` (gemm.h) at the first 64-byte boundary of `buf`.
// Where a panel of row p starts is the same for every row of its k block, so
// it is looked up once per block (GemmPackedBLayout::Index divides).
inline const float* PackedPatches(const Conv2dShape& s, const GemmPackedBLayout& l, const float* in,
                                  int row0, int rows, float* buf) {
  const int n = s.patch(), panels = (n + l.nr - 1) / l.nr;
  const int shift = __builtin_ctz(unsigned(l.nr)), mask = l.nr - 1;  // nr: a power of two
  const size_t skip = (64 - reinterpret_cast<uintptr_t>(buf) % 64) % 64 / sizeof(float);
  float* packed = buf + skip;
  thread_local std::vector<size_t> panel_start;
  panel_start.resize(size_t(panels));
  int block = -1;  // k block whose panel starts are in panel_start
  size_t row_offset = 0;
  int row = -1;
  PatchRuns(s, in, row0, rows, [&](int r, int j, const float* src, int len) {
    if (r != row) {
      row = r;
      if (r / l.kc != block) {
        block = r / l.kc;
        for (int q = 0; q < panels; ++q) panel_start[q] = l.Index(rows, n, block * l.kc, q * l.nr);
      }
      row_offset = size_t(r - block * l.kc) * l.nr;
    }
    while (len > 0) {  // split where a panel of nr columns ends
      const int here = std::min(len, l.nr - (j & mask));
      CopyOrZero(packed + panel_start[j >> shift] + row_offset + (j & mask), src, here);
      if (src) src += here;
      j += here, len -= here;
    }
  });
  return packed;
}

// The packed layout the weight gradient uses for S, or nr = 0 (Eigen, double).
template <typename S>
GemmPackedBLayout WeightGradientLayout() {
  if constexpr (std::is_same_v<S, float>) return PackedBLayout();
  return {};
}

}  // namespace

// dW[O x patch] += g^T[O x rows] * col[rows x patch]. When the kernel packs
// (packed.nr > 0, WeightGradientLayout), col is written in its packed layout
// (saves its copy of every block).
template <typename S>
void Conv2d<S>::AddWeightGradient(const GemmPackedBLayout& packed, const S* in, int row0, int rows,
                                  const S* g, S* col, S* dweights) const {
  const Conv2dShape& s = shape_;
  const int patch = s.patch();
  if constexpr (std::is_same_v<S, float>) {
    if (packed.nr > 0) {
      GemmPackedB(Op::kTranspose, s.out_c, patch, rows, 1.0f, g, s.out_c,
                  PackedPatches(s, packed, in, row0, rows, col), 1.0f, dweights, patch);
      return;
    }
  }
  Im2Col(in, row0, rows, col);
  Gemm<S>(Op::kTranspose, Op::kNone, s.out_c, patch, rows, S(1), g, s.out_c, col, patch, S(1),
          dweights, patch);
}

template <typename S>
void Conv2d<S>::Im2Col(const S* in, int row0, int rows, S* col) const {
  const int patch = shape_.patch();
  PatchRuns(shape_, in, row0, rows, [&](int r, int j, const S* src, int len) {
    CopyOrZero(col + static_cast<long>(r) * patch + j, src, len);
  });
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
  // Unpadded, every patch row lies inside the image: a packing kernel reads it
  // from there (GemmRunRowsA) instead of from a copy (the same bits).
  bool from_image = false;
  if constexpr (std::is_same_v<S, float>) from_image = s.pad == 0 && PackedBLayout().nr > 0;
  thread_local std::vector<const float*> row_starts;
  if (from_image)
    row_starts.resize(size_t(block_rows_));
  else
    scratch.resize(static_cast<size_t>(block_rows_) * patch);
  for (int row0 = 0; row0 < positions; row0 += block_rows_) {
    const int rows = std::min(block_rows_, positions - row0);
    S* o = out + static_cast<long>(row0) * s.out_c;
    for (int r = 0; r < rows; ++r) std::memcpy(o + r * s.out_c, bias, sizeof(S) * s.out_c);
    if constexpr (std::is_same_v<S, float>) {
      if (from_image) {
        const int ow = s.out_w();
        for (int r = 0; r < rows; ++r) {
          const int p = row0 + r, oy = p / ow, ox = p % ow;
          row_starts[r] = in + (static_cast<long>(oy) * s.in_w + ox) * s.stride * s.in_c;
        }
        GemmRunRows({row_starts.data(), s.kernel * s.in_c, static_cast<long>(s.in_w) * s.in_c},
                    Op::kTranspose, rows, s.out_c, patch, 1.0f, weights, patch, 1.0f, o, s.out_c);
        continue;
      }
    }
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
  // Scratch: [dcol | col], col big enough for a block in the kernel's packed
  // layout (+ 64-byte alignment) when the weight gradient reads it packed.
  const GemmPackedBLayout packed = WeightGradientLayout<S>();
  const size_t col_size =
      packed.nr > 0 ? std::max(block, packed.Size(block_rows_, patch) + 64 / sizeof(S)) : block;
  const size_t dcol_size = din ? block : 0;
  scratch.resize(dcol_size + col_size);
  S* dcol = scratch.data();
  S* col = scratch.data() + dcol_size;
  if (din) std::fill(din, din + s.in_size(), S(0));
  for (int row0 = 0; row0 < positions; row0 += block_rows_) {
    const int rows = std::min(block_rows_, positions - row0);
    const S* g = dout + static_cast<long>(row0) * s.out_c;
    for (int r = 0; r < rows; ++r)
      for (int o = 0; o < s.out_c; ++o) dbias[o] += g[r * s.out_c + o];
    AddWeightGradient(packed, in, row0, rows, g, col, dweights);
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
