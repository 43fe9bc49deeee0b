#include "hndp/rl/ppo_agent.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "hndp/rl/diag_gaussian.h"
#include "hndp/rl/gae.h"
#include "hndp/rl/policy_targets.h"
#include "state_bytes.h"

namespace hndp::rl {

namespace {

constexpr char kAgentMagic[8] = {'H', 'N', 'D', 'P', 'R', 'L', 'A', 'G'};
constexpr uint32_t kAgentStateVersion = 1;

const PolicySpec& CheckedSpec(const PolicySpec& policy, const PpoOptions& options) {
  if (std::string e = PolicySpecError(policy); !e.empty()) throw std::invalid_argument(e);
  if (std::string e = PpoOptionsError(options, policy); !e.empty()) throw std::invalid_argument(e);
  return policy;
}

trainer::nn::AdamOptions AdamFor(double learning_rate, double epsilon) {
  trainer::nn::AdamOptions a;
  a.learning_rate = learning_rate;
  a.epsilon = epsilon;
  a.max_grad_norm = 0;  // clipped here, as torch.nn.utils.clip_grad_norm_ does
  return a;
}

// torch.nn.utils.clip_grad_norm_: scale by max / (norm + 1e-6) when that is < 1.
double ClipGradNorm(std::vector<float>& grad, double max_norm) {
  double n2 = 0;
  for (float g : grad) n2 += double(g) * g;
  const double norm = std::sqrt(n2);
  if (max_norm > 0) {
    const double coef = max_norm / (norm + 1e-6);
    if (coef < 1)
      for (float& g : grad) g = float(g * coef);
  }
  return norm;
}

// Fisher-Yates with the agent's stream.
void Shuffle(trainer::Rng& rng, std::vector<int>& v) {
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.Next() % i]);
}

}  // namespace

std::string PpoOptionsError(const PpoOptions& o, const PolicySpec& policy) {
  if (!(o.learning_rate > 0)) return "ppo: learning_rate must be > 0";
  if (!(o.adam_epsilon > 0)) return "ppo: adam_epsilon must be > 0";
  if (!(o.max_grad_norm >= 0)) return "ppo: max_grad_norm must be >= 0";
  if (!(o.loss.clip > 0)) return "ppo: clip must be > 0";
  if (o.epochs < 1) return "ppo: epochs must be >= 1";
  if (o.minibatches < 1) return "ppo: minibatches must be >= 1";
  if (!(o.gamma > 0 && o.gamma <= 1)) return "ppo: gamma must be in (0, 1]";
  if (!(o.gae_lambda >= 0 && o.gae_lambda <= 1)) return "ppo: gae_lambda must be in [0, 1]";
  if (!(o.observation_clip > 0) || !(o.return_clip > 0)) return "ppo: normaliser clips must be > 0";
  if (o.envs < 1) return "ppo: envs must be >= 1";
  if (o.steps_per_env < 1) return "ppo: steps_per_env must be >= 1";
  if (o.steps_per_env % DecisionSteps(policy) != 0)
    return "ppo: steps_per_env must be a multiple of the decision length T = " +
           std::to_string(DecisionSteps(policy));
  for (int h : o.value_hidden)
    if (h < 1) return "ppo: value_hidden sizes must be >= 1";
  if (!std::isfinite(o.initial_log_std)) return "ppo: initial_log_std must be finite";
  return {};
}

PpoAgent::PpoAgent(const PolicySpec& policy, const PpoOptions& options, uint64_t seed)
    : options_(options),
      model_(CheckedSpec(policy, options), options.value_hidden),
      params_(model_.param_count()),
      grad_(model_.param_count()),
      adam_(model_.param_count(), AdamFor(options.learning_rate, options.adam_epsilon)),
      obs_norm_(policy.observation_size, options.observation_clip),
      ret_norm_(options.envs, options.gamma, options.return_clip),
      rng_(seed),
      ws_(model_.MakeWorkspace()) {
  model_.Initialize(rng_, options.initial_log_std, params_.data());
}

void PpoAgent::NormalizeObservations(const double* obs_raw, int n, float* obs_norm) const {
  if (options_.normalize_observations) {
    obs_norm_.Normalize(obs_raw, n, obs_norm);
    return;
  }
  const size_t size = size_t(n) * model_.policy().spec().observation_size;
  for (size_t i = 0; i < size; ++i) obs_norm[i] = float(obs_raw[i]);
}

void PpoAgent::SampleDecision(const float* mean, float* decision) {
  const int dim = decision_size();
  const float* ls = log_std();
  for (int d = 0; d < dim; d += 2) {
    double a, b;
    rng_.NormalPair(&a, &b);
    decision[d] = mean[d] + std::exp(ls[d]) * float(a);
    if (d + 1 < dim) decision[d + 1] = mean[d + 1] + std::exp(ls[d + 1]) * float(b);
  }
}

void PpoAgent::Act(const float* obs_norm, const double* obs_raw, int n, bool deterministic,
                   float* decision, float* log_prob, float* value) {
  const int dim = decision_size();
  mb_decision_.resize(size_t(n) * dim);
  model_.Evaluate(params_.data(), obs_norm, obs_raw, n, ws_, mb_decision_.data(), value);
  for (int i = 0; i < n; ++i) {
    const float* mean = mb_decision_.data() + size_t(i) * dim;
    float* x = decision + size_t(i) * dim;
    if (deterministic)
      std::copy(mean, mean + dim, x);
    else
      SampleDecision(mean, x);
    if (log_prob) log_prob[i] = GaussianLogProb(dim, mean, log_std(), x);
  }
}

void PpoAgent::Values(const float* obs_norm, const double* obs_raw, int n, float* value) {
  model_.Evaluate(params_.data(), obs_norm, obs_raw, n, ws_, nullptr, value);
}

void PpoAgent::MeanDecisions(const double* obs_raw, int n, float* mean) {
  const int obs = policy_spec().observation_size;
  mb_obs_norm_.resize(size_t(n) * obs);
  NormalizeObservations(obs_raw, n, mb_obs_norm_.data());
  model_.Evaluate(params_.data(), mb_obs_norm_.data(), obs_raw, n, ws_, mean, nullptr);
}

void PpoAgent::Label(PolicyDataset* data) {
  if (data->observation_size != policy_spec().observation_size)
    throw std::invalid_argument("label: dataset observation_size " +
                                std::to_string(data->observation_size) + " != policy's " +
                                std::to_string(policy_spec().observation_size));
  data->decision_size = decision_size();
  data->mean.resize(size_t(data->size()) * decision_size());
  MeanDecisions(data->obs_raw.data(), data->size(), data->mean.data());
  data->log_std.clear();
  for (int i = 0; i < data->size(); ++i)
    data->log_std.insert(data->log_std.end(), log_std(), log_std() + decision_size());
}

void PolicyDataset::Append(const PolicyDataset& other) {
  if (observation_size == 0 && decision_size == 0) {
    observation_size = other.observation_size;
    decision_size = other.decision_size;
  }
  if (other.observation_size != observation_size || other.decision_size != decision_size)
    throw std::invalid_argument("dataset: appending a dataset of other sizes");
  obs_raw.insert(obs_raw.end(), other.obs_raw.begin(), other.obs_raw.end());
  mean.insert(mean.end(), other.mean.begin(), other.mean.end());
  log_std.insert(log_std.end(), other.log_std.begin(), other.log_std.end());
}

void PpoAgent::GatherMinibatch(const Rollout& r, const int* rows, int count,
                               const std::vector<float>& advantage,
                               const std::vector<double>& ret) {
  const int obs = r.observation_size, dim = r.decision_size;
  mb_obs_norm_.resize(size_t(count) * obs);
  mb_obs_raw_.resize(size_t(count) * obs);
  mb_decision_.resize(size_t(count) * dim);
  mb_old_log_prob_.resize(count);
  mb_adv_.resize(count);
  mb_old_value_.resize(count);
  mb_ret_.resize(count);
  for (int i = 0; i < count; ++i) {
    const size_t j = size_t(rows[i]);
    std::copy_n(r.obs_norm.begin() + j * obs, obs, mb_obs_norm_.begin() + size_t(i) * obs);
    std::copy_n(r.obs_raw.begin() + j * obs, obs, mb_obs_raw_.begin() + size_t(i) * obs);
    std::copy_n(r.decision.begin() + j * dim, dim, mb_decision_.begin() + size_t(i) * dim);
    mb_old_log_prob_[i] = r.log_prob[j];
    mb_adv_[i] = advantage[j];
    mb_old_value_[i] = float(r.value[j]);
    mb_ret_[i] = float(ret[j]);
  }
}

UpdateStats PpoAgent::Update(const Rollout& r, int64_t total_updates,
                             const UpdateTargets* targets) {
  const int n = r.size(), dim = decision_size(), obs = policy_spec().observation_size;
  if (r.observation_size != obs || r.decision_size != dim)
    throw std::invalid_argument("ppo update: the rollout's sizes do not match the policy");
  const int minibatch_size = n / options_.minibatches;
  if (minibatch_size < 1)
    throw std::invalid_argument("ppo update: " + std::to_string(n) + " transitions cannot fill " +
                                std::to_string(options_.minibatches) + " minibatches");
  if (targets && targets->kl_mean && targets->kl_mean->size() != size_t(n) * dim)
    throw std::invalid_argument("ppo update: kl_mean must hold one decision per transition");

  // GAE per env, then advantages normalised over the whole rollout (unbiased std + 1e-5).
  std::vector<double> adv(n), ret(n);
  for (int e = 0; e < r.env_count(); ++e) {
    const int b = r.env_begin[e], m = r.env_begin[e + 1] - b;
    ComputeGae(m, r.reward.data() + b, r.discount.data() + b, r.mask.data() + b, r.value.data() + b,
               r.last_value[e], options_.gae_lambda, adv.data() + b, ret.data() + b);
  }
  double mean = 0, var = 0;
  for (double a : adv) mean += a;
  mean /= n;
  for (double a : adv) var += (a - mean) * (a - mean);
  const double std = n > 1 ? std::sqrt(var / (n - 1)) : 0.0;
  std::vector<float> adv_norm(n);
  for (int i = 0; i < n; ++i) adv_norm[i] = float((adv[i] - mean) / (std + 1e-5));

  double lr = options_.learning_rate;
  if (options_.linear_lr_decay && total_updates > 0)
    lr = options_.learning_rate * (1.0 - double(updates_) / double(total_updates));
  adam_.set_learning_rate(lr);

  const PolicyDataset* bc = targets ? targets->bc : nullptr;
  const int bc_n = bc ? bc->size() : 0;
  const int count = n / minibatch_size;
  int bc_size = bc_n / count;
  if (bc && targets->bc_minibatch > 0) bc_size = std::min(bc_size, targets->bc_minibatch);
  if (bc && bc_size < 1)
    throw std::invalid_argument("ppo update: the L_BC dataset has fewer states than minibatches");
  if (bc && bc->mean.size() != size_t(bc_n) * dim)
    throw std::invalid_argument("ppo update: the L_BC dataset has no target means");

  UpdateStats stats;
  stats.learning_rate = lr;
  std::vector<int> order(n), bc_order(bc_n);
  for (int epoch = 0; epoch < options_.epochs; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    Shuffle(rng_, order);
    if (bc) {
      std::iota(bc_order.begin(), bc_order.end(), 0);
      Shuffle(rng_, bc_order);
    }
    for (int mb = 0; mb < count; ++mb) {
      const int* rows = order.data() + size_t(mb) * minibatch_size;
      GatherMinibatch(r, rows, minibatch_size, adv_norm, ret);
      PpoBatch<float> batch{minibatch_size,       mb_obs_norm_.data(),     mb_obs_raw_.data(),
                            mb_decision_.data(),  mb_old_log_prob_.data(), mb_adv_.data(),
                            mb_old_value_.data(), mb_ret_.data()};
      PpoExtras<float> extras;
      if (targets && targets->kl_mean && targets->kl_alpha != 0) {
        mb_kl_mean_.resize(size_t(minibatch_size) * dim);
        for (int i = 0; i < minibatch_size; ++i)
          std::copy_n(targets->kl_mean->begin() + size_t(rows[i]) * dim, dim,
                      mb_kl_mean_.begin() + size_t(i) * dim);
        extras.kl_mean = mb_kl_mean_.data();
        extras.kl_log_std = targets->kl_log_std.data();
        extras.kl_alpha = targets->kl_alpha;
      }
      if (bc) {
        const int* bc_rows = bc_order.data() + size_t(mb) * bc_size;
        bc_obs_raw_.resize(size_t(bc_size) * obs);
        bc_obs_norm_.resize(size_t(bc_size) * obs);
        bc_mean_.resize(size_t(bc_size) * dim);
        for (int i = 0; i < bc_size; ++i) {
          std::copy_n(bc->obs_raw.begin() + size_t(bc_rows[i]) * obs, obs,
                      bc_obs_raw_.begin() + size_t(i) * obs);
          std::copy_n(bc->mean.begin() + size_t(bc_rows[i]) * dim, dim,
                      bc_mean_.begin() + size_t(i) * dim);
        }
        NormalizeObservations(bc_obs_raw_.data(), bc_size, bc_obs_norm_.data());
        extras.bc_count = bc_size;
        extras.bc_obs_norm = bc_obs_norm_.data();
        extras.bc_obs_raw = bc_obs_raw_.data();
        extras.bc_target_mean = bc_mean_.data();
        extras.bc_coef = targets->bc_coef;
      }
      const PpoLossTerms t =
          model_.Gradient(params_.data(), batch, options_.loss, extras, ws_, grad_.data());
      stats.grad_norm += ClipGradNorm(grad_, options_.max_grad_norm);
      adam_.Step(params_.data(), grad_.data());
      stats.action_loss += t.action_loss;
      stats.value_loss += t.value_loss;
      stats.entropy += t.entropy;
      stats.kl_loss += t.kl_loss;
      stats.bc_loss += t.bc_loss;
      stats.clip_fraction += t.clip_fraction;
      stats.approx_kl += t.approx_kl;
      ++stats.minibatch_steps;
    }
  }
  const double k = 1.0 / stats.minibatch_steps;
  for (double* v : {&stats.action_loss, &stats.value_loss, &stats.entropy, &stats.kl_loss,
                    &stats.bc_loss, &stats.clip_fraction, &stats.approx_kl, &stats.grad_norm})
    *v *= k;
  ++updates_;
  return stats;
}

DistillStats PpoAgent::Distill(const PolicyDataset& data, const DistillOptions& o) {
  const int n = data.size(), dim = decision_size(), obs = policy_spec().observation_size;
  if (data.observation_size != obs || data.decision_size != dim ||
      data.mean.size() != size_t(n) * dim ||
      (o.loss == DistillLoss::kKl && data.log_std.size() != size_t(n) * dim))
    throw std::invalid_argument("distill: the dataset's sizes do not match the policy");
  if (o.epochs < 1 || o.minibatch_size < 1 || !(o.learning_rate > 0))
    throw std::invalid_argument("distill: epochs, minibatch_size and learning_rate must be > 0");
  if (n < 1) throw std::invalid_argument("distill: the dataset is empty");
  if (o.update_observation_statistics && options_.normalize_observations)
    obs_norm_.stats().Update(data.obs_raw.data(), n);

  trainer::nn::Adam adam(model_.param_count(), AdamFor(o.learning_rate, options_.adam_epsilon));
  const int size = std::min(o.minibatch_size, n), count = n / size;
  std::vector<int> order(n);
  std::vector<double> raw(size_t(size) * obs);
  DistillStats stats;
  const float* ls = params_.data() + model_.log_std_offset();
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    Shuffle(rng_, order);
    double epoch_loss = 0;
    for (int mb = 0; mb < count; ++mb) {
      const int* rows = order.data() + size_t(mb) * size;
      bc_mean_.resize(size_t(size) * dim);
      mb_target_log_std_.resize(size_t(size) * dim);
      for (int i = 0; i < size; ++i) {
        std::copy_n(data.obs_raw.begin() + size_t(rows[i]) * obs, obs,
                    raw.begin() + size_t(i) * obs);
        std::copy_n(data.mean.begin() + size_t(rows[i]) * dim, dim,
                    bc_mean_.begin() + size_t(i) * dim);
        if (o.loss == DistillLoss::kKl)
          std::copy_n(data.log_std.begin() + size_t(rows[i]) * dim, dim,
                      mb_target_log_std_.begin() + size_t(i) * dim);
      }
      bc_obs_norm_.resize(raw.size());
      NormalizeObservations(raw.data(), size, bc_obs_norm_.data());
      std::fill(grad_.begin(), grad_.end(), 0.0f);
      ws_.mean.resize(size_t(size) * dim);
      model_.policy().Forward(params_.data(), bc_obs_norm_.data(), raw.data(), size, ws_.policy,
                              ws_.mean.data());
      ws_.dmean.assign(size_t(size) * dim, 0.0f);
      const GaussianTargets<float> q{size, dim, bc_mean_.data(), mb_target_log_std_.data(), dim};
      const double loss =
          o.loss == DistillLoss::kKl
              ? KlFromTargets(q, ws_.mean.data(), ls, 1.0, ws_.dmean.data(),
                              grad_.data() + model_.log_std_offset())
              : BehaviourCloningLoss(q, decision_steps(), ws_.mean.data(), 1.0, ws_.dmean.data());
      model_.policy().Backward(params_.data(), bc_obs_norm_.data(), raw.data(), size,
                               ws_.dmean.data(), ws_.policy, grad_.data());
      ClipGradNorm(grad_, o.max_grad_norm);
      adam.Step(params_.data(), grad_.data());
      epoch_loss += loss;
      ++stats.minibatch_steps;
    }
    epoch_loss /= count;
    if (epoch == 0) stats.first_epoch_loss = epoch_loss;
    stats.last_epoch_loss = epoch_loss;
  }
  return stats;
}

void PpoAgent::CopyPolicyFrom(const PpoAgent& other) {
  if (other.model_.param_count() != model_.param_count() ||
      other.model_.value_offset() != model_.value_offset() ||
      other.policy_spec().observation_size != policy_spec().observation_size)
    throw std::invalid_argument("copy policy: the two agents' policies differ in shape");
  std::copy_n(other.params_.begin(), model_.value_offset(), params_.begin());
  obs_norm_.stats() = other.obs_norm_.stats();
}

std::string PpoAgent::SaveState() const {
  detail::ByteWriter w(kAgentMagic);
  w.Put<uint32_t>(kAgentStateVersion);
  w.Put<uint32_t>(uint32_t(policy_spec().kind));
  w.Put<uint64_t>(uint64_t(decision_size()));
  w.PutArray(params_);
  w.Put<int64_t>(adam_.steps());
  w.PutArray(adam_.first_moment());
  w.PutArray(adam_.second_moment());
  const RunningMeanStd& o = obs_norm_.stats();
  w.PutArray(o.mean);
  w.PutArray(o.var);
  w.Put<double>(o.count);
  const RunningMeanStd& rs = ret_norm_.stats();
  w.Put<double>(rs.mean[0]);
  w.Put<double>(rs.var[0]);
  w.Put<double>(rs.count);
  w.PutArray(ret_norm_.returns());
  for (uint64_t s : rng_.state()) w.Put<uint64_t>(s);
  w.Put<int64_t>(updates_);
  return w.Finish();
}

void PpoAgent::LoadState(const std::string& bytes) {
  detail::ByteReader r(bytes, kAgentMagic, "agent state");
  if (const uint32_t v = r.Get<uint32_t>(); v != kAgentStateVersion)
    r.Fail("version " + std::to_string(v) + ", this build reads " +
           std::to_string(kAgentStateVersion));
  if (r.Get<uint32_t>() != uint32_t(policy_spec().kind)) r.Fail("policy kind differs");
  if (r.Get<uint64_t>() != uint64_t(decision_size())) r.Fail("decision size differs");
  const size_t np = params_.size(), obs = size_t(policy_spec().observation_size);
  std::vector<float> params = r.GetArray<float>(np, "parameters");
  const int64_t steps = r.Get<int64_t>();
  std::vector<float> m = r.GetArray<float>(np, "adam first moment");
  std::vector<float> v = r.GetArray<float>(np, "adam second moment");
  RunningMeanStd o{int(obs)};
  o.mean = r.GetArray<double>(obs, "observation mean");
  o.var = r.GetArray<double>(obs, "observation variance");
  o.count = r.Get<double>();
  RunningMeanStd rs(1);
  rs.mean[0] = r.Get<double>();
  rs.var[0] = r.Get<double>();
  rs.count = r.Get<double>();
  std::vector<double> rets = r.GetArray<double>(ret_norm_.returns().size(), "env returns");
  std::array<uint64_t, 4> rng;
  for (uint64_t& s : rng) s = r.Get<uint64_t>();
  const int64_t updates = r.Get<int64_t>();
  r.ExpectEnd();
  if (steps < 0 || updates < 0) r.Fail("negative step count");
  // Everything read and checked: commit.
  params_ = std::move(params);
  adam_.Restore(steps, std::move(m), std::move(v));
  obs_norm_.stats() = std::move(o);
  ret_norm_.stats() = std::move(rs);
  ret_norm_.returns() = std::move(rets);
  rng_ = trainer::Rng::FromState(rng);
  updates_ = updates;
}

}  // namespace hndp::rl
