#include "hndp/trainer/nn/spatial_softmax.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hndp::trainer::nn {

namespace {
template <typename S>
S Coord(int i, int n) {
  return n > 1 ? S(-1) + S(2) * S(i) / S(n - 1) : S(0);
}
}  // namespace

template <typename S>
SpatialSoftmax<S>::SpatialSoftmax(int h, int w, int c) : h_(h), w_(w), c_(c) {
  if (h <= 0 || w <= 0 || c <= 0)
    throw std::invalid_argument("spatial softmax: invalid input " + std::to_string(h) + "x" +
                                std::to_string(w) + "x" + std::to_string(c));
}

template <typename S>
void SpatialSoftmax<S>::Forward(const S* temperature, const S* in, S* out,
                                std::vector<S>& softmax) const {
  const int n = h_ * w_, c = c_;
  const S inv_t = S(1) / temperature[0];
  softmax.resize(static_cast<size_t>(n) * c);
  std::vector<S> mx(c, -std::numeric_limits<S>::infinity()), sum(c, S(0));
  for (int p = 0; p < n; ++p)
    for (int k = 0; k < c; ++k) mx[k] = std::max(mx[k], in[p * c + k] * inv_t);
  for (int p = 0; p < n; ++p)
    for (int k = 0; k < c; ++k) {
      const S e = std::exp(in[p * c + k] * inv_t - mx[k]);
      softmax[p * c + k] = e;
      sum[k] += e;
    }
  for (int k = 0; k < c; ++k) out[k] = out[c + k] = S(0);
  for (int y = 0; y < h_; ++y) {
    const S cy = Coord<S>(y, h_);
    for (int x = 0; x < w_; ++x) {
      const S cx = Coord<S>(x, w_);
      S* s = softmax.data() + (static_cast<long>(y) * w_ + x) * c;
      for (int k = 0; k < c; ++k) {
        s[k] /= sum[k];
        out[k] += s[k] * cx;
        out[c + k] += s[k] * cy;
      }
    }
  }
}

template <typename S>
void SpatialSoftmax<S>::Backward(const S* temperature, const S* in, const std::vector<S>& softmax,
                                 const S* out, const S* dout, S* din, S* dtemperature) const {
  // dL/dz = s * (gx*X + gy*Y - gx*ex - gy*ey) with z = a/t; dL/da = dL/dz / t;
  // dL/dt = -sum(dL/dz * a) / t^2.
  const int c = c_;
  const S inv_t = S(1) / temperature[0];
  S dt = S(0);
  for (int y = 0; y < h_; ++y) {
    const S cy = Coord<S>(y, h_);
    for (int x = 0; x < w_; ++x) {
      const S cx = Coord<S>(x, w_);
      const long base = (static_cast<long>(y) * w_ + x) * c;
      for (int k = 0; k < c; ++k) {
        const S gx = dout[k], gy = dout[c + k];
        const S dz = softmax[base + k] * (gx * (cx - out[k]) + gy * (cy - out[c + k]));
        din[base + k] = dz * inv_t;
        dt -= dz * in[base + k];
      }
    }
  }
  *dtemperature += dt * inv_t * inv_t;
}

template class SpatialSoftmax<float>;
template class SpatialSoftmax<double>;

}  // namespace hndp::trainer::nn
