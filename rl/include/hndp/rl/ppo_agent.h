// A PPO learner (docs/RL.md, "Learning"): the networks (ppo_model.h), Adam,
// the observation and return normalisers, and one random stream, with the
// public pytorch-a2c-ppo-acktr PPO's update: advantages by GAE(lambda),
// normalised over the rollout; `epochs` passes, each over a fresh seeded
// shuffle cut into minibatches of n / minibatches transitions (the remainder
// is dropped, as torch's BatchSampler(drop_last=True) does); per minibatch the
// loss gradient is clipped to a global norm and Adam steps, with the learning
// rate decayed linearly over the run.
//
// The same class trains H-NDP's local and global policies and DnC's: the
// UpdateTargets add alpha KL(pi || pi_g) or L_BC to every minibatch loss, and
// Distill() fits the policy to other policies' decisions (policy_targets.h).
#ifndef HNDP_RL_PPO_AGENT_H_
#define HNDP_RL_PPO_AGENT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "hndp/rl/normalizer.h"
#include "hndp/rl/policy_net.h"
#include "hndp/rl/ppo_model.h"
#include "hndp/rl/rollout.h"
#include "hndp/trainer/nn/adam.h"
#include "hndp/trainer/rng.h"

namespace hndp::rl {

struct PpoOptions {
  double learning_rate = 3e-4;
  bool linear_lr_decay = true;  // lr_j = lr (1 - j / total_updates) at update j
  double adam_epsilon = 1e-5;
  double max_grad_norm = 0.5;  // global norm over all parameters (0 = off)
  PpoLossOptions loss;         // clip 0.1, value coef 0.5, entropy coef 0.01, value clipping
  int epochs = 10;
  int minibatches = 32;
  double gamma = 0.99, gae_lambda = 0.95;
  bool normalize_observations = true, normalize_returns = true;
  double observation_clip = 10, return_clip = 10;
  int envs = 10;           // rollout: envs x steps_per_env env steps per update
  int steps_per_env = 50;  // a multiple of the decision length T for NDP-PPO
  std::vector<int> value_hidden = {100, 100};
  double initial_log_std = 0;
};

// Empty when usable, else a one-line explanation naming the option.
std::string PpoOptionsError(const PpoOptions& options, const PolicySpec& policy);

// States (raw observations) and the Gaussian of the policy that visited each
// (a local's, for L_BC and distillation).
struct PolicyDataset {
  int observation_size = 0, decision_size = 0;
  std::vector<double> obs_raw;  // [n][obs]
  std::vector<float> mean;      // [n][decision_size]
  std::vector<float> log_std;   // [n][decision_size] (the KL's; L_BC reads only the means)
  int size() const { return observation_size ? int(obs_raw.size()) / observation_size : 0; }
  // Appends another dataset of the same sizes.
  void Append(const PolicyDataset& other);
};

// What an H-NDP update adds to PPO's loss (both optional).
struct UpdateTargets {
  // Local policy: + kl_alpha * KL(pi || pi_g) on the rollout's own states;
  // kl_mean is pi_g's decision mean at every rollout transition [n][D].
  const std::vector<float>* kl_mean = nullptr;
  std::vector<float> kl_log_std;  // pi_g's log_std [D]
  double kl_alpha = 0;
  // Global policy: + bc_coef * L_BC on these states (the locals'). Each
  // epoch draws a fresh shuffle of them; a minibatch takes the next
  // bc.size() / minibatches of it, at most bc_minibatch (0: no cap).
  const PolicyDataset* bc = nullptr;
  double bc_coef = 1;
  int bc_minibatch = 0;
};

struct UpdateStats {
  double action_loss = 0, value_loss = 0, entropy = 0, kl_loss = 0, bc_loss = 0;
  double clip_fraction = 0, approx_kl = 0;
  double grad_norm = 0;  // before clipping, mean over the minibatch steps
  double learning_rate = 0;
  int minibatch_steps = 0;
};

enum class DistillLoss {
  kMeanSquared,  // L_BC on the means (H-NDP's global NDP)
  kKl,           // KL(pi_target || pi) on means and log_std (DnC's distillation)
};

struct DistillOptions {
  DistillLoss loss = DistillLoss::kKl;
  int epochs = 30;  // DnC's released schedule
  int minibatch_size = 64;
  double learning_rate = 3e-4;
  double max_grad_norm = 0.5;
  // First merge the dataset's states into the observation statistics (a
  // global policy that never collected its own rollouts has none).
  bool update_observation_statistics = false;
};

struct DistillStats {
  double first_epoch_loss = 0, last_epoch_loss = 0;
  int minibatch_steps = 0;
};

class PpoAgent {
 public:
  // Throws std::invalid_argument naming a bad spec field or option.
  PpoAgent(const PolicySpec& policy, const PpoOptions& options, uint64_t seed);

  const PolicySpec& policy_spec() const { return model_.policy().spec(); }
  const PpoOptions& options() const { return options_; }
  const PpoModel<float>& model() const { return model_; }
  int decision_size() const { return model_.decision_size(); }
  int decision_steps() const { return DecisionSteps(policy_spec()); }
  const std::vector<float>& parameters() const { return params_; }
  std::vector<float>& mutable_parameters() { return params_; }
  const float* log_std() const { return params_.data() + model_.log_std_offset(); }
  int64_t updates() const { return updates_; }
  trainer::Rng& rng() { return rng_; }

  ObservationNormalizer& observation_normalizer() { return obs_norm_; }
  const ObservationNormalizer& observation_normalizer() const { return obs_norm_; }
  ReturnNormalizer& return_normalizer() { return ret_norm_; }

  // Normalised observations with the current statistics (no update).
  void NormalizeObservations(const double* obs_raw, int n, float* obs_norm) const;

  // Decisions for n states: sampled (or the mean when deterministic) [n][D],
  // their log-probabilities [n] and values [n] (either may be null).
  void Act(const float* obs_norm, const double* obs_raw, int n, bool deterministic, float* decision,
           float* log_prob, float* value);
  void Values(const float* obs_norm, const double* obs_raw, int n, float* value);
  // The policy's decision means at raw states, normalised with the current
  // statistics: another policy's targets (KL, L_BC), evaluation.
  void MeanDecisions(const double* obs_raw, int n, float* mean);
  // The same for every state in a dataset, filling its means and log_stds.
  void Label(PolicyDataset* data);

  // One PPO update on the rollout (GAE, then epochs x minibatches). The
  // learning rate decays linearly over total_updates (<= 0: constant).
  UpdateStats Update(const Rollout& rollout, int64_t total_updates,
                     const UpdateTargets* targets = nullptr);

  // Supervised fit of the policy (mean, and log_std for kKl) to a dataset,
  // with its own Adam (fresh each call). The value net is untouched.
  DistillStats Distill(const PolicyDataset& data, const DistillOptions& options);

  // Copies the policy (mean network, log_std, observation statistics) from an
  // agent with the same policy spec: DnC resets its locals to the global.
  void CopyPolicyFrom(const PpoAgent& other);

  // The full learner state as bytes (parameters, Adam moments and step,
  // normaliser statistics, the random stream, the update count), so a run
  // resumed from it continues bit for bit. LoadState throws
  // std::runtime_error naming what does not match (magic, version, sizes,
  // checksum) and changes nothing then.
  std::string SaveState() const;
  void LoadState(const std::string& bytes);

 private:
  void GatherMinibatch(const Rollout& r, const int* rows, int count,
                       const std::vector<float>& advantage, const std::vector<double>& ret);
  void SampleDecision(const float* mean, float* decision);

  PpoOptions options_;
  PpoModel<float> model_;
  std::vector<float> params_, grad_;
  trainer::nn::Adam adam_;
  ObservationNormalizer obs_norm_;
  ReturnNormalizer ret_norm_;
  trainer::Rng rng_;
  int64_t updates_ = 0;
  PpoModel<float>::Workspace ws_;
  // Minibatch buffers.
  std::vector<float> mb_obs_norm_, mb_decision_, mb_old_log_prob_, mb_adv_, mb_old_value_, mb_ret_,
      mb_kl_mean_, mb_target_log_std_, bc_obs_norm_, bc_mean_;
  std::vector<double> mb_obs_raw_, bc_obs_raw_;
};

}  // namespace hndp::rl

#endif  // HNDP_RL_PPO_AGENT_H_
