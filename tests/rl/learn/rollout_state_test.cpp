// Rollout collection (decisions as transitions, every step of a sampled NDP
// plan executed, discounting, episode statistics), determinism, and the
// learner and collector states: bytes that resume a run bit for bit, and
// clear errors for bytes that do not fit.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "hndp/rl/ppo_agent.h"
#include "hndp/rl/rollout.h"
#include "toy_reach_env.h"

namespace hndp::rl {
namespace {

using test::ToyReachEnv;

// Records every action it is given.
class RecordingEnv : public ToyReachEnv {
 public:
  RecordingEnv() : ToyReachEnv(2) {}
  StepResult Step(std::span<const double> action, std::span<double> observation) override {
    actions.insert(actions.end(), action.begin(), action.end());
    return ToyReachEnv::Step(action, observation);
  }
  std::vector<double> actions;
};

PolicySpec Spec(PolicyKind kind) {
  PolicySpec s = kind == PolicyKind::kNdp ? NdpPolicySpec(6, 2, 0.05, 0.05, 0, 2) : PolicySpec{};
  s.observation_size = 6;
  s.action_size = 2;
  s.hidden = {16, 16};
  return s;
}

PpoOptions SmallOptions(int envs) {
  PpoOptions o;
  o.envs = envs;
  o.value_hidden = {16, 16};
  o.minibatches = 4;
  o.epochs = 2;
  return o;
}

struct TrainingRun {
  TrainingRun(PolicyKind kind, uint64_t seed, int envs = 3)
      : agent(Spec(kind), SmallOptions(envs), seed) {
    for (int i = 0; i < envs; ++i) {
      env.push_back(std::make_unique<RecordingEnv>());
      pointers.push_back(env.back().get());
    }
    collector = std::make_unique<RolloutCollector>(pointers, UniformContexts(env[0]->spec()), 7);
  }
  void Updates(int n) {
    for (int i = 0; i < n; ++i) {
      collector->Collect(agent, 50, &rollout, &episodes);
      agent.Update(rollout, 10);
    }
  }
  std::vector<std::unique_ptr<RecordingEnv>> env;
  std::vector<Env*> pointers;
  PpoAgent agent;
  std::unique_ptr<RolloutCollector> collector;
  Rollout rollout;
  std::vector<EpisodeStats> episodes;
};

// One NDP decision is one transition of T = 5 env steps; the env receives all
// five sampled increments (the public code repeated the first, docs/RL.md).
TEST(Rollout, NdpDecisionsAreTransitionsOfTheWholeSampledPlan) {
  TrainingRun run(PolicyKind::kNdp, 1);
  run.collector->Collect(run.agent, 50, &run.rollout, &run.episodes);
  const Rollout& r = run.rollout;
  ASSERT_EQ(r.env_count(), 3);
  ASSERT_EQ(r.size(), 3 * 10);
  EXPECT_EQ(r.env_steps, 150);
  const double g5 = std::pow(0.99, 5);
  for (int e = 0; e < 3; ++e) {
    const std::vector<double>& a = run.env[e]->actions;
    ASSERT_EQ(a.size(), 50u * 2);
    for (int d = 0; d < 10; ++d) {
      const int row = r.env_begin[e] + d;
      EXPECT_NEAR(r.discount[row], g5, 1e-15);
      EXPECT_EQ(r.mask[row], d == 9 ? 0.0 : 1.0);  // the episode ends with the 10th plan
      for (int k = 0; k < 10; ++k)                 // the decision [5][2], step-major, as executed
        EXPECT_EQ(a[d * 10 + k], double(r.decision[size_t(row) * 10 + k])) << e << " " << d;
    }
  }
  ASSERT_EQ(run.episodes.size(), 3u);
  for (const EpisodeStats& s : run.episodes) {
    EXPECT_EQ(s.length, 50);
    EXPECT_EQ(s.context.size(), 2u);
    EXPECT_LT(s.return_sum, 0);
  }
  EXPECT_FALSE(run.collector->episode_in_progress());
}

// A decision's reward is the discounted sum of its steps' scaled rewards:
// with return normalisation off, the raw ones.
TEST(Rollout, DecisionRewardIsTheDiscountedSumOfItsSteps) {
  PpoOptions o = SmallOptions(1);
  o.normalize_returns = false;
  PpoAgent agent(Spec(PolicyKind::kNdp), o, 3);
  ToyReachEnv env(2), replay(2);
  ContextSampler fixed = [](trainer::Rng&, std::span<double> c) { c[0] = 0.3, c[1] = -0.2; };
  RolloutCollector collector({&env}, fixed, 1);
  Rollout r;
  collector.Collect(agent, 50, &r, nullptr);
  const double goal[2] = {0.3, -0.2};
  std::vector<double> obs(6);
  replay.Reset(goal, obs);
  for (int d = 0; d < 10; ++d) {
    double sum = 0, w = 1;
    for (int k = 0; k < 5; ++k) {
      const float* a = r.decision.data() + size_t(d) * 10 + k * 2;
      const double action[2] = {a[0], a[1]};
      sum += w * replay.Step(action, obs).reward;
      w *= 0.99;
    }
    EXPECT_NEAR(r.reward[d], sum, 1e-12) << d;
  }
}

// Multi-action PPO: a 5-step decision straight from the MLP, all of it executed.
TEST(Rollout, MultiActionDecisionsSpanTheirSteps) {
  PolicySpec spec = MultiActionPolicySpec(6, 2, 5);
  spec.hidden = {16, 16};
  PpoAgent agent(spec, SmallOptions(1), 4);
  EXPECT_EQ(agent.decision_size(), 10);
  RecordingEnv env;
  RolloutCollector collector({&env}, UniformContexts(env.spec()), 2);
  Rollout r;
  collector.Collect(agent, 50, &r, nullptr);
  ASSERT_EQ(r.size(), 10);
  EXPECT_NEAR(r.discount[0], std::pow(0.99, 5), 1e-15);
  for (size_t i = 0; i < env.actions.size(); ++i)
    EXPECT_EQ(env.actions[i], double(r.decision[i])) << i;
}

TEST(Rollout, PpoTransitionsAreSteps) {
  TrainingRun run(PolicyKind::kGaussianMlp, 1);
  run.collector->Collect(run.agent, 50, &run.rollout, nullptr);
  EXPECT_EQ(run.rollout.size(), 150);
  EXPECT_NEAR(run.rollout.discount[0], 0.99, 1e-15);
  EXPECT_EQ(run.env[0]->actions[0], double(run.rollout.decision[0]));
}

TEST(Rollout, RejectsMismatchedAgents) {
  TrainingRun run(PolicyKind::kGaussianMlp, 1);
  PpoAgent two_envs(Spec(PolicyKind::kGaussianMlp), SmallOptions(2), 1);
  EXPECT_THROW(
      {
        try {
          run.collector->Collect(two_envs, 50, &run.rollout, nullptr);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "collector: the agent was made for 2 envs, not 3");
          throw;
        }
      },
      std::invalid_argument);
  PpoOptions o = SmallOptions(3);
  o.steps_per_env = 12;
  EXPECT_EQ(PpoOptionsError(o, Spec(PolicyKind::kNdp)),
            "ppo: steps_per_env must be a multiple of the decision length T = 5");
}

// Same seed, same bytes after several updates; another seed, other bytes.
TEST(Determinism, SameSeedGivesIdenticalParameters) {
  for (PolicyKind kind : {PolicyKind::kGaussianMlp, PolicyKind::kNdp}) {
    TrainingRun a(kind, 11), b(kind, 11), c(kind, 12);
    a.Updates(3);
    b.Updates(3);
    c.Updates(3);
    EXPECT_EQ(a.agent.SaveState(), b.agent.SaveState());
    EXPECT_NE(a.agent.SaveState(), c.agent.SaveState());
    EXPECT_EQ(a.agent.updates(), 3);
  }
}

// Stop after 2 updates, save, continue in fresh objects: the same bytes as
// running 4 updates straight.
TEST(AgentState, ResumeContinuesBitForBit) {
  for (PolicyKind kind : {PolicyKind::kGaussianMlp, PolicyKind::kNdp}) {
    TrainingRun straight(kind, 21);
    straight.Updates(4);
    TrainingRun first(kind, 21);
    first.Updates(2);
    const std::string agent = first.agent.SaveState(), collector = first.collector->SaveState();
    TrainingRun resumed(kind, 99);  // another seed: everything comes from the bytes
    resumed.agent.LoadState(agent);
    resumed.collector->LoadState(collector);
    EXPECT_EQ(resumed.agent.SaveState(), agent);
    resumed.Updates(2);
    EXPECT_EQ(resumed.agent.parameters(), straight.agent.parameters());
    EXPECT_EQ(resumed.agent.SaveState(), straight.agent.SaveState());
  }
}

std::string LoadError(PpoAgent& agent, const std::string& bytes) {
  try {
    agent.LoadState(bytes);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(AgentState, RejectsForeignCorruptedAndMismatchedBytes) {
  TrainingRun run(PolicyKind::kGaussianMlp, 1);
  const std::string good = run.agent.SaveState();
  const std::vector<float> before = run.agent.parameters();
  EXPECT_EQ(LoadError(run.agent, "not a state at all"),
            "agent state: bad magic (not this kind of record)");
  std::string flipped = good;
  flipped[40] ^= 1;
  EXPECT_EQ(LoadError(run.agent, flipped), "agent state: checksum mismatch (corrupted)");
  EXPECT_EQ(LoadError(run.agent, good.substr(0, 30)), "agent state: checksum mismatch (corrupted)");
  TrainingRun ndp(PolicyKind::kNdp, 1);
  EXPECT_EQ(LoadError(run.agent, ndp.agent.SaveState()), "agent state: policy kind differs");
  PolicySpec wider = Spec(PolicyKind::kGaussianMlp);
  wider.hidden = {16, 17};
  PpoAgent other(wider, SmallOptions(3), 1);
  EXPECT_EQ(LoadError(other, good).rfind("agent state: parameters holds ", 0), 0u);
  EXPECT_EQ(run.agent.parameters(), before);  // nothing changed
  EXPECT_EQ(LoadError(run.agent, good), "");
}

TEST(CollectorState, RefusesToSaveMidEpisodeAndChecksEnvCount) {
  TrainingRun run(PolicyKind::kGaussianMlp, 1);
  run.collector->Collect(run.agent, 20, &run.rollout, nullptr);  // 20 of 50 steps
  EXPECT_TRUE(run.collector->episode_in_progress());
  EXPECT_THROW(run.collector->SaveState(), std::logic_error);
  run.collector->Collect(run.agent, 30, &run.rollout, nullptr);
  const std::string bytes = run.collector->SaveState();
  TrainingRun four(PolicyKind::kGaussianMlp, 1, 4);
  try {
    four.collector->LoadState(bytes);
    ADD_FAILURE() << "loaded a 3-env state into 4 envs";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "collector state: saved for 3 envs, this collector has 4");
  }
}

}  // namespace
}  // namespace hndp::rl
