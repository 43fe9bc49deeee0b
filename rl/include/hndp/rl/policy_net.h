// The mean of an RL policy's decision, from an observation (docs/RL.md,
// "Learning"). Two kinds:
//
//  * kGaussianMlp (PPO): mean = MLP(normalised observation), one action of
//    action_size values per env step; a decision lasts one step, or
//    action_steps steps of action_size values each (the NDP paper's
//    multi-action PPO baseline: T actions per decision, no DMP).
//  * kNdp (NDP-PPO, the NDP paper's RL policy): every T = dmp.points env steps
//    the MLP maps the normalised observation to a DMP goal and N weights per
//    commanded joint (trainer/nn/ndp_head.h: g = y0 + goal_scale o_g,
//    w = weight_scale o_w), the DMP is rolled out from y0 = the joint positions
//    and dy0 = the joint velocities read from the raw observation at the
//    EnvSpec offsets, and the decision is that T-step plan y_1..y_T as the
//    per-step actions that execute it: a_k = (y_k - y_{k-1}) / action_scale
//    (y_0 = y0; [T][action_size], step-major), the joint-target deltas the env
//    applies, so the env's joint target follows the plan. These increments are
//    what the public NDP code's network outputs too (docs/RL.md).
//
// The policy's Gaussian (diag_gaussian.h) lives on this decision vector: for
// NDP-PPO the exploration noise is on the whole plan of one decision, every
// step of it executed.
#ifndef HNDP_RL_POLICY_NET_H_
#define HNDP_RL_POLICY_NET_H_

#include <memory>
#include <string>
#include <vector>

#include "hndp/dmp.h"
#include "hndp/rl/mlp.h"
#include "hndp/trainer/nn/ndp_head.h"

namespace hndp::rl {

enum class PolicyKind { kGaussianMlp, kNdp };

struct PolicySpec {
  PolicyKind kind = PolicyKind::kGaussianMlp;
  int observation_size = 0;
  int action_size = 0;
  std::vector<int> hidden = {100, 100};  // tanh
  // Initial gain of the output layer (orthogonal init; hidden layers use sqrt(2)).
  double output_gain = 1.0;
  // kGaussianMlp: actions per decision (1: PPO; T > 1: multi-action PPO).
  int action_steps = 1;

  // kNdp only.
  DmpSettings dmp;  // dof = action_size, points = T (decision length), n_basis = N, ...
  double control_period = 0.05;                              // [s] per env step (EnvSpec)
  double action_scale = 0.05;                                // [rad] per action unit (EnvSpec)
  int joint_position_offset = 0, joint_velocity_offset = 0;  // into the raw observation
  double goal_scale = 0.25;                                  // [rad] per goal output
  double weight_scale = 156.25;                              // forcing weight per weight output
};

// The NDP paper's settings for an env (T = 5, N = 5, 8 Euler sub-steps per
// point, tau = 1, scaled forcing; a_z = 25, 5 for throwing) with its offsets
// and rates, and our output scaling (docs/RL.md): goal_scale = T action_scale
// (a goal output of 1 is one plan's reach at full action), weight_scale =
// a_z^2 / 4 (the DMP's spring constant, so a weight output of 1 bends the plan
// about as much as (g - y0)), output_gain 0.1 (the first plans stay near the
// start, as the imitation trainer's head does).
PolicySpec NdpPolicySpec(int observation_size, int action_size, double control_period,
                         double action_scale, int joint_position_offset, int joint_velocity_offset,
                         double a_z = 25);

// Multi-action PPO: a Gaussian-MLP policy emitting `steps` actions per decision.
PolicySpec MultiActionPolicySpec(int observation_size, int action_size, int steps);

// Empty when usable, else a one-line explanation naming the field.
std::string PolicySpecError(const PolicySpec& spec);

// Env steps one decision lasts: 1 or T.
int DecisionSteps(const PolicySpec& spec);
// Values in one decision: action_size or T * action_size.
int DecisionSize(const PolicySpec& spec);

// The action of step k (0-based) of a decision (mean or sample): its k-th
// block of action_size values.
template <typename S>
const S* DecisionAction(const PolicySpec& spec, const S* decision, int k) {
  return decision + static_cast<long>(k) * spec.action_size;
}

template <typename S>
class PolicyNet {
 public:
  explicit PolicyNet(const PolicySpec& spec);  // throws std::invalid_argument
  const PolicySpec& spec() const { return spec_; }
  const Mlp<S>& mlp() const { return mlp_; }
  int param_count() const { return mlp_.param_count(); }
  int decision_size() const { return DecisionSize(spec_); }

  struct Workspace {
    typename Mlp<S>::Workspace mlp;
    std::vector<S> out, dout;  // MLP outputs / their gradients [batch][mlp out]
    std::vector<typename trainer::nn::NdpHead<S>::Workspace> head;  // one (NDP only)
    std::vector<S> y, dy;                                           // [T][dof]
    std::vector<S> y0;                                              // [dof]
  };
  Workspace MakeWorkspace() const;

  // mean [batch][decision_size] from the normalised observations (the MLP's
  // input) and the raw ones in double, as the env gives them (the NDP head's
  // y0, dy0 and goal, rounded to S as the runtime's Policy::InferState does:
  // y0 = S(q), dy0 = S(dq / k), g = S(q + goal_scale o), so an exported
  // policy plans the same bits from the same state).
  void Forward(const S* params, const S* obs_norm, const double* obs_raw, int batch, Workspace& ws,
               S* mean) const;
  // Adds dL/dparams given dL/dmean of the last Forward.
  void Backward(const S* params, const S* obs_norm, const double* obs_raw, int batch,
                const S* dmean, Workspace& ws, S* dparams) const;

  void Initialize(trainer::Rng& rng, S* params) const;

 private:
  // Sample b's DMP plan (from the MLP outputs in ws.out) into ws.y, its y0 into ws.y0.
  void RollOut(int b, const double* obs_raw, Workspace& ws) const;

  PolicySpec spec_;
  Mlp<S> mlp_;
  std::unique_ptr<trainer::nn::NdpHead<S>> head_;
};

extern template class PolicyNet<float>;
extern template class PolicyNet<double>;

}  // namespace hndp::rl

#endif  // HNDP_RL_POLICY_NET_H_
