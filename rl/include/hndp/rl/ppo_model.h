// The networks PPO trains, in one flat parameter array (docs/RL.md,
// "Learning"): the policy's mean network (policy_net.h), its learned
// state-independent log_std (one per decision value, initialised to 0), and a
// separate value network MLP(normalised observation) -> 1.
//   layout: [policy net | log_std (decision_size) | value net]
// Gradient() is the whole minibatch loss of PPO plus the optional H-NDP terms,
// differentiated in one pass; instantiated for float (training) and double
// (finite-difference checks, the PyTorch match).
#ifndef HNDP_RL_PPO_MODEL_H_
#define HNDP_RL_PPO_MODEL_H_

#include <vector>

#include "hndp/rl/mlp.h"
#include "hndp/rl/policy_net.h"
#include "hndp/rl/ppo_loss.h"

namespace hndp::rl {

// One minibatch of transitions (decisions). Rows are [count][size].
template <typename S>
struct PpoBatch {
  int count = 0;
  const S* obs_norm = nullptr;      // normalised observation at the decision (the nets' input)
  const double* obs_raw = nullptr;  // the raw one (an NDP plan's y0, dy0, goal offset)
  const S* decision = nullptr;      // the sampled decision [count][decision_size]
  const S* old_log_prob = nullptr;
  const S* advantage = nullptr;  // normalised over the whole rollout
  const S* old_value = nullptr;
  const S* ret = nullptr;  // GAE return = advantage (unnormalised) + old value
};

// Extra terms of the H-NDP losses (policy_targets.h), both optional.
template <typename S>
struct PpoExtras {
  // Local policy: + kl_alpha * mean KL(pi || target) on the minibatch's own
  // states; kl_mean is [count][decision_size] aligned with the PpoBatch rows.
  const S* kl_mean = nullptr;
  const S* kl_log_std = nullptr;
  double kl_alpha = 0;
  // Global policy: + bc_coef * L_BC on other states (a local's), their target means.
  int bc_count = 0;
  const S* bc_obs_norm = nullptr;
  const double* bc_obs_raw = nullptr;
  const S* bc_target_mean = nullptr;
  double bc_coef = 0;
};

template <typename S>
class PpoModel {
 public:
  // Throws std::invalid_argument on a bad spec.
  PpoModel(const PolicySpec& policy, std::vector<int> value_hidden);

  const PolicyNet<S>& policy() const { return policy_; }
  const Mlp<S>& value() const { return value_; }
  int decision_size() const { return policy_.decision_size(); }
  int param_count() const { return value_offset_ + value_.param_count(); }
  int log_std_offset() const { return policy_.param_count(); }
  int value_offset() const { return value_offset_; }

  // Orthogonal init as the public PPO (hidden sqrt(2), policy output
  // PolicySpec::output_gain, value output sqrt(2)), log_std = initial_log_std.
  void Initialize(trainer::Rng& rng, double initial_log_std, S* params) const;

  struct Workspace {
    typename PolicyNet<S>::Workspace policy;
    typename Mlp<S>::Workspace value;
    std::vector<S> mean, dmean, values, log_prob, dlog_prob, dvalue;
  };
  Workspace MakeWorkspace() const;

  // Decision means [n][decision_size] and values [n] (either may be null).
  void Evaluate(const S* params, const S* obs_norm, const double* obs_raw, int n, Workspace& ws,
                S* mean, S* value) const;

  // The minibatch loss and its gradient w.r.t. every parameter (grad is
  // overwritten, param_count() values). Gradient clipping is the caller's.
  PpoLossTerms Gradient(const S* params, const PpoBatch<S>& batch, const PpoLossOptions& options,
                        const PpoExtras<S>& extras, Workspace& ws, S* grad) const;

 private:
  PolicyNet<S> policy_;
  Mlp<S> value_;
  int value_offset_;
};

extern template class PpoModel<float>;
extern template class PpoModel<double>;

}  // namespace hndp::rl

#endif  // HNDP_RL_PPO_MODEL_H_
