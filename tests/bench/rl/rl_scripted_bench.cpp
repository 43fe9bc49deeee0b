// The scripted controllers' success rates (docs/RL.md, "Scripted
// controllers"): 50 episodes per task at contexts drawn uniformly (seed 1),
// split by the task's 4 k-means regions (seed 1), with the episode's CPU time.
// Not a speed benchmark: it measures how solvable each scene is by hand.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "hndp/rl/jaco_env.h"
#include "hndp/rl/regions.h"
#include "hndp/rl/scripted.h"
#include "hndp/trainer/rng.h"

namespace {

constexpr int kEpisodes = 50;
constexpr int kRegions = 4;

void BM_Scripted(benchmark::State& state, const char* task) {
  for (auto _ : state) {
    auto env = hndp::rl::MakeJacoEnv(task, 1);
    const auto& spec = env->spec();
    const auto regions = hndp::rl::Regions::Fit(spec, kRegions, 1);
    hndp::trainer::Rng rng(1);
    std::vector<double> context(size_t(spec.context_size)), obs(size_t(spec.observation_size)),
        action(size_t(spec.action_size));
    int successes = 0;
    double total_return = 0;
    std::vector<int> tried(kRegions, 0), won(kRegions, 0);
    for (int e = 0; e < kEpisodes; ++e) {
      hndp::rl::SampleContext(spec, rng, context);
      env->Reset(context, obs);
      auto controller = hndp::rl::MakeScriptedController(*env);
      controller->Reset(*env);
      hndp::rl::StepResult r;
      for (int t = 0; t < spec.episode_steps; ++t) {
        controller->Act(*env, action);
        r = env->Step(action, obs);
        total_return += r.reward;
      }
      const int region = regions.Assign(context);
      ++tried[size_t(region)];
      won[size_t(region)] += r.success;
      successes += r.success;
    }
    state.counters["episodes"] = kEpisodes;
    state.counters["success"] = successes;
    state.counters["mean_return"] = total_return / kEpisodes;
    for (int r = 0; r < kRegions; ++r) {
      state.counters["region" + std::to_string(r) + "_success"] = won[size_t(r)];
      state.counters["region" + std::to_string(r) + "_episodes"] = tried[size_t(r)];
    }
  }
}

BENCHMARK_CAPTURE(BM_Scripted, throw, "throw")->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Scripted, pick, "pick")->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Scripted, catch, "catch")->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
