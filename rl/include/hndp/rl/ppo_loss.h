// The PPO loss of one minibatch (Schulman et al. 2017) exactly as the public
// pytorch-a2c-ppo-acktr PPO the NDP paper builds on (docs/RL.md, "Learning"):
//   ratio_i  = exp(log_prob_i - old_log_prob_i)
//   action   = -mean_i min(ratio_i A_i, clamp(ratio_i, 1 - clip, 1 + clip) A_i)
//   v_clip_i = old_value_i + clamp(value_i - old_value_i, -clip, clip)
//   value    = 1/2 mean_i max((value_i - R_i)^2, (v_clip_i - R_i)^2)   (clipped value loss)
//            = 1/2 mean_i (value_i - R_i)^2                              (unclipped)
//   total    = value_coef value + action - entropy_coef entropy
// where entropy is the policy's mean entropy over the minibatch.
#ifndef HNDP_RL_PPO_LOSS_H_
#define HNDP_RL_PPO_LOSS_H_

namespace hndp::rl {

struct PpoLossOptions {
  double clip = 0.1;  // ratio and value clipping
  double value_coef = 0.5;
  double entropy_coef = 0.01;
  bool clipped_value_loss = true;
};

struct PpoLossTerms {
  double action_loss = 0, value_loss = 0, entropy = 0;
  double total = 0;          // value_coef value + action - entropy_coef entropy (+ extra terms)
  double kl_loss = 0;        // alpha-weighted KL to a target policy (H-NDP local), if any
  double bc_loss = 0;        // weighted L_BC (H-NDP global), if any
  double clip_fraction = 0;  // share of samples whose ratio left [1 - clip, 1 + clip]
  double approx_kl = 0;      // mean(old_log_prob - log_prob), a diagnostic
};

// The terms above for n samples and the entropy; writes dtotal/dlog_prob[i]
// and dtotal/dvalue[i] (dtotal/dentropy is -entropy_coef). Where the min or
// max ties (ratio or value inside the clip range) both branches have the same
// gradient, so the choice does not matter.
template <typename S>
PpoLossTerms PpoLoss(int n, const S* log_prob, const S* old_log_prob, const S* advantage,
                     const S* value, const S* old_value, const S* ret, S entropy,
                     const PpoLossOptions& options, S* dlog_prob, S* dvalue);

}  // namespace hndp::rl

#endif  // HNDP_RL_PPO_LOSS_H_
