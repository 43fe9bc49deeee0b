#include "hndp/trainer/nn/dense.h"

#include <stdexcept>
#include <string>

namespace hndp::trainer::nn {

template <typename S>
Dense<S>::Dense(int in, int out) : in_(in), out_(out) {
  if (in <= 0 || out <= 0)
    throw std::invalid_argument("dense: invalid size " + std::to_string(in) + " -> " +
                                std::to_string(out));
}

template <typename S>
void Dense<S>::Forward(const S* params, const S* x, S* y) const {
  const S* b = params + static_cast<long>(out_) * in_;
  for (int o = 0; o < out_; ++o) {
    const S* w = params + static_cast<long>(o) * in_;
    S acc = S(0);
    for (int i = 0; i < in_; ++i) acc += w[i] * x[i];
    y[o] = acc + b[o];
  }
}

template <typename S>
void Dense<S>::Backward(const S* params, const S* x, const S* dy, S* dx, S* dparams) const {
  S* db = dparams + static_cast<long>(out_) * in_;
  for (int o = 0; o < out_; ++o) {
    S* dw = dparams + static_cast<long>(o) * in_;
    for (int i = 0; i < in_; ++i) dw[i] += dy[o] * x[i];
    db[o] += dy[o];
  }
  if (!dx) return;
  for (int i = 0; i < in_; ++i) dx[i] = S(0);
  for (int o = 0; o < out_; ++o) {
    const S* w = params + static_cast<long>(o) * in_;
    for (int i = 0; i < in_; ++i) dx[i] += w[i] * dy[o];
  }
}

template class Dense<float>;
template class Dense<double>;

}  // namespace hndp::trainer::nn
