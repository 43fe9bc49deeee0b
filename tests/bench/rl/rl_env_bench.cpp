// Environment steps per CPU second, one thread, per task: the whole Env::Step
// (random actions, a new episode at a random context every 50 steps) beside
// raw mj_step on the same model from the same start states with the same
// servo targets, five physics steps per environment step (no gravity
// compensation, no observation or reward): the limit.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "hndp/rl/jaco_env.h"
#include "hndp/rl/regions.h"
#include "hndp/trainer/rng.h"

namespace {

using hndp::rl::JacoEnv;
using hndp::rl::MakeJacoEnv;

// Pre-drawn actions and contexts, so the loop times the environment only.
struct Episodes {
  std::vector<std::vector<double>> contexts;
  std::vector<double> actions;  // 50 x 7 per episode
  explicit Episodes(const JacoEnv& env, int count = 64) {
    hndp::trainer::Rng rng(1);
    const auto& spec = env.spec();
    for (int e = 0; e < count; ++e) {
      contexts.emplace_back(size_t(spec.context_size));
      hndp::rl::SampleContext(spec, rng, contexts.back());
    }
    actions.resize(size_t(count) * size_t(spec.episode_steps) * size_t(spec.action_size));
    for (double& a : actions) a = rng.Uniform(-1, 1);
  }
};

void BM_EnvStep(benchmark::State& state, const char* task) {
  auto env = MakeJacoEnv(task, 1);
  const auto& spec = env->spec();
  const Episodes episodes(*env);
  std::vector<double> obs(size_t(spec.observation_size));
  size_t episode = 0;
  int step = spec.episode_steps;
  double reward = 0;
  for (auto _ : state) {
    if (step == spec.episode_steps) {
      state.PauseTiming();
      episode = (episode + 1) % episodes.contexts.size();
      env->Reset(episodes.contexts[episode], obs);
      step = 0;
      state.ResumeTiming();
    }
    const double* a =
        episodes.actions.data() +
        (episode * size_t(spec.episode_steps) + size_t(step)) * size_t(spec.action_size);
    reward += env->Step({a, size_t(spec.action_size)}, obs).reward;
    ++step;
    benchmark::DoNotOptimize(obs.data());
  }
  benchmark::DoNotOptimize(reward);
  state.counters["env_steps_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RawMjStep(benchmark::State& state, const char* task) {
  auto env = MakeJacoEnv(task, 1);
  const auto& spec = env->spec();
  const Episodes episodes(*env);
  const mjModel* m = env->model();
  std::vector<double> obs(size_t(spec.observation_size));
  // The start state of every episode, as Reset leaves it.
  std::vector<mjData*> starts;
  for (const auto& c : episodes.contexts) {
    env->Reset(c, obs);
    starts.push_back(mj_copyData(nullptr, m, env->data()));
  }
  mjData* d = mj_makeData(m);
  const int substeps = int(spec.control_period / m->opt.timestep + 0.5);
  // Actuators 0-5 are the arm's, 6-8 the fingers' (one command).
  std::vector<double> targets(size_t(m->nu));
  size_t episode = 0;
  int step = spec.episode_steps;
  for (auto _ : state) {
    if (step == spec.episode_steps) {
      state.PauseTiming();
      episode = (episode + 1) % starts.size();
      mj_copyData(d, m, starts[episode]);
      std::copy(d->ctrl, d->ctrl + m->nu, targets.begin());
      step = 0;
      state.ResumeTiming();
    }
    const double* a =
        episodes.actions.data() +
        (episode * size_t(spec.episode_steps) + size_t(step)) * size_t(spec.action_size);
    for (int u = 0; u < m->nu; ++u) {
      const double v = targets[size_t(u)] + spec.action_scale * a[std::min(u, 6)];
      targets[size_t(u)] =
          std::clamp(v, m->actuator_ctrlrange[2 * u], m->actuator_ctrlrange[2 * u + 1]);
      d->ctrl[u] = targets[size_t(u)];
    }
    for (int s = 0; s < substeps; ++s) mj_step(m, d);
    ++step;
    benchmark::DoNotOptimize(d->qpos);
  }
  state.counters["env_steps_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  mj_deleteData(d);
  for (mjData* s : starts) mj_deleteData(s);
}

BENCHMARK_CAPTURE(BM_EnvStep, throw, "throw");
BENCHMARK_CAPTURE(BM_EnvStep, pick, "pick");
BENCHMARK_CAPTURE(BM_EnvStep, catch, "catch");
BENCHMARK_CAPTURE(BM_RawMjStep, throw, "throw");
BENCHMARK_CAPTURE(BM_RawMjStep, pick, "pick");
BENCHMARK_CAPTURE(BM_RawMjStep, catch, "catch");

}  // namespace
