#include "hndp/rl/rollout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hndp/rl/ppo_agent.h"
#include "state_bytes.h"

namespace hndp::rl {

namespace {
constexpr char kCollectorMagic[8] = {'H', 'N', 'D', 'P', 'R', 'L', 'C', 'O'};
constexpr uint32_t kCollectorStateVersion = 1;
}  // namespace

ContextSampler UniformContexts(const EnvSpec& spec) {
  const std::vector<double> lo = spec.context_low, hi = spec.context_high;
  if (lo.size() != size_t(spec.context_size) || hi.size() != size_t(spec.context_size))
    throw std::invalid_argument("contexts: the env spec's context range needs context_size values");
  return [lo, hi](trainer::Rng& rng, std::span<double> context) {
    for (size_t i = 0; i < context.size(); ++i) context[i] = rng.Uniform(lo[i], hi[i]);
  };
}

RolloutCollector::RolloutCollector(std::vector<Env*> envs, ContextSampler sampler, uint64_t seed)
    : envs_(std::move(envs)), sampler_(std::move(sampler)), rng_(seed) {
  if (envs_.empty()) throw std::invalid_argument("collector: no envs");
  if (!sampler_) throw std::invalid_argument("collector: no context sampler");
  const EnvSpec& s = envs_.front()->spec();
  for (Env* e : envs_)
    if (!e || e->spec().observation_size != s.observation_size ||
        e->spec().action_size != s.action_size || e->spec().context_size != s.context_size)
      throw std::invalid_argument(
          "collector: the envs differ in observation, action or context size");
  running_.assign(envs_.size(), 0);
  episode_.resize(envs_.size());
  raw_.resize(envs_.size() * size_t(s.observation_size));
  norm_.resize(raw_.size());
}

bool RolloutCollector::episode_in_progress() const {
  return std::any_of(running_.begin(), running_.end(), [](unsigned char r) { return r != 0; });
}

void RolloutCollector::Collect(PpoAgent& agent, int steps_per_env, Rollout* rollout,
                               std::vector<EpisodeStats>* finished) {
  const EnvSpec& spec = this->spec();
  const PolicySpec& ps = agent.policy_spec();
  const int n_env = env_count(), obs = spec.observation_size, act = spec.action_size;
  const int dim = agent.decision_size(), T = agent.decision_steps();
  if (ps.observation_size != obs || ps.action_size != act)
    throw std::invalid_argument("collector: the policy's observation/action sizes (" +
                                std::to_string(ps.observation_size) + ", " +
                                std::to_string(ps.action_size) + ") do not match the env's (" +
                                std::to_string(obs) + ", " + std::to_string(act) + ")");
  if (agent.options().envs != n_env)
    throw std::invalid_argument("collector: the agent was made for " +
                                std::to_string(agent.options().envs) + " envs, not " +
                                std::to_string(n_env));
  const PpoOptions& opt = agent.options();
  const double gamma = opt.gamma;

  // Envs without a running episode start one; their first observations are
  // one batch for the observation statistics (a vectorised reset).
  std::vector<int> starting;
  std::vector<double> context(size_t(spec.context_size));
  for (int e = 0; e < n_env; ++e) {
    if (running_[e]) continue;
    sampler_(rng_, context);
    envs_[e]->Reset(context, std::span<double>(raw_.data() + size_t(e) * obs, obs));
    episode_[e] = EpisodeStats{e, context, 0.0, false, 0};
    running_[e] = 1;
    agent.return_normalizer().returns()[e] = 0;
    starting.push_back(e);
  }
  auto normalize = [&](const std::vector<int>& which) {
    if (which.empty()) return;
    std::vector<double> batch(which.size() * size_t(obs));
    for (size_t i = 0; i < which.size(); ++i)
      std::copy_n(raw_.begin() + size_t(which[i]) * obs, obs, batch.begin() + i * obs);
    std::vector<float> out(batch.size());
    if (opt.normalize_observations)
      agent.observation_normalizer().UpdateAndNormalize(batch.data(), int(which.size()),
                                                        out.data());
    else
      for (size_t i = 0; i < batch.size(); ++i) out[i] = float(batch[i]);
    for (size_t i = 0; i < which.size(); ++i)
      std::copy_n(out.begin() + i * obs, obs, norm_.begin() + size_t(which[i]) * obs);
  };
  normalize(starting);

  // The decision each env is executing and its transition so far.
  struct Pending {
    bool open = false;
    int steps = 0;
    double reward = 0, discount = 1;
    std::vector<double> obs_raw;
    std::vector<float> obs_norm, decision;
    float log_prob = 0, value = 0;
  };
  std::vector<Pending> pending(n_env);
  struct Transitions {
    std::vector<double> obs_raw, value, reward, discount, mask;
    std::vector<float> obs_norm, decision, log_prob;
  };
  std::vector<Transitions> out(n_env);
  auto close = [&](int e, bool episode_ended) {
    Pending& p = pending[e];
    Transitions& t = out[e];
    t.obs_raw.insert(t.obs_raw.end(), p.obs_raw.begin(), p.obs_raw.end());
    t.obs_norm.insert(t.obs_norm.end(), p.obs_norm.begin(), p.obs_norm.end());
    t.decision.insert(t.decision.end(), p.decision.begin(), p.decision.end());
    t.log_prob.push_back(p.log_prob);
    t.value.push_back(p.value);
    t.reward.push_back(p.reward);
    t.discount.push_back(p.discount);
    t.mask.push_back(episode_ended ? 0.0 : 1.0);
    p.open = false;
  };

  std::vector<int> deciding;
  std::vector<double> dec_raw;
  std::vector<float> dec_norm, dec_x, dec_logp, dec_value;
  std::vector<double> reward(n_env), scaled(n_env), action_d(act);
  std::vector<unsigned char> done(n_env);
  for (int step = 0; step < steps_per_env; ++step) {
    // New decisions, one batch over the envs that need one.
    deciding.clear();
    for (int e = 0; e < n_env; ++e)
      if (!pending[e].open) deciding.push_back(e);
    if (!deciding.empty()) {
      const int m = int(deciding.size());
      dec_raw.resize(size_t(m) * obs);
      dec_norm.resize(size_t(m) * obs);
      for (int i = 0; i < m; ++i) {
        std::copy_n(raw_.begin() + size_t(deciding[i]) * obs, obs,
                    dec_raw.begin() + size_t(i) * obs);
        std::copy_n(norm_.begin() + size_t(deciding[i]) * obs, obs,
                    dec_norm.begin() + size_t(i) * obs);
      }
      dec_x.resize(size_t(m) * dim);
      dec_logp.resize(m);
      dec_value.resize(m);
      agent.Act(dec_norm.data(), dec_raw.data(), m, false, dec_x.data(), dec_logp.data(),
                dec_value.data());
      for (int i = 0; i < m; ++i) {
        Pending& p = pending[deciding[i]];
        p.open = true;
        p.steps = 0;
        p.reward = 0;
        p.discount = 1;
        p.obs_raw.assign(dec_raw.begin() + size_t(i) * obs, dec_raw.begin() + size_t(i + 1) * obs);
        p.obs_norm.assign(dec_norm.begin() + size_t(i) * obs,
                          dec_norm.begin() + size_t(i + 1) * obs);
        p.decision.assign(dec_x.begin() + size_t(i) * dim, dec_x.begin() + size_t(i + 1) * dim);
        p.log_prob = dec_logp[i];
        p.value = dec_value[i];
      }
    }
    // One step of every env.
    const bool last = step + 1 == steps_per_env;
    std::vector<int> observed;
    for (int e = 0; e < n_env; ++e) {
      Pending& p = pending[e];
      const float* a = DecisionAction(ps, p.decision.data(), p.steps);
      std::copy(a, a + act, action_d.begin());
      const StepResult res =
          envs_[e]->Step(action_d, std::span<double>(raw_.data() + size_t(e) * obs, obs));
      reward[e] = res.reward;
      done[e] = res.done ? 1 : 0;
      EpisodeStats& ep = episode_[e];
      ep.return_sum += res.reward;
      ++ep.length;
      if (res.done) {
        ep.success = res.success;
        if (finished) finished->push_back(ep);
        running_[e] = 0;
        // Reset now (the next observation is the new episode's), except at the
        // rollout's end: the next Collect starts it.
        if (!last) {
          sampler_(rng_, context);
          envs_[e]->Reset(context, std::span<double>(raw_.data() + size_t(e) * obs, obs));
          episode_[e] = EpisodeStats{e, context, 0.0, false, 0};
          running_[e] = 1;
          observed.push_back(e);
        }
      } else {
        observed.push_back(e);
      }
    }
    if (opt.normalize_returns)
      agent.return_normalizer().Scale(reward.data(), done.data(), scaled.data());
    else
      scaled = reward;
    normalize(observed);
    for (int e = 0; e < n_env; ++e) {
      Pending& p = pending[e];
      p.reward += p.discount * scaled[e];
      p.discount *= gamma;
      ++p.steps;
      if (done[e] || p.steps == T) close(e, done[e] != 0);
    }
  }
  // A decision cut by the rollout's end is bootstrapped where it stopped.
  for (int e = 0; e < n_env; ++e)
    if (pending[e].open) close(e, false);

  Rollout& r = *rollout;
  r = Rollout{};
  r.observation_size = obs;
  r.decision_size = dim;
  r.env_begin.assign(1, 0);
  for (int e = 0; e < n_env; ++e) {
    const Transitions& t = out[e];
    r.obs_raw.insert(r.obs_raw.end(), t.obs_raw.begin(), t.obs_raw.end());
    r.obs_norm.insert(r.obs_norm.end(), t.obs_norm.begin(), t.obs_norm.end());
    r.decision.insert(r.decision.end(), t.decision.begin(), t.decision.end());
    r.log_prob.insert(r.log_prob.end(), t.log_prob.begin(), t.log_prob.end());
    r.value.insert(r.value.end(), t.value.begin(), t.value.end());
    r.reward.insert(r.reward.end(), t.reward.begin(), t.reward.end());
    r.discount.insert(r.discount.end(), t.discount.begin(), t.discount.end());
    r.mask.insert(r.mask.end(), t.mask.begin(), t.mask.end());
    r.env_begin.push_back(r.env_begin.back() + int(t.reward.size()));
  }
  // Bootstrap values of where each env stands (unused after an episode's end: mask 0).
  std::vector<float> last_value(n_env);
  agent.Values(norm_.data(), raw_.data(), n_env, last_value.data());
  r.last_value.assign(last_value.begin(), last_value.end());
  r.env_steps = int64_t(steps_per_env) * n_env;
}

std::string RolloutCollector::SaveState() const {
  if (episode_in_progress())
    throw std::logic_error("collector: cannot save while an episode is in progress");
  detail::ByteWriter w(kCollectorMagic);
  w.Put<uint32_t>(kCollectorStateVersion);
  w.Put<uint64_t>(envs_.size());
  for (uint64_t s : rng_.state()) w.Put<uint64_t>(s);
  return w.Finish();
}

void RolloutCollector::LoadState(const std::string& bytes) {
  detail::ByteReader r(bytes, kCollectorMagic, "collector state");
  if (const uint32_t v = r.Get<uint32_t>(); v != kCollectorStateVersion)
    r.Fail("version " + std::to_string(v) + ", this build reads " +
           std::to_string(kCollectorStateVersion));
  if (const uint64_t n = r.Get<uint64_t>(); n != envs_.size())
    r.Fail("saved for " + std::to_string(n) + " envs, this collector has " +
           std::to_string(envs_.size()));
  std::array<uint64_t, 4> rng;
  for (uint64_t& s : rng) s = r.Get<uint64_t>();
  r.ExpectEnd();
  rng_ = trainer::Rng::FromState(rng);
  running_.assign(envs_.size(), 0);
}

EpisodeStats RunEvaluationEpisode(PpoAgent& agent, Env& env, std::span<const double> context) {
  const EnvSpec& spec = env.spec();
  const int obs = spec.observation_size, act = spec.action_size;
  const int dim = agent.decision_size(), T = agent.decision_steps();
  std::vector<double> raw(obs), action(act);
  std::vector<float> norm(obs), decision(dim);
  EpisodeStats ep;
  ep.context.assign(context.begin(), context.end());
  env.Reset(context, raw);
  // The env ends the episode (its time limit); episode_steps bounds a faulty one.
  for (bool done = false; !done && ep.length < spec.episode_steps;) {
    agent.NormalizeObservations(raw.data(), 1, norm.data());
    agent.Act(norm.data(), raw.data(), 1, true, decision.data(), nullptr, nullptr);
    for (int k = 0; k < T && !done; ++k) {
      const float* a = DecisionAction(agent.policy_spec(), decision.data(), k);
      std::copy(a, a + act, action.begin());
      const StepResult res = env.Step(action, raw);
      ep.return_sum += res.reward;
      ++ep.length;
      ep.success = res.success;
      done = res.done;
    }
  }
  return ep;
}

}  // namespace hndp::rl
