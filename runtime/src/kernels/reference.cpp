// Reference kernels: the oracle. Plain loops over the natural layouts, written
// for obviousness, not speed; the fast kernels are tested against these.
#include <algorithm>
#include <cmath>

#include "kernels/kernels.h"
#include "kernels/resize_geometry.h"

namespace hndp::kernels::ref {

void Conv2d(const ConvShape& s, const float* in, const float* ohwi, const float* bias, bool relu,
            float* out) noexcept {
  const int oh_n = s.out_h(), ow_n = s.out_w();
  for (int oh = 0; oh < oh_n; ++oh) {
    for (int ow = 0; ow < ow_n; ++ow) {
      for (int o = 0; o < s.out_c; ++o) {
        float acc = bias ? bias[o] : 0.0f;
        for (int kh = 0; kh < s.kernel_h; ++kh) {
          const int ih = oh * s.stride + kh - s.pad;
          if (ih < 0 || ih >= s.in_h) continue;
          for (int kw = 0; kw < s.kernel_w; ++kw) {
            const int iw = ow * s.stride + kw - s.pad;
            if (iw < 0 || iw >= s.in_w) continue;
            const float* x = in + (size_t(ih) * s.in_w + iw) * s.in_c;
            const float* w = ohwi + ((size_t(o) * s.kernel_h + kh) * s.kernel_w + kw) * s.in_c;
            for (int i = 0; i < s.in_c; ++i) acc += x[i] * w[i];
          }
        }
        out[(size_t(oh) * ow_n + ow) * s.out_c + o] = relu ? std::max(acc, 0.0f) : acc;
      }
    }
  }
}

void Dense(int in_n, int out_n, const float* x, const float* w, const float* b, bool relu,
           float* y) noexcept {
  for (int o = 0; o < out_n; ++o) {
    float acc = b ? b[o] : 0.0f;
    for (int i = 0; i < in_n; ++i) acc += w[size_t(o) * in_n + i] * x[i];
    y[o] = relu ? std::max(acc, 0.0f) : acc;
  }
}

void SpatialSoftmax(int h, int w, int c, float temperature, const float* in, float* out) noexcept {
  for (int ch = 0; ch < c; ++ch) {
    // Subtracting the maximum keeps exp() in range; it cancels in the ratio.
    float peak = -INFINITY;
    for (int i = 0; i < h * w; ++i) peak = std::max(peak, in[size_t(i) * c + ch] / temperature);
    float sum = 0, sum_x = 0, sum_y = 0;
    for (int yy = 0; yy < h; ++yy) {
      const float pos_y = h > 1 ? -1.0f + 2.0f * float(yy) / float(h - 1) : 0.0f;
      for (int xx = 0; xx < w; ++xx) {
        const float pos_x = w > 1 ? -1.0f + 2.0f * float(xx) / float(w - 1) : 0.0f;
        const float e = std::exp(in[(size_t(yy) * w + xx) * c + ch] / temperature - peak);
        sum += e;
        sum_x += e * pos_x;
        sum_y += e * pos_y;
      }
    }
    out[ch] = sum_x / sum;
    out[c + ch] = sum_y / sum;
  }
}

void ResizeNormalize(const ImageU8& src, int dst_w, int dst_h, const float* mean,
                     const float* std_dev, float* dst) noexcept {
  const int ch_n = src.channels;
  for (int dy = 0; dy < dst_h; ++dy) {
    const detail::Tap ty = detail::ResizeTap(dy, src.height, dst_h);
    const uint8_t* row0 = src.data + size_t(ty.i0) * src.row_bytes;
    const uint8_t* row1 = src.data + size_t(ty.i1) * src.row_bytes;
    for (int dx = 0; dx < dst_w; ++dx) {
      const detail::Tap tx = detail::ResizeTap(dx, src.width, dst_w);
      for (int c = 0; c < ch_n; ++c) {
        const float top =
            float(row0[tx.i0 * ch_n + c]) * (1.0f - tx.f) + float(row0[tx.i1 * ch_n + c]) * tx.f;
        const float bottom =
            float(row1[tx.i0 * ch_n + c]) * (1.0f - tx.f) + float(row1[tx.i1 * ch_n + c]) * tx.f;
        const float p = top * (1.0f - ty.f) + bottom * ty.f;
        dst[(size_t(dy) * dst_w + dx) * ch_n + c] = (p / 255.0f - mean[c]) / std_dev[c];
      }
    }
  }
}

void Relu(float* x, size_t n) noexcept {
  for (size_t i = 0; i < n; ++i) x[i] = std::max(x[i], 0.0f);
}

void Tanh(float* x, size_t n) noexcept {
  for (size_t i = 0; i < n; ++i) x[i] = std::tanh(x[i]);
}

}  // namespace hndp::kernels::ref
