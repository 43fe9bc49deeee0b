#include "hndp/rl/local_global.h"

#include <algorithm>
#include <stdexcept>

#include "../ppo/state_bytes.h"

namespace hndp::rl {

namespace {
constexpr char kMagic[8] = {'H', 'N', 'D', 'P', 'R', 'L', 'L', 'G'};
// 2: H-NDP's locals start from the global and the global is fitted by L_BC
// (an H-NDP state of version 1 was saved by the older loop; DnC's is the same).
constexpr uint32_t kVersion = 2;
}  // namespace

LocalGlobalTrainer::LocalGlobalTrainer(const PolicySpec& policy, const PpoOptions& options,
                                       const LocalGlobalOptions& lg, EnvFactory make_env,
                                       std::vector<ContextSampler> regions,
                                       ContextSampler whole_task, uint64_t seed)
    : policy_(policy), options_(options), lg_(lg), make_env_(std::move(make_env)) {
  if (!make_env_) throw std::invalid_argument("local/global: no env factory");
  if (regions.empty()) throw std::invalid_argument("local/global: no regions");
  if (lg.local_updates < 1) throw std::invalid_argument("local/global: local_updates must be >= 1");
  if (lg.method == LocalGlobalMethod::kHndp && lg.global_updates < 1)
    throw std::invalid_argument("local/global: global_updates must be >= 1");
  if (lg.states_per_local < 0) throw std::invalid_argument("local/global: states_per_local < 0");
  if (!(lg.kl_alpha >= 0)) throw std::invalid_argument("local/global: kl_alpha must be >= 0");
  if (lg.bc_minibatch < 0) throw std::invalid_argument("local/global: bc_minibatch must be >= 0");
  if (lg.bc_distill_epochs < 0)
    throw std::invalid_argument("local/global: bc_distill_epochs must be >= 0");
  // One seed per learner, drawn in a fixed order: the global, then region 0, 1, ...
  uint64_t s = seed;
  global_ = MakeLearner(std::move(whole_task), trainer::SplitMix64(s));
  for (ContextSampler& r : regions)
    locals_.push_back(MakeLearner(std::move(r), trainer::SplitMix64(s)));
}

LocalGlobalTrainer::Learner LocalGlobalTrainer::MakeLearner(ContextSampler sampler, uint64_t seed) {
  Learner l;
  uint64_t s = seed;
  l.agent = std::make_unique<PpoAgent>(policy_, options_, trainer::SplitMix64(s));
  std::vector<Env*> pointers;
  for (int e = 0; e < options_.envs; ++e) {
    l.envs.push_back(make_env_(trainer::SplitMix64(s)));
    if (!l.envs.back()) throw std::invalid_argument("local/global: the env factory returned null");
    pointers.push_back(l.envs.back().get());
  }
  l.collector =
      std::make_unique<RolloutCollector>(pointers, std::move(sampler), trainer::SplitMix64(s));
  return l;
}

UpdateStats LocalGlobalTrainer::TrainOnce(Learner& l, PpoAgent* kl_to, const PolicyDataset* bc,
                                          int64_t total_updates, std::vector<EpisodeStats>* eps,
                                          std::vector<double>* states) {
  l.collector->Collect(*l.agent, options_.steps_per_env, &rollout_, eps);
  env_steps_ += rollout_.env_steps;
  const int n = rollout_.size(), dim = l.agent->decision_size();
  UpdateTargets targets;
  std::vector<float> kl_mean;
  if (kl_to && lg_.kl_alpha > 0) {
    kl_mean.resize(size_t(n) * dim);
    kl_to->MeanDecisions(rollout_.obs_raw.data(), n, kl_mean.data());
    targets.kl_mean = &kl_mean;
    targets.kl_log_std.assign(kl_to->log_std(), kl_to->log_std() + dim);
    targets.kl_alpha = lg_.kl_alpha;
  }
  if (bc) {
    targets.bc = bc;
    targets.bc_coef = lg_.bc_coef;
    targets.bc_minibatch = lg_.bc_minibatch;
  }
  if (states) states->insert(states->end(), rollout_.obs_raw.begin(), rollout_.obs_raw.end());
  return l.agent->Update(rollout_, total_updates,
                         targets.kl_mean || targets.bc ? &targets : nullptr);
}

LocalGlobalStats LocalGlobalTrainer::Iterate() {
  LocalGlobalStats stats;
  stats.iteration = iterations_;
  const int64_t before = env_steps_;
  const int obs = policy_.observation_size;
  PpoAgent& g = *global_.agent;

  // Locals: from the global (H-NDP's warm start), PPO on their regions
  // (+ alpha KL to the frozen global); keep the newest visited states,
  // labelled by the local as it ends the iteration.
  PolicyDataset visited;
  for (Learner& l : locals_) {
    if (lg_.method == LocalGlobalMethod::kHndp && lg_.warm_start_locals) l.agent->CopyPolicyFrom(g);
    std::vector<double> states;
    for (int u = 0; u < lg_.local_updates; ++u) {
      const UpdateStats s = TrainOnce(l, &g, nullptr, lg_.total_iterations * lg_.local_updates,
                                      &stats.local_episodes, &states);
      if (u + 1 == lg_.local_updates) stats.local_updates.push_back(s);
    }
    const size_t keep = lg_.states_per_local > 0
                            ? std::min(states.size(), size_t(lg_.states_per_local) * obs)
                            : states.size();
    PolicyDataset d;
    d.observation_size = obs;
    d.obs_raw.assign(states.end() - long(keep), states.end());
    l.agent->Label(&d);
    visited.Append(d);
  }

  if (lg_.method == LocalGlobalMethod::kHndp) {
    // Global: fitted to the locals' plans by L_BC, then PPO on the whole
    // task + bc_coef L_BC towards them.
    if (lg_.bc_distill_epochs > 0) {
      DistillOptions d = lg_.distill;
      d.loss = DistillLoss::kMeanSquared;
      d.epochs = lg_.bc_distill_epochs;
      d.update_observation_statistics = true;
      stats.distill = g.Distill(visited, d);
    }
    for (int u = 0; u < lg_.global_updates; ++u) {
      const UpdateStats s =
          TrainOnce(global_, nullptr, &visited, lg_.total_iterations * lg_.global_updates,
                    &stats.global_episodes, nullptr);
      if (u + 1 == lg_.global_updates) stats.global_updates.push_back(s);
    }
  } else {
    // DnC: distil the locals into the global, then restart the locals from it.
    DistillOptions d = lg_.distill;
    d.loss = DistillLoss::kKl;
    d.update_observation_statistics = true;
    stats.distill = g.Distill(visited, d);
    for (Learner& l : locals_) l.agent->CopyPolicyFrom(g);
  }
  ++iterations_;
  stats.env_steps = env_steps_ - before;
  return stats;
}

std::string LocalGlobalTrainer::SaveState() const {
  detail::ByteWriter w(kMagic);
  w.Put<uint32_t>(kVersion);
  w.Put<uint32_t>(uint32_t(lg_.method));
  w.Put<uint64_t>(locals_.size());
  w.Put<int64_t>(iterations_);
  w.Put<int64_t>(env_steps_);
  for (const Learner* l : [&] {
         std::vector<const Learner*> all{&global_};
         for (const Learner& x : locals_) all.push_back(&x);
         return all;
       }()) {
    w.PutBytes(l->agent->SaveState());
    w.PutBytes(l->collector->SaveState());
  }
  return w.Finish();
}

void LocalGlobalTrainer::LoadState(const std::string& bytes) {
  detail::ByteReader r(bytes, kMagic, "local/global state");
  if (const uint32_t v = r.Get<uint32_t>();
      v != kVersion && !(v == 1 && lg_.method == LocalGlobalMethod::kDnc))
    r.Fail("version " + std::to_string(v) + ", this build reads " + std::to_string(kVersion) +
           (v == 1 ? " (saved by the H-NDP loop before its locals started from the global)" : ""));
  if (r.Get<uint32_t>() != uint32_t(lg_.method)) r.Fail("saved by the other method");
  if (const uint64_t m = r.Get<uint64_t>(); m != locals_.size())
    r.Fail("saved with " + std::to_string(m) + " regions, this run has " +
           std::to_string(locals_.size()));
  const int64_t iterations = r.Get<int64_t>(), steps = r.Get<int64_t>();
  std::vector<std::string> parts;
  for (size_t i = 0; i < 2 * (locals_.size() + 1); ++i) parts.push_back(r.GetBytes());
  r.ExpectEnd();
  // Each part checks itself; apply them only once all have been read.
  global_.agent->LoadState(parts[0]);
  global_.collector->LoadState(parts[1]);
  for (size_t i = 0; i < locals_.size(); ++i) {
    locals_[i].agent->LoadState(parts[2 + 2 * i]);
    locals_[i].collector->LoadState(parts[3 + 2 * i]);
  }
  iterations_ = int(iterations);
  env_steps_ = steps;
}

}  // namespace hndp::rl
