#include "hndp/rl/ppo_model.h"

#include <algorithm>
#include <cmath>

#include "hndp/rl/diag_gaussian.h"
#include "hndp/rl/policy_targets.h"

namespace hndp::rl {

template <typename S>
PpoModel<S>::PpoModel(const PolicySpec& policy, std::vector<int> value_hidden)
    : policy_(policy),
      value_(policy.observation_size, std::move(value_hidden), 1),
      value_offset_(policy_.param_count() + policy_.decision_size()) {}

template <typename S>
void PpoModel<S>::Initialize(trainer::Rng& rng, double initial_log_std, S* params) const {
  policy_.Initialize(rng, params);
  std::fill(params + log_std_offset(), params + value_offset_, S(initial_log_std));
  value_.InitializeOrthogonal(rng, std::sqrt(2.0), std::sqrt(2.0), params + value_offset_);
}

template <typename S>
typename PpoModel<S>::Workspace PpoModel<S>::MakeWorkspace() const {
  Workspace ws;
  ws.policy = policy_.MakeWorkspace();
  return ws;
}

template <typename S>
void PpoModel<S>::Evaluate(const S* params, const S* obs_norm, const double* obs_raw, int n,
                           Workspace& ws, S* mean, S* value) const {
  if (mean) policy_.Forward(params, obs_norm, obs_raw, n, ws.policy, mean);
  if (value) value_.Forward(params + value_offset_, obs_norm, n, ws.value, value);
}

template <typename S>
PpoLossTerms PpoModel<S>::Gradient(const S* params, const PpoBatch<S>& b,
                                   const PpoLossOptions& options, const PpoExtras<S>& extras,
                                   Workspace& ws, S* grad) const {
  const int n = b.count, dim = decision_size();
  std::fill(grad, grad + param_count(), S(0));
  const S* log_std = params + log_std_offset();
  S* dlog_std = grad + log_std_offset();

  ws.mean.resize(size_t(n) * dim);
  ws.values.resize(n);
  Evaluate(params, b.obs_norm, b.obs_raw, n, ws, ws.mean.data(), ws.values.data());
  ws.log_prob.resize(n);
  for (int i = 0; i < n; ++i)
    ws.log_prob[i] = GaussianLogProb(dim, ws.mean.data() + size_t(i) * dim, log_std,
                                     b.decision + size_t(i) * dim);
  // The log_std is state-independent: the minibatch's mean entropy is one number.
  const S entropy = GaussianEntropy(dim, log_std);
  ws.dlog_prob.resize(n);
  ws.dvalue.resize(n);
  PpoLossTerms t =
      PpoLoss(n, ws.log_prob.data(), b.old_log_prob, b.advantage, ws.values.data(), b.old_value,
              b.ret, entropy, options, ws.dlog_prob.data(), ws.dvalue.data());
  for (int d = 0; d < dim; ++d) dlog_std[d] -= S(options.entropy_coef);

  ws.dmean.assign(size_t(n) * dim, S(0));
  for (int i = 0; i < n; ++i)
    GaussianLogProbBackward(dim, ws.mean.data() + size_t(i) * dim, log_std,
                            b.decision + size_t(i) * dim, ws.dlog_prob[i],
                            ws.dmean.data() + size_t(i) * dim, dlog_std);
  if (extras.kl_mean && extras.kl_alpha != 0) {
    const GaussianTargets<S> q{n, dim, extras.kl_mean, extras.kl_log_std};
    t.kl_loss = KlToTargets(q, ws.mean.data(), log_std, extras.kl_alpha, ws.dmean.data(), dlog_std);
    t.total += t.kl_loss;
  }
  policy_.Backward(params, b.obs_norm, b.obs_raw, n, ws.dmean.data(), ws.policy, grad);
  value_.Backward(params + value_offset_, b.obs_norm, n, ws.dvalue.data(), ws.value,
                  grad + value_offset_, nullptr);

  if (extras.bc_count > 0 && extras.bc_coef != 0) {
    const int m = extras.bc_count;
    ws.mean.resize(size_t(m) * dim);
    policy_.Forward(params, extras.bc_obs_norm, extras.bc_obs_raw, m, ws.policy, ws.mean.data());
    ws.dmean.assign(size_t(m) * dim, S(0));
    const GaussianTargets<S> target{m, dim, extras.bc_target_mean, nullptr};
    t.bc_loss = BehaviourCloningLoss(target, DecisionSteps(policy_.spec()), ws.mean.data(),
                                     extras.bc_coef, ws.dmean.data());
    t.total += t.bc_loss;
    policy_.Backward(params, extras.bc_obs_norm, extras.bc_obs_raw, m, ws.dmean.data(), ws.policy,
                     grad);
  }
  return t;
}

template class PpoModel<float>;
template class PpoModel<double>;

}  // namespace hndp::rl
