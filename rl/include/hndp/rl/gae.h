// Generalized advantage estimation (Schulman et al. 2016) over one env's
// sequence of transitions, as the public PPO computes it without "proper time
// limits" (an episode's end, time limit included, cuts the bootstrap):
//   delta_i = r_i + discount_i * mask_i * V_{i+1} - V_i
//   A_i     = delta_i + discount_i * lambda * mask_i * A_{i+1}
//   R_i     = A_i + V_i
// discount_i is gamma for a one-step transition and gamma^k for a decision
// lasting k env steps (NDP-PPO; r_i is then the decision's discounted reward
// sum, docs/RL.md). mask_i = 0 when the episode ended within transition i.
// V_{n} (after the last transition) is `last_value`.
#ifndef HNDP_RL_GAE_H_
#define HNDP_RL_GAE_H_

namespace hndp::rl {

void ComputeGae(int n, const double* reward, const double* discount, const double* mask,
                const double* value, double last_value, double lambda, double* advantage,
                double* ret);

}  // namespace hndp::rl

#endif  // HNDP_RL_GAE_H_
