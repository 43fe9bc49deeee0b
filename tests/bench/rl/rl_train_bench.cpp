// End-to-end RL training throughput, one thread (tools/bench.d/67-rl-train.sh,
// docs/RL.md "Training throughput"): env steps per CPU second of the whole
// training loop — rollout collection (policy forward and sampling, the
// normalisers, Env::Step in MuJoCo) and the PPO update (10 epochs of forward +
// backward, Adam) — for PPO and NDP-PPO on each task, to compare with raw
// mj_step on the same model (rl_env_bench's BM_RawMjStep, the limit). One
// benchmark iteration is one update: 10 envs x 50 steps collected, then learned.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "hndp/rl/episode_seeding.h"
#include "hndp/rl/ppo_agent.h"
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

BENCHMARK_CAPTURE(BM_TrainLoop, throw_ppo, "throw", RlMethod::kPpo)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainLoop, throw_ndp, "throw", RlMethod::kNdp)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainLoop, pick_ppo, "pick", RlMethod::kPpo)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainLoop, pick_ndp, "pick", RlMethod::kNdp)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainLoop, catch_ppo, "catch", RlMethod::kPpo)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrainLoop, catch_ndp, "catch", RlMethod::kNdp)->Unit(benchmark::kMillisecond);

}  // namespace
