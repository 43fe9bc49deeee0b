#include "hndp/rl/diag_gaussian.h"

#include <cmath>

namespace hndp::rl {

namespace {
constexpr double kLogSqrt2Pi = 0.91893853320467274178;  // log(sqrt(2 pi))
}

template <typename S>
S GaussianLogProb(int dim, const S* mean, const S* log_std, const S* x) {
  S sum = S(0);
  for (int d = 0; d < dim; ++d) {
    const S z = (x[d] - mean[d]) * std::exp(-log_std[d]);
    sum += -S(0.5) * z * z - log_std[d] - S(kLogSqrt2Pi);
  }
  return sum;
}

template <typename S>
void GaussianLogProbBackward(int dim, const S* mean, const S* log_std, const S* x, S g, S* dmean,
                             S* dlog_std) {
  for (int d = 0; d < dim; ++d) {
    const S inv_std = std::exp(-log_std[d]);
    const S z = (x[d] - mean[d]) * inv_std;
    if (dmean) dmean[d] += g * z * inv_std;
    if (dlog_std) dlog_std[d] += g * (z * z - S(1));
  }
}

template <typename S>
S GaussianEntropy(int dim, const S* log_std) {
  S sum = S(0);
  for (int d = 0; d < dim; ++d) sum += S(0.5 + kLogSqrt2Pi) + log_std[d];
  return sum;
}

template <typename S>
S GaussianKl(int dim, const S* mean_p, const S* log_std_p, const S* mean_q, const S* log_std_q) {
  S sum = S(0);
  for (int d = 0; d < dim; ++d) {
    const S diff = mean_p[d] - mean_q[d];
    const S ratio = std::exp(S(2) * (log_std_p[d] - log_std_q[d]));  // sigma_p^2 / sigma_q^2
    sum += log_std_q[d] - log_std_p[d] +
           S(0.5) * (ratio + diff * diff * std::exp(-S(2) * log_std_q[d])) - S(0.5);
  }
  return sum;
}

template <typename S>
void GaussianKlBackward(int dim, const S* mean_p, const S* log_std_p, const S* mean_q,
                        const S* log_std_q, S g, S* dmean_p, S* dlog_std_p, S* dmean_q,
                        S* dlog_std_q) {
  for (int d = 0; d < dim; ++d) {
    const S diff = mean_p[d] - mean_q[d];
    const S inv_var_q = std::exp(-S(2) * log_std_q[d]);
    const S ratio = std::exp(S(2) * (log_std_p[d] - log_std_q[d]));
    if (dmean_p) dmean_p[d] += g * diff * inv_var_q;
    if (dmean_q) dmean_q[d] -= g * diff * inv_var_q;
    // d/dlog_std_p: -1 + sigma_p^2 / sigma_q^2;  d/dlog_std_q: 1 - (sigma_p^2 + diff^2) /
    // sigma_q^2.
    if (dlog_std_p) dlog_std_p[d] += g * (ratio - S(1));
    if (dlog_std_q) dlog_std_q[d] += g * (S(1) - ratio - diff * diff * inv_var_q);
  }
}

#define HNDP_RL_GAUSSIAN_INSTANTIATE(S)                                                           \
  template S GaussianLogProb<S>(int, const S*, const S*, const S*);                               \
  template void GaussianLogProbBackward<S>(int, const S*, const S*, const S*, S, S*, S*);         \
  template S GaussianEntropy<S>(int, const S*);                                                   \
  template S GaussianKl<S>(int, const S*, const S*, const S*, const S*);                          \
  template void GaussianKlBackward<S>(int, const S*, const S*, const S*, const S*, S, S*, S*, S*, \
                                      S*);
HNDP_RL_GAUSSIAN_INSTANTIATE(float)
HNDP_RL_GAUSSIAN_INSTANTIATE(double)
#undef HNDP_RL_GAUSSIAN_INSTANTIATE

}  // namespace hndp::rl
