// The exported policy, loaded by the runtime and run through
// Policy::InferState in MuJoCo, reproduces the trainer's deterministic
// episodes: every decision's actions to float rounding and every episode's
// return to 1e-4 (relative above 1), on each task, after real training
// updates (the normaliser's statistics are the run's, not the identity):
// the H-NDP and NDP-PPO NDPs (schema v2) and the per-step action policies of
// PPO and DnC on throw (schema v3, the vanilla head). A policy of another task's sizes
// and a model of another task's size are refused naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "hndp/model.h"
#include "hndp/rl/episode_seeding.h"
#include "hndp/rl/model_episode.h"
#include "hndp/rl/policy_export.h"
#include "hndp/rl/training_run.h"
#include "scratch_dir.h"

namespace hndp::rl {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<Model> LoadOrDie(const fs::path& p) {
  auto m = std::make_shared<Model>();
  const Status s = Model::Load(p.string().c_str(), m.get());
  EXPECT_TRUE(s.ok()) << s.message();
  return m;
}

void CheckReplay(const std::string& task, RlMethod method) {
  const test::ScratchDir scratch("rl_export_" + task);
  const fs::path dir = scratch / "run";
  RunSettings s;
  s.task = task;
  s.method = method;
  // Three PPO updates; H-NDP: one iteration of 4 local + 1 global update;
  // DnC: 4 local updates and the distillation.
  s.steps = method == RlMethod::kHndp ? 2500 : method == RlMethod::kDnc ? 2000 : 1500;
  s.seed = 11;
  s.eval_episodes = 2;
  s.log_points = 1;
  TrainingRun run(s, dir.string(), false);
  run.Advance();
  ASSERT_TRUE(run.finished());
  // A few updates leave the plans near the start; a larger output layer
  // makes the arm sweep, so episodes (and their returns) differ.
  PpoAgent& agent = run.policy();
  const Mlp<float>& mlp = agent.model().policy().mlp();
  const int last = mlp.layer_count() - 1;
  for (int i = mlp.weight_offset(last); i < agent.model().log_std_offset(); ++i)
    agent.mutable_parameters()[size_t(i)] *= 20;
  ExportPolicy(agent, ContextSeededEnv(task, 0).jaco(), ExportInfo{task, "test", 11, 0},
               (dir / "policy.hndp").string());
  std::shared_ptr<Model> model = LoadOrDie(dir / "policy.hndp");
  ASSERT_EQ(model->input_kind(), InputKind::kState);
  const bool ndp = method == RlMethod::kHndp || method == RlMethod::kNdp;
  EXPECT_EQ(model->schema_version(), ndp ? 2u : 3u);
  EXPECT_EQ(model->head().kind, ndp ? HeadKind::kNdp : HeadKind::kVanilla);
  EXPECT_STREQ(model->provenance().task, task.c_str());

  // The normaliser is the run's statistics.
  const RunningMeanStd& st = agent.observation_normalizer().stats();
  for (int i = 0; i < model->state_input().size; ++i) {
    EXPECT_EQ(model->state_input().mean[i], st.mean[size_t(i)]);
    EXPECT_EQ(model->state_input().variance[i], st.var[size_t(i)]);
  }
  EXPECT_GE(st.count, 500);  // one rollout at least

  constexpr uint64_t kContextSeed = 77;
  constexpr int kEpisodes = 4;
  const std::vector<EpisodeStats> trainer_eps = run.Evaluate(kEpisodes, kContextSeed);
  ContextSeededEnv env(task, kContextSeed);
  ModelController controller(model, env.spec());
  const auto contexts = EvaluationContexts(env.spec(), kEpisodes, kContextSeed);
  double spread = 0, largest = 0;
  int differing = 0, compared = 0;
  for (int e = 0; e < kEpisodes; ++e) {
    // Decision by decision against the trainer's mean plan at the same states.
    const EnvSpec& spec = env.spec();
    std::vector<double> obs(size_t(spec.observation_size)), action(size_t(spec.action_size));
    std::vector<float> mean(size_t(agent.decision_size()));
    env.Reset(contexts[size_t(e)], obs);
    controller.Restart();
    double ret = 0;
    double worst = 0;
    for (int t = 0; t < spec.episode_steps; ++t) {
      if (t % agent.decision_steps() == 0) agent.MeanDecisions(obs.data(), 1, mean.data());
      controller.Act(obs, action);
      const float* want = mean.data() + size_t(t % agent.decision_steps()) * spec.action_size;
      for (int d = 0; d < spec.action_size; ++d) {
        worst = std::max(worst, std::abs(action[size_t(d)] - double(want[d])));
        differing += action[size_t(d)] != double(want[d]);
        ++compared;
        largest = std::max(largest, std::abs(action[size_t(d)]));
      }
      ret += env.Step(action, obs).reward;
    }
    // Two implementations of the same float network (the runtime's kernels,
    // the trainer's GEMM) agree to rounding; contacts amplify that a little.
    const double want_return = trainer_eps[size_t(e)].return_sum;
    const double tolerance = 1e-4 * std::max(1.0, std::abs(want_return));
    EXPECT_LT(worst, 1e-4) << task << " episode " << e;
    EXPECT_NEAR(ret, want_return, tolerance) << task << " episode " << e;
    const EpisodeStats via = RunModelEpisode(controller, env, contexts[size_t(e)]);
    EXPECT_NEAR(via.return_sum, want_return, tolerance);
    std::printf(
        "%s episode %d: return %.6f, runtime - trainer %.2e, largest action difference "
        "%.2e\n",
        task.c_str(), e, want_return, via.return_sum - want_return, worst);
    EXPECT_EQ(via.success, trainer_eps[size_t(e)].success);
    spread += std::abs(trainer_eps[size_t(e)].return_sum - trainer_eps[0].return_sum);
  }
  std::printf("%s: %d of %d actions differ from the trainer's\n", task.c_str(), differing,
              compared);
  // The checks compare something that varies: large actions, and (throw,
  // catch) returns that differ between episodes; an unlifted cube earns pick
  // nothing.
  EXPECT_GT(largest, 0.5) << task;
  if (task != "pick") {
    EXPECT_GT(spread, 1.0) << task;
  }
}

TEST(ExportReplay, ThrowHndpGlobalReproducesTheTrainer) { CheckReplay("throw", RlMethod::kHndp); }
TEST(ExportReplay, PickReproducesTheTrainer) { CheckReplay("pick", RlMethod::kNdp); }
TEST(ExportReplay, CatchReproducesTheTrainer) { CheckReplay("catch", RlMethod::kNdp); }
TEST(ExportReplay, ThrowPpoReproducesTheTrainer) { CheckReplay("throw", RlMethod::kPpo); }
TEST(ExportReplay, ThrowDncGlobalReproducesTheTrainer) { CheckReplay("throw", RlMethod::kDnc); }

TEST(ExportReplay, RefusesAnotherTasksSizes) {
  RunSettings s;
  s.method = RlMethod::kPpo;
  s.steps = 500;
  const test::ScratchDir scratch("rl_export_refusals");
  const fs::path dir = scratch / "ppo";
  TrainingRun run(s, dir.string(), false);
  ContextSeededEnv other("pick", 1);
  try {
    PolicyModelSpec(run.policy(), other.jaco(), ExportInfo{"pick", "ppo", 1, 0});
    FAIL();
  } catch (const ExportError& e) {
    EXPECT_STREQ(e.what(), "export: the policy's observation/action sizes are not the pick task's");
  }
  // A throw model (25 values) on pick (23).
  RunSettings n = s;
  n.method = RlMethod::kNdp;
  const fs::path d2 = scratch / "ndp";
  TrainingRun ndp(n, d2.string(), false);
  ndp.Advance();
  ContextSeededEnv pick("pick", 1);
  try {
    ModelController c(LoadOrDie(d2 / "policy.hndp"), pick.spec());
    FAIL();
  } catch (const ModelEnvError& e) {
    EXPECT_STREQ(e.what(), "model observation size is 25, the pick task's is 23");
  }
}

}  // namespace
}  // namespace hndp::rl
