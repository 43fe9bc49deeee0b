#include "hndp/trainer/nn/losses.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hndp::trainer::nn {

template <typename S>
S TrajectoryMse(const S* y, const S* target, int points, int dof, S weight, S* grad) {
  const long n = static_cast<long>(points) * dof;
  const S scale = weight / S(n);
  S loss = S(0);
  for (long i = 0; i < n; ++i) {
    const S e = y[i] - target[i];
    loss += e * e;
    grad[i] += S(2) * scale * e;
  }
  return scale * loss;
}

template <typename S>
S VelocityMse(const S* y, const S* target, int points, int dof, S dt, S weight, S* grad,
              int first) {
  first = first < 1 ? 1 : first;
  if (points <= first) return S(0);
  const long n = static_cast<long>(points - first) * dof;
  const S scale = weight / S(n), inv_dt = S(1) / dt;
  S loss = S(0);
  for (int t = first; t < points; ++t)
    for (int d = 0; d < dof; ++d) {
      const long i = static_cast<long>(t) * dof + d, j = i - dof;
      const S e = ((y[i] - y[j]) - (target[i] - target[j])) * inv_dt;
      loss += e * e;
      const S g = S(2) * scale * e * inv_dt;
      grad[i] += g;
      grad[j] -= g;
    }
  return scale * loss;
}

template <typename S>
S Mse(const S* y, const S* target, int n, S* grad) {
  S loss = S(0);
  for (int i = 0; i < n; ++i) {
    const S e = y[i] - target[i];
    loss += e * e;
    grad[i] += S(2) * e / S(n);
  }
  return loss / S(n);
}

template <typename S>
S CrossEntropy(const S* logits, int n, int label, S* grad) {
  if (label < 0 || label >= n)
    throw std::invalid_argument("cross-entropy: label " + std::to_string(label) + " outside [0, " +
                                std::to_string(n) + ")");
  const S mx = *std::max_element(logits, logits + n);
  S sum = S(0);
  for (int i = 0; i < n; ++i) sum += std::exp(logits[i] - mx);
  const S log_z = mx + std::log(sum);
  for (int i = 0; i < n; ++i) grad[i] += std::exp(logits[i] - log_z) - (i == label ? S(1) : S(0));
  return log_z - logits[label];
}

#define HNDP_INSTANTIATE(S)                                               \
  template S TrajectoryMse<S>(const S*, const S*, int, int, S, S*);       \
  template S VelocityMse<S>(const S*, const S*, int, int, S, S, S*, int); \
  template S Mse<S>(const S*, const S*, int, S*);                         \
  template S CrossEntropy<S>(const S*, int, int, S*);
HNDP_INSTANTIATE(float)
HNDP_INSTANTIATE(double)
#undef HNDP_INSTANTIATE

}  // namespace hndp::trainer::nn
