// Rollout collection over several environments (rl/env.h) and the batch of
// transitions one PPO update learns from (docs/RL.md, "Learning").
//
// The envs step in lock-step (one batch of observations per env step, as the
// public PPO's vectorised envs, which its normalisers rely on). A transition
// is one decision of the policy (policy_net.h): one env step for PPO, T env
// steps for NDP-PPO, whose reward is the discounted sum
// r_t + gamma r_{t+1} + ... + gamma^{k-1} r_{t+k-1} of the (scaled) step
// rewards and whose discount is gamma^k. A decision ends early when its
// episode does (mask 0: no bootstrap) or when the rollout does (bootstrapped
// from the value of the state reached; the next rollout plans anew there).
#ifndef HNDP_RL_ROLLOUT_H_
#define HNDP_RL_ROLLOUT_H_

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "hndp/rl/env.h"
#include "hndp/trainer/rng.h"

namespace hndp::rl {

class PpoAgent;

// Draws one context (EnvSpec::context_size values) for a new episode, e.g.
// uniformly in a region. The generator is the collector's, so that a
// checkpoint holds it.
using ContextSampler = std::function<void(trainer::Rng& rng, std::span<double> context)>;

// Uniform in the EnvSpec's documented context range.
ContextSampler UniformContexts(const EnvSpec& spec);

struct EpisodeStats {
  int env = 0;                  // index of the env that ran it
  std::vector<double> context;  // its context
  double return_sum = 0;        // sum of the raw (unscaled) rewards
  bool success = false;         // the task's success criterion at the episode's last step
  int length = 0;               // env steps
};

// Transitions, env by env: env e's are rows [env_begin[e], env_begin[e+1]) in time order.
struct Rollout {
  int observation_size = 0, decision_size = 0;
  std::vector<int> env_begin;
  std::vector<double> obs_raw;     // [n][obs]
  std::vector<float> obs_norm;     // [n][obs], normalised when observed
  std::vector<float> decision;     // [n][decision_size], the sampled decision
  std::vector<float> log_prob;     // [n] of the decision when sampled
  std::vector<double> value;       // [n] V(obs) when sampled
  std::vector<double> reward;      // [n] discounted sum of the decision's scaled step rewards
  std::vector<double> discount;    // [n] gamma^k for a decision of k env steps
  std::vector<double> mask;        // [n] 0 when the episode ended within the decision
  std::vector<double> last_value;  // [envs] V of the state after each env's last transition
  int64_t env_steps = 0;           // env steps taken (all envs)

  int size() const { return env_begin.empty() ? 0 : env_begin.back(); }
  int env_count() const { return env_begin.empty() ? 0 : int(env_begin.size()) - 1; }
};

class RolloutCollector {
 public:
  // The envs must share one EnvSpec (sizes); throws std::invalid_argument.
  RolloutCollector(std::vector<Env*> envs, ContextSampler sampler, uint64_t seed);

  int env_count() const { return int(envs_.size()); }
  const EnvSpec& spec() const { return envs_.front()->spec(); }

  // Runs steps_per_env lock-step env steps on every env with the agent's
  // stochastic policy, updating the agent's normalisers; replaces *rollout.
  // Episodes that end are appended to *finished (may be null). An episode
  // ending at the last step is reset by the next Collect.
  void Collect(PpoAgent& agent, int steps_per_env, Rollout* rollout,
               std::vector<EpisodeStats>* finished);

  // True while an episode is running (a checkpoint cannot hold an env's state).
  bool episode_in_progress() const;

  // The context generator and episode bookkeeping as bytes; SaveState throws
  // std::logic_error while an episode is in progress, LoadState
  // std::runtime_error on foreign or corrupted bytes.
  std::string SaveState() const;
  void LoadState(const std::string& bytes);

 private:
  struct EnvSlot;
  std::vector<Env*> envs_;
  ContextSampler sampler_;
  trainer::Rng rng_;
  std::vector<unsigned char> running_;  // per env: an episode is in progress
  std::vector<EpisodeStats> episode_;   // per env: the running episode so far
  std::vector<double> raw_;             // [envs][obs] current raw observations
  std::vector<float> norm_;             // [envs][obs] their normalised values
};

// One episode with the agent's mean policy (no exploration, normalisers read
// but not updated), for evaluation.
EpisodeStats RunEvaluationEpisode(PpoAgent& agent, Env& env, std::span<const double> context);

}  // namespace hndp::rl

#endif  // HNDP_RL_ROLLOUT_H_
