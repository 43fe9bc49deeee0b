// ReLU, in place. Backward uses the layer's output (y > 0 <=> x > 0), so
// the pre-activation never needs to be stored.
#ifndef HNDP_TRAINER_NN_RELU_H_
#define HNDP_TRAINER_NN_RELU_H_

namespace hndp::trainer::nn {

template <typename S>
void ReluForward(S* x, long n) {
  for (long i = 0; i < n; ++i) x[i] = x[i] > S(0) ? x[i] : S(0);
}

// dx = dy where y > 0, else 0. dx may alias dy.
template <typename S>
void ReluBackward(const S* y, const S* dy, S* dx, long n) {
  for (long i = 0; i < n; ++i) dx[i] = y[i] > S(0) ? dy[i] : S(0);
}

}  // namespace hndp::trainer::nn

#endif  // HNDP_TRAINER_NN_RELU_H_
