#include "hndp/rl/policy_targets.h"

#include <algorithm>
#include <cstddef>
#include <vector>

#include "hndp/rl/diag_gaussian.h"

namespace hndp::rl {

namespace {

// alpha * mean_s KL(p || q) (p_is_policy) or KL(q || p), the gradient for p.
template <typename S>
double KlTerm(const GaussianTargets<S>& q, const S* mean, const S* log_std, double alpha,
              bool p_is_policy, S* dmean, S* dlog_std) {
  const int n = q.count, dim = q.dim;
  const S g = S(alpha / n);
  S* const none = nullptr;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const S* mp = mean + size_t(i) * dim;
    const S* mq = q.mean + size_t(i) * dim;
    S* dm = dmean + size_t(i) * dim;
    if (p_is_policy) {
      sum += double(GaussianKl(dim, mp, log_std, mq, q.log_std_at(i)));
      GaussianKlBackward(dim, mp, log_std, mq, q.log_std_at(i), g, dm, dlog_std, none, none);
    } else {
      sum += double(GaussianKl(dim, mq, q.log_std_at(i), mp, log_std));
      GaussianKlBackward(dim, mq, q.log_std_at(i), mp, log_std, g, none, none, dm, dlog_std);
    }
  }
  return alpha * sum / n;
}

}  // namespace

template <typename S>
double KlToTargets(const GaussianTargets<S>& q, const S* mean, const S* log_std, double alpha,
                   S* dmean, S* dlog_std) {
  return KlTerm(q, mean, log_std, alpha, true, dmean, dlog_std);
}

template <typename S>
double KlFromTargets(const GaussianTargets<S>& q, const S* mean, const S* log_std, double alpha,
                     S* dmean, S* dlog_std) {
  return KlTerm(q, mean, log_std, alpha, false, dmean, dlog_std);
}

template <typename S>
double BehaviourCloningLoss(const GaussianTargets<S>& target, int steps, const S* mean, double coef,
                            S* dmean) {
  const int n = target.count, dim = target.dim, width = dim / steps;
  const S g = S(2 * coef / n);
  std::vector<S> diff(width), acc(width), position(dim);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const S* m = mean + size_t(i) * dim;
    const S* t = target.mean + size_t(i) * dim;
    S* dm = dmean + size_t(i) * dim;
    // Positions P_k - P*_k, accumulated forward; dL/da_j = g sum_{k >= j} (P_k - P*_k), backward.
    std::fill(diff.begin(), diff.end(), S(0));
    for (int k = 0; k < steps; ++k)
      for (int d = 0; d < width; ++d) {
        diff[d] += m[k * width + d] - t[k * width + d];
        position[k * width + d] = diff[d];
        sum += double(diff[d]) * double(diff[d]);
      }
    std::fill(acc.begin(), acc.end(), S(0));
    for (int k = steps - 1; k >= 0; --k)
      for (int d = 0; d < width; ++d) {
        acc[d] += position[k * width + d];
        dm[k * width + d] += g * acc[d];
      }
  }
  return coef * sum / n;
}

#define HNDP_RL_TARGETS_INSTANTIATE(S)                                                             \
  template double KlToTargets<S>(const GaussianTargets<S>&, const S*, const S*, double, S*, S*);   \
  template double KlFromTargets<S>(const GaussianTargets<S>&, const S*, const S*, double, S*, S*); \
  template double BehaviourCloningLoss<S>(const GaussianTargets<S>&, int, const S*, double, S*);
HNDP_RL_TARGETS_INSTANTIATE(float)
HNDP_RL_TARGETS_INSTANTIATE(double)
#undef HNDP_RL_TARGETS_INSTANTIATE

}  // namespace hndp::rl
