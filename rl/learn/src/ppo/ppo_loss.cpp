#include "hndp/rl/ppo_loss.h"

#include <algorithm>
#include <cmath>

namespace hndp::rl {

template <typename S>
PpoLossTerms PpoLoss(int n, const S* log_prob, const S* old_log_prob, const S* advantage,
                     const S* value, const S* old_value, const S* ret, S entropy,
                     const PpoLossOptions& o, S* dlog_prob, S* dvalue) {
  PpoLossTerms t;
  const S clip = S(o.clip), inv_n = S(1) / S(n);
  S action = S(0), value_loss = S(0), kl = S(0);
  int clipped = 0;
  for (int i = 0; i < n; ++i) {
    const S ratio = std::exp(log_prob[i] - old_log_prob[i]);
    const S a = advantage[i];
    const S clamped = std::clamp(ratio, S(1) - clip, S(1) + clip);
    const S surr1 = ratio * a, surr2 = clamped * a;
    // -min(surr1, surr2): the gradient flows through surr1, or through surr2
    // only where the clamp is inactive (then surr2 == surr1).
    const bool first = surr1 <= surr2;
    action -= first ? surr1 : surr2;
    const bool inside = ratio >= S(1) - clip && ratio <= S(1) + clip;
    const S dratio = first || inside ? -a : S(0);
    dlog_prob[i] = dratio * ratio * inv_n;
    if (!inside) ++clipped;
    kl += old_log_prob[i] - log_prob[i];

    const S v = value[i], r = ret[i];
    if (o.clipped_value_loss) {
      const S delta = v - old_value[i];
      const S v_clipped = old_value[i] + std::clamp(delta, -clip, clip);
      const S l1 = (v - r) * (v - r), l2 = (v_clipped - r) * (v_clipped - r);
      const bool delta_inside = delta >= -clip && delta <= clip;
      value_loss += std::max(l1, l2);
      // d/dv: 2 (v - r) through l1; through l2 only inside the clamp (then equal).
      const S dv = l1 >= l2 || delta_inside ? S(2) * (v - r) : S(0);
      dvalue[i] = S(o.value_coef) * S(0.5) * dv * inv_n;
    } else {
      value_loss += (v - r) * (v - r);
      dvalue[i] = S(o.value_coef) * (v - r) * inv_n;
    }
  }
  t.action_loss = double(action * inv_n);
  t.value_loss = double(S(0.5) * value_loss * inv_n);
  t.entropy = double(entropy);
  t.total = o.value_coef * t.value_loss + t.action_loss - o.entropy_coef * t.entropy;
  t.clip_fraction = double(clipped) / n;
  t.approx_kl = double(kl * inv_n);
  return t;
}

template PpoLossTerms PpoLoss<float>(int, const float*, const float*, const float*, const float*,
                                     const float*, const float*, float, const PpoLossOptions&,
                                     float*, float*);
template PpoLossTerms PpoLoss<double>(int, const double*, const double*, const double*,
                                      const double*, const double*, const double*, double,
                                      const PpoLossOptions&, double*, double*);

}  // namespace hndp::rl
