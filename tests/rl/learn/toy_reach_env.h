// A toy rl::Env for the learning tests, no physics engine: `dof` joints whose
// positions follow their targets through a first-order servo, the targets
// moved by the actions exactly as the Jaco envs move theirs
// (q_target = clip(q_target + action_scale * clip(a, -1, 1))). The context is
// a goal posture; the observation is [q, dq, goal]. Reward per step
// -||q - goal||; success: within 0.1 rad of the goal at the episode's end.
#ifndef HNDP_TESTS_RL_LEARN_TOY_REACH_ENV_H_
#define HNDP_TESTS_RL_LEARN_TOY_REACH_ENV_H_

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "hndp/rl/env.h"

namespace hndp::rl::test {

class ToyReachEnv : public Env {
 public:
  explicit ToyReachEnv(int dof, double goal_range = 0.6) : dof_(dof) {
    spec_.task = "toy_reach";
    spec_.observation_size = 3 * dof;
    spec_.action_size = dof;
    spec_.episode_steps = 50;
    spec_.control_period = 0.05;
    spec_.action_scale = 0.05;
    spec_.joint_position_offset = 0;
    spec_.joint_velocity_offset = dof;
    spec_.context_size = dof;
    spec_.context_low.assign(dof, -goal_range);
    spec_.context_high.assign(dof, goal_range);
    for (int i = 0; i < dof; ++i) spec_.context_names.push_back("goal_" + std::to_string(i));
    q_.resize(dof);
    dq_.resize(dof);
    target_.resize(dof);
    goal_.resize(dof);
  }
  const EnvSpec& spec() const override { return spec_; }

  void Reset(std::span<const double> context, std::span<double> observation) override {
    std::fill(q_.begin(), q_.end(), 0.0);
    std::fill(dq_.begin(), dq_.end(), 0.0);
    std::fill(target_.begin(), target_.end(), 0.0);
    std::copy(context.begin(), context.end(), goal_.begin());
    step_ = 0;
    Observe(observation);
  }

  StepResult Step(std::span<const double> action, std::span<double> observation) override {
    for (int i = 0; i < dof_; ++i) {
      const double a = std::clamp(action[i], -1.0, 1.0);
      target_[i] = std::clamp(target_[i] + spec_.action_scale * a, -3.0, 3.0);
      const double q = q_[i] + 0.6 * (target_[i] - q_[i]);
      dq_[i] = (q - q_[i]) / spec_.control_period;
      q_[i] = q;
    }
    ++step_;
    Observe(observation);
    StepResult r;
    const double d = Distance();
    r.reward = -d;
    r.done = step_ >= spec_.episode_steps;
    r.success = d < 0.1;
    return r;
  }

  double Distance() const {
    double d2 = 0;
    for (int i = 0; i < dof_; ++i) d2 += (q_[i] - goal_[i]) * (q_[i] - goal_[i]);
    return std::sqrt(d2);
  }

 private:
  void Observe(std::span<double> o) const {
    for (int i = 0; i < dof_; ++i) {
      o[i] = q_[i];
      o[dof_ + i] = dq_[i];
      o[2 * dof_ + i] = goal_[i];
    }
  }

  int dof_;
  EnvSpec spec_;
  std::vector<double> q_, dq_, target_, goal_;
  int step_ = 0;
};

}  // namespace hndp::rl::test

#endif  // HNDP_TESTS_RL_LEARN_TOY_REACH_ENV_H_
