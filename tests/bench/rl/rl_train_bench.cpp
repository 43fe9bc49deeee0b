// End-to-end RL training throughput, one thread (tools/bench.d/67-rl-train.sh,
// docs/RL.md "Training throughput"): env steps per CPU second of the whole
// training loop — rollout collection (policy forward and sampling, the
// normalisers, Env::Step in MuJoCo) and the PPO update (10 epochs of forward +
// backward, Adam) — for PPO and NDP-PPO on each task, to compare with raw
// mj_step on the same model (rl_env_bench's BM_RawMjStep, the limit). One
// benchmark iteration is one update: 10 envs x 50 steps collected, then learned.
// BM_HndpIteration: one H-NDP iteration as a 200k-step throw run has it (4
// regions, 10 PPO updates per local, the L_BC fit, 10 global updates with
// L_BC): 25 000 env steps; with L_BC's minibatch capped at 64 (the default) or
// not (the loop before the cap).
#include <benchmark/benchmark.h>

#include <memory>
#include <span>
#include <vector>

#include "hndp/rl/episode_seeding.h"
#include "hndp/rl/local_global.h"
#include "hndp/rl/ppo_agent.h"
#include "hndp/rl/regions.h"
#include "hndp/rl/rl_method.h"
#include "hndp/rl/rollout.h"

namespace {

using namespace hndp::rl;

void BM_TrainLoop(benchmark::State& state, const char* task, RlMethod method) {
  std::vector<std::unique_ptr<Env>> envs;
  std::vector<Env*> pointers;
  for (int e = 0; e < 10; ++e) {
    envs.push_back(std::make_unique<ContextSeededEnv>(task, uint64_t(e + 1)));
    pointers.push_back(envs.back().get());
  }
  const PolicySpec policy = MethodPolicySpec(method, envs[0]->spec());
  PpoOptions options;
  options.minibatches = DecisionSteps(policy) > 1 ? 6 : 32;
  PpoAgent agent(policy, options, 1);
  RolloutCollector collector(pointers, UniformContexts(envs[0]->spec()), 2);
  Rollout rollout;
  for (auto _ : state) {
    collector.Collect(agent, options.steps_per_env, &rollout, nullptr);
    benchmark::DoNotOptimize(agent.Update(rollout, 0));
  }
  state.counters["env_steps_per_s"] =
      benchmark::Counter(double(state.iterations()) * options.envs * options.steps_per_env,
                         benchmark::Counter::kIsRate);
}

void BM_HndpIteration(benchmark::State& state, const char* task, int bc_minibatch) {
  ContextSeededEnv probe(task, 0);
  const EnvSpec spec = probe.spec();
  const PolicySpec policy = MethodPolicySpec(RlMethod::kHndp, spec);
  PpoOptions options;
  options.minibatches = 6;
  LocalGlobalOptions lg;
  lg.local_updates = 10;
  lg.global_updates = 10;
  lg.total_iterations = 8;
  lg.bc_minibatch = bc_minibatch;
  auto regions = std::make_shared<const Regions>(Regions::Fit(spec, 4, 1));
  std::vector<ContextSampler> samplers;
  for (int r = 0; r < 4; ++r)
    samplers.push_back([regions, r](hndp::trainer::Rng& rng, std::span<double> context) {
      regions->Sample(r, rng, context);
    });
  LocalGlobalTrainer trainer(
      policy, options, lg,
      [task](uint64_t seed) { return std::make_unique<ContextSeededEnv>(task, seed); },
      std::move(samplers), UniformContexts(spec), 1);
  int64_t steps = 0;
  for (auto _ : state) steps += trainer.Iterate().env_steps;
  state.counters["env_steps_per_s"] =
      benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_TrainLoop, throw_ppo, "throw", RlMethod::kPpo)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainLoop, throw_ndp, "throw", RlMethod::kNdp)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainLoop, pick_ppo, "pick", RlMethod::kPpo)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainLoop, pick_ndp, "pick", RlMethod::kNdp)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainLoop, catch_ppo, "catch", RlMethod::kPpo)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainLoop, catch_ndp, "catch", RlMethod::kNdp)->Unit(benchmark::kMillisecond);
// bc_minibatch 0: every L_BC state in every epoch, as the loop was before 2026-12-22's cap.
BENCHMARK_CAPTURE(BM_HndpIteration, throw_hndp_bc_all, "throw", 0)
    ->Unit(benchmark::kSecond)
    ->Iterations(2);
BENCHMARK_CAPTURE(BM_HndpIteration, throw_hndp, "throw", 64)
    ->Unit(benchmark::kSecond)
    ->Iterations(2);

}  // namespace
