// One PPO update (docs/RL.md, "Learning") on a synthetic rollout of 10 envs x
// 50 steps: GAE, then 10 epochs over a seeded shuffle in minibatches, each
// forward + backward of the policy and value nets (2 x 100 tanh, observation
// 32, 7 actions), global gradient clipping and Adam. PPO: 500 one-step
// transitions in 32 minibatches (33 of 15); NDP-PPO: 100 five-step decisions
// (the DMP plan, N = 5) in 6 minibatches of 16. One thread, as the trainer
// runs one learner per core. Counters: samples_per_s = transitions x epochs
// (those the minibatches hold) per wall second, samples_per_cpu_s per CPU
// second of this thread. tools/peers/ppo_torch.py bench times the same.
#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>
#include <vector>

#include "hndp/rl/diag_gaussian.h"
#include "hndp/rl/ppo_agent.h"

namespace {

using namespace hndp::rl;

constexpr int kObservation = 32, kActions = 7;

double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

Rollout SyntheticRollout(PpoAgent& agent, hndp::trainer::Rng& rng) {
  const int envs = agent.options().envs;
  const int per_env = agent.options().steps_per_env / agent.decision_steps();
  const int n = envs * per_env, dim = agent.decision_size();
  Rollout r;
  r.observation_size = kObservation;
  r.decision_size = dim;
  for (int e = 0; e <= envs; ++e) r.env_begin.push_back(e * per_env);
  auto normal = [&] {
    double a, b;
    rng.NormalPair(&a, &b);
    return a;
  };
  r.obs_raw.resize(size_t(n) * kObservation);
  for (double& x : r.obs_raw) x = 0.5 * normal();
  r.obs_norm.resize(r.obs_raw.size());
  agent.NormalizeObservations(r.obs_raw.data(), n, r.obs_norm.data());
  r.decision.resize(size_t(n) * dim);
  r.log_prob.resize(n);
  std::vector<float> value(n);
  agent.Act(r.obs_norm.data(), r.obs_raw.data(), n, false, r.decision.data(), r.log_prob.data(),
            value.data());
  r.value.assign(value.begin(), value.end());
  for (int i = 0; i < n; ++i) {
    r.reward.push_back(normal());
    r.discount.push_back(std::pow(0.99, agent.decision_steps()));
    r.mask.push_back((i + 1) % per_env == 0 ? 0.0 : 1.0);
  }
  r.last_value.assign(envs, 0.0);
  r.env_steps = int64_t(envs) * agent.options().steps_per_env;
  return r;
}

void BM_PpoUpdate(benchmark::State& state) {
  const bool ndp = state.range(0) == 1;
  PolicySpec spec =
      ndp ? NdpPolicySpec(kObservation, kActions, 0.05, 0.05, 0, kActions) : PolicySpec{};
  spec.observation_size = kObservation;
  spec.action_size = kActions;
  PpoOptions options;
  if (ndp) options.minibatches = 6;
  PpoAgent agent(spec, options, 1);
  hndp::trainer::Rng rng(2);
  const Rollout rollout = SyntheticRollout(agent, rng);
  const int minibatch = rollout.size() / options.minibatches;
  const int64_t per_update = int64_t(rollout.size() / minibatch) * minibatch * options.epochs;
  agent.Update(rollout, 0);  // warm-up: workspaces
  const double cpu0 = ThreadCpuSeconds();
  for (auto _ : state) benchmark::DoNotOptimize(agent.Update(rollout, 0));
  const double cpu = ThreadCpuSeconds() - cpu0;
  const double samples = double(per_update) * double(state.iterations());
  state.counters["samples_per_s"] = benchmark::Counter(samples, benchmark::Counter::kIsRate);
  state.counters["samples_per_cpu_s"] = samples / cpu;
  state.counters["transitions"] = rollout.size();
  state.counters["minibatch"] = minibatch;
  state.SetLabel(ndp ? "ndp" : "ppo");
}

BENCHMARK(BM_PpoUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
