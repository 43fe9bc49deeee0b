// Losses that tie one policy to another (docs/RL.md, "Learning"): the pieces
// H-NDP RL and PPO-DnC add to PPO. Each works on the decision means of a batch
// of n states (mean [n][dim], the policy's Gaussian mean per state) and the
// state-independent log_std [dim], and adds its gradient.
//
//  * KL (H-NDP local i): alpha * mean_s KL(pi_i(.|s) || pi_g(.|s)), the paper's
//    Gaussian KL per dimension, summed over the decision's dims; pi_g frozen.
//  * KL (DnC distillation): the same KL with the gradient taken for pi_g.
//  * L_BC (H-NDP global): coef * mean_s sum_k ||P_k(mu_g(s)) - P_k(mu_l(s))||^2,
//    the squared trajectory-space L2 between the global's and a local's mean
//    plans on the local's states, where P_k = a_1 + ... + a_k is the plan's
//    position after step k relative to its start (in action units; a decision
//    is its steps' increments, policy_net.h). For a one-step decision (PPO)
//    this is the L2 between the mean actions.
#ifndef HNDP_RL_POLICY_TARGETS_H_
#define HNDP_RL_POLICY_TARGETS_H_

#include <vector>

namespace hndp::rl {

// Other policies' Gaussians at n states: mean [n][dim], log_std [dim] shared
// (one policy) or [n][dim] with log_std_stride = dim (several policies' states).
template <typename S>
struct GaussianTargets {
  int count = 0, dim = 0;
  const S* mean = nullptr;
  const S* log_std = nullptr;
  int log_std_stride = 0;
  const S* log_std_at(int i) const { return log_std + static_cast<long>(i) * log_std_stride; }
};

// alpha * mean_s KL(p || q): p = (mean, log_std) the policy being trained, q
// the targets. Adds the gradient w.r.t. p's mean [n][dim] and log_std [dim].
template <typename S>
double KlToTargets(const GaussianTargets<S>& q, const S* mean, const S* log_std, double alpha,
                   S* dmean, S* dlog_std);

// alpha * mean_s KL(q || p), the gradient w.r.t. p (the global being distilled).
template <typename S>
double KlFromTargets(const GaussianTargets<S>& q, const S* mean, const S* log_std, double alpha,
                     S* dmean, S* dlog_std);

// L_BC above for decisions of `steps` steps (dim = steps * values per step);
// adds the gradient w.r.t. mean.
template <typename S>
double BehaviourCloningLoss(const GaussianTargets<S>& target, int steps, const S* mean, double coef,
                            S* dmean);

}  // namespace hndp::rl

#endif  // HNDP_RL_POLICY_TARGETS_H_
