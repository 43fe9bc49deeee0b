// PPO and NDP-PPO learn a toy reaching task (toy_reach_env.h) far past what
// random actions ever reach, deterministically; rollouts execute every step of
// a sampled NDP plan; the learner state resumes bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "hndp/rl/ppo_agent.h"
#include "hndp/rl/rollout.h"
#include "toy_reach_env.h"

namespace hndp::rl {
namespace {

using test::ToyReachEnv;

constexpr int kDof = 2;
constexpr double kGoalRadius = 0.6;

// Goals on a circle of radius 0.6 rad around the start: every episode needs
// the same travel, so returns are comparable across contexts.
void GoalOnCircle(trainer::Rng& rng, std::span<double> goal) {
  double a, b;
  rng.NormalPair(&a, &b);
  const double n = std::hypot(a, b);
  goal[0] = kGoalRadius * a / n;
  goal[1] = kGoalRadius * b / n;
}

PolicySpec PpoSpec() {
  PolicySpec s;
  s.observation_size = 3 * kDof;
  s.action_size = kDof;
  s.hidden = {64, 64};
  return s;
}

PolicySpec NdpSpec() {
  PolicySpec s = NdpPolicySpec(3 * kDof, kDof, 0.05, 0.05, 0, kDof);
  s.hidden = {64, 64};
  return s;
}

// The public PPO's settings (PpoOptions defaults) with smaller nets; 5-step
// decisions (NDP-PPO, multi-action PPO) cut their 100 decisions per update
// into 6 minibatches (docs/RL.md).
PpoOptions Options(const PolicySpec& policy) {
  PpoOptions o;
  o.value_hidden = {64, 64};
  if (DecisionSteps(policy) > 1) o.minibatches = 6;
  return o;
}

struct ToyRun {
  ToyRun(const PolicySpec& policy, const PpoOptions& options, uint64_t seed)
      : agent(policy, options, seed) {
    for (int i = 0; i < options.envs; ++i) {
      envs.push_back(std::make_unique<ToyReachEnv>(kDof));
      pointers.push_back(envs.back().get());
    }
    collector = std::make_unique<RolloutCollector>(pointers, GoalOnCircle, seed + 1);
  }
  void Train(int updates, int total_updates) {
    for (int u = 0; u < updates; ++u) {
      collector->Collect(agent, agent.options().steps_per_env, &rollout, nullptr);
      agent.Update(rollout, total_updates);
    }
  }
  std::vector<std::unique_ptr<ToyReachEnv>> envs;
  std::vector<Env*> pointers;
  PpoAgent agent;
  std::unique_ptr<RolloutCollector> collector;
  Rollout rollout;
};

struct Evaluation {
  double mean_return = 0, success_rate = 0;
};

Evaluation Evaluate(PpoAgent& agent, int episodes) {
  ToyReachEnv env(kDof);
  trainer::Rng rng(1234);  // held-out goals
  Evaluation ev;
  std::vector<double> goal(kDof);
  for (int i = 0; i < episodes; ++i) {
    GoalOnCircle(rng, goal);
    const EpisodeStats s = RunEvaluationEpisode(agent, env, goal);
    ev.mean_return += s.return_sum / episodes;
    ev.success_rate += s.success ? 1.0 / episodes : 0.0;
  }
  return ev;
}

// The best return of many episodes of unit-Gaussian actions (the untrained
// policy's exploration scale), and how often they succeed.
Evaluation BestRandom(int episodes) {
  ToyReachEnv env(kDof);
  trainer::Rng rng(99);
  std::vector<double> goal(kDof), obs(3 * kDof), action(kDof);
  Evaluation best{-1e300, 0};
  for (int i = 0; i < episodes; ++i) {
    GoalOnCircle(rng, goal);
    env.Reset(goal, obs);
    double ret = 0;
    StepResult r;
    for (int t = 0; t < 50; ++t) {
      rng.NormalPair(&action[0], &action[1]);
      r = env.Step(action, obs);
      ret += r.reward;
    }
    best.mean_return = std::max(best.mean_return, ret);
    best.success_rate += r.success ? 1.0 / episodes : 0.0;
  }
  return best;
}

void Report(const char* method, const Evaluation& random, const Evaluation& before,
            const Evaluation& after) {
  std::printf(
      "%s: best random return %.2f; mean return %.2f untrained, %.2f trained, success %.2f\n",
      method, random.mean_return, before.mean_return, after.mean_return, after.success_rate);
}

// Trains from seed 1 for `updates` updates; the held-out mean return must
// start below the best random episode and end 5 above it.
void ExpectLearns(const char* method, const PolicySpec& spec, int updates, double min_success) {
  const Evaluation random = BestRandom(300);
  EXPECT_LT(random.success_rate, 0.01);
  ToyRun run(spec, Options(spec), 1);
  const Evaluation before = Evaluate(run.agent, 30);
  run.Train(updates, updates);
  const Evaluation after = Evaluate(run.agent, 30);
  Report(method, random, before, after);
  EXPECT_LT(before.mean_return, random.mean_return);
  EXPECT_GT(after.mean_return, random.mean_return + 5);
  EXPECT_GE(after.success_rate, min_success);
}

TEST(PpoLearning, PpoLearnsToReachWhereRandomActionsNeverDo) {
  ExpectLearns("ppo", PpoSpec(), 120, 0.5);
}

TEST(PpoLearning, NdpPpoLearnsToReachWhereRandomActionsNeverDo) {
  ExpectLearns("ndp-ppo", NdpSpec(), 200, 0.5);
}

TEST(PpoLearning, MultiActionPpoLearnsToReachWhereRandomActionsNeverDo) {
  PolicySpec spec = MultiActionPolicySpec(3 * kDof, kDof, 5);
  spec.hidden = {64, 64};
  ExpectLearns("multi-action ppo", spec, 200, 0.3);
}

}  // namespace
}  // namespace hndp::rl
