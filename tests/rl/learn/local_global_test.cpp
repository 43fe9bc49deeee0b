// The H-NDP and PPO-DnC loops (local_global.h) on the toy reaching task with
// four regions (quarter circles of goals): the global policy learns the whole
// task, the KL term pulls a local towards the global, the L_BC minibatch cap
// binds only below its share, DnC's distillation fits
// the global to the locals and restarts them from it, and the whole trainer
// resumes bit for bit from its bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "hndp/rl/local_global.h"
#include "toy_reach_env.h"

namespace hndp::rl {
namespace {

using test::ToyReachEnv;

constexpr double kRadius = 0.6;

// Goals on the circle of radius 0.6 at angles in [lo, hi).
ContextSampler Arc(double lo, double hi) {
  return [lo, hi](trainer::Rng& rng, std::span<double> goal) {
    const double a = rng.Uniform(lo, hi);
    goal[0] = kRadius * std::cos(a);
    goal[1] = kRadius * std::sin(a);
  };
}

std::vector<ContextSampler> Quadrants() {
  std::vector<ContextSampler> r;
  for (int k = 0; k < 4; ++k) r.push_back(Arc(k * M_PI / 2, (k + 1) * M_PI / 2));
  return r;
}

EnvFactory Toy() {
  return [](uint64_t) { return std::make_unique<ToyReachEnv>(2); };
}

PolicySpec Spec(PolicyKind kind, int hidden) {
  PolicySpec s = kind == PolicyKind::kNdp ? NdpPolicySpec(6, 2, 0.05, 0.05, 0, 2) : PolicySpec{};
  s.observation_size = 6;
  s.action_size = 2;
  s.hidden = {hidden, hidden};
  return s;
}

PpoOptions Options(PolicyKind kind, int hidden, int envs) {
  PpoOptions o;
  o.envs = envs;
  o.value_hidden = {hidden, hidden};
  o.minibatches = kind == PolicyKind::kNdp ? 6 : 32;
  return o;
}

double MeanReturn(PpoAgent& agent, int episodes) {
  ToyReachEnv env(2);
  trainer::Rng rng(4321);
  const ContextSampler circle = Arc(0, 2 * M_PI);
  std::vector<double> goal(2);
  double sum = 0;
  for (int i = 0; i < episodes; ++i) {
    circle(rng, goal);
    sum += RunEvaluationEpisode(agent, env, goal).return_sum;
  }
  return sum / episodes;
}

TEST(LocalGlobal, HndpGlobalLearnsTheWholeTask) {
  LocalGlobalOptions lg;
  lg.local_updates = 10;
  lg.global_updates = 10;
  lg.total_iterations = 4;
  LocalGlobalTrainer t(Spec(PolicyKind::kNdp, 32), Options(PolicyKind::kNdp, 32, 10), lg, Toy(),
                       Quadrants(), Arc(0, 2 * M_PI), 1);
  const double before = MeanReturn(t.global(), 30);
  double bc_first = 0, bc_last = 0;
  for (int i = 0; i < 4; ++i) {
    const LocalGlobalStats s = t.Iterate();
    EXPECT_EQ(s.iteration, i);
    ASSERT_EQ(s.local_updates.size(), 4u);
    ASSERT_EQ(s.global_updates.size(), 1u);
    EXPECT_GT(s.global_updates[0].bc_loss, 0);
    EXPECT_GT(s.local_updates[0].kl_loss, 0);  // alpha 1e-3 by default
    // 4 locals + the global, 10 updates each of 10 envs x 50 steps.
    EXPECT_EQ(s.env_steps, (4 + 1) * 10 * 500);
    // L_BC alone first fits the global to the locals' plans.
    EXPECT_LT(s.distill.last_epoch_loss, 0.5 * s.distill.first_epoch_loss);
    if (i == 0) bc_first = s.global_updates[0].bc_loss;
    bc_last = s.global_updates[0].bc_loss;
  }
  const double after = MeanReturn(t.global(), 30);
  std::printf(
      "h-ndp global: mean return %.2f untrained, %.2f after 4 iterations; L_BC %.3f -> %.3f\n",
      before, after, bc_first, bc_last);
  EXPECT_GT(after, before + 10);
  EXPECT_EQ(t.env_steps(), 4 * (4 + 1) * 10 * 500);
}

// H-NDP's locals restart from the global at every iteration: each then holds
// the global's observation statistics plus its own iteration's states; without
// the warm start only its own two iterations'.
TEST(LocalGlobal, HndpLocalsStartFromTheGlobal) {
  for (const bool warm : {true, false}) {
    LocalGlobalOptions lg;
    lg.local_updates = 2;
    lg.global_updates = 1;
    lg.bc_distill_epochs = 2;
    lg.warm_start_locals = warm;
    LocalGlobalTrainer t(Spec(PolicyKind::kNdp, 16), Options(PolicyKind::kNdp, 16, 2), lg, Toy(),
                         Quadrants(), Arc(0, 2 * M_PI), 5);
    t.Iterate();
    const double global_count = t.global().observation_normalizer().stats().count;
    t.Iterate();
    const double own = 2 * 2 * 50;  // 2 updates of 2 envs x 50 steps
    for (int i = 0; i < 4; ++i) {
      const double count = t.local(i).observation_normalizer().stats().count;
      EXPECT_NEAR(count, warm ? global_count + own : 2 * own, 1e-3) << "warm " << warm << " " << i;
    }
  }
}

TEST(LocalGlobal, HndpBcMinibatchCapsTheLBcStatesPerMinibatch) {
  // 4 locals x 2 updates x 20 decisions = 160 L_BC states; the global's
  // rollout of 20 decisions makes 6 minibatches, so 26 L_BC states each
  // uncapped: a cap of 64 does not bind (the same bits), one of 4 does.
  std::vector<std::vector<float>> globals;
  for (const int cap : {0, 64, 4}) {
    LocalGlobalOptions lg;
    lg.local_updates = 2;
    lg.global_updates = 2;
    lg.bc_distill_epochs = 1;
    lg.bc_minibatch = cap;
    LocalGlobalTrainer t(Spec(PolicyKind::kNdp, 16), Options(PolicyKind::kNdp, 16, 2), lg, Toy(),
                         Quadrants(), Arc(0, 2 * M_PI), 9);
    const LocalGlobalStats s = t.Iterate();
    EXPECT_GT(s.global_updates.at(0).bc_loss, 0) << cap;
    globals.push_back(t.global().parameters());
  }
  EXPECT_EQ(globals[0], globals[1]);
  EXPECT_NE(globals[0], globals[2]);
  LocalGlobalOptions bad;
  bad.bc_minibatch = -1;
  EXPECT_THROW(LocalGlobalTrainer(Spec(PolicyKind::kNdp, 16), Options(PolicyKind::kNdp, 16, 2), bad,
                                  Toy(), Quadrants(), Arc(0, 2 * M_PI), 9),
               std::invalid_argument);
}

TEST(LocalGlobal, DncDistilsTheLocalsAndRestartsThemFromTheGlobal) {
  LocalGlobalOptions lg;
  lg.method = LocalGlobalMethod::kDnc;
  lg.local_updates = 3;
  lg.kl_alpha = 0;
  lg.distill.epochs = 10;
  LocalGlobalTrainer t(Spec(PolicyKind::kGaussianMlp, 16), Options(PolicyKind::kGaussianMlp, 16, 2),
                       lg, Toy(), Quadrants(), Arc(0, 2 * M_PI), 2);
  const LocalGlobalStats s = t.Iterate();
  EXPECT_TRUE(s.global_episodes.empty());  // DnC's global collects nothing
  EXPECT_LT(s.distill.last_epoch_loss, 0.5 * s.distill.first_epoch_loss);
  const int policy_values = t.global().model().value_offset();
  for (int i = 0; i < 4; ++i) {
    const std::vector<float>& l = t.local(i).parameters();
    const std::vector<float>& g = t.global().parameters();
    EXPECT_TRUE(std::equal(l.begin(), l.begin() + policy_values, g.begin())) << i;
    EXPECT_EQ(t.local(i).observation_normalizer().stats().mean,
              t.global().observation_normalizer().stats().mean);
  }
}

// alpha KL(pi_i || pi_g) keeps a local's decisions near the global's.
TEST(LocalGlobal, KlTermPullsTheLocalTowardsTheGlobal) {
  auto distance_to_global = [](double alpha) {
    LocalGlobalOptions lg;
    lg.local_updates = 5;
    lg.global_updates = 1;
    // The KL's pull alone: the local from its own start, no fit of the global.
    lg.warm_start_locals = false;
    lg.bc_distill_epochs = 0;
    lg.kl_alpha = alpha;
    LocalGlobalTrainer t(Spec(PolicyKind::kGaussianMlp, 16),
                         Options(PolicyKind::kGaussianMlp, 16, 2), lg, Toy(), {Arc(0, M_PI / 2)},
                         Arc(0, 2 * M_PI), 3);
    t.Iterate();
    std::vector<double> states(20 * 6, 0.0);
    trainer::Rng rng(8);
    for (int i = 0; i < 20; ++i) Arc(0, M_PI / 2)(rng, std::span<double>(&states[i * 6 + 4], 2));
    const int dim = t.global().decision_size();
    std::vector<float> ml(20 * dim), mg(20 * dim);
    t.local(0).MeanDecisions(states.data(), 20, ml.data());
    t.global().MeanDecisions(states.data(), 20, mg.data());
    double d2 = 0;
    for (size_t i = 0; i < ml.size(); ++i) d2 += (ml[i] - mg[i]) * (ml[i] - mg[i]);
    return std::sqrt(d2 / ml.size());
  };
  const double free = distance_to_global(0), tied = distance_to_global(10);
  EXPECT_LT(tied, 0.5 * free) << "alpha 0: " << free << ", alpha 10: " << tied;
}

TEST(LocalGlobal, ResumesBitForBit) {
  for (LocalGlobalMethod method : {LocalGlobalMethod::kHndp, LocalGlobalMethod::kDnc}) {
    LocalGlobalOptions lg;
    lg.method = method;
    lg.local_updates = 2;
    lg.global_updates = 2;
    lg.distill.epochs = 2;
    const PolicySpec spec = Spec(PolicyKind::kNdp, 8);
    const PpoOptions options = Options(PolicyKind::kNdp, 8, 2);
    auto make = [&] {
      return std::make_unique<LocalGlobalTrainer>(spec, options, lg, Toy(), Quadrants(),
                                                  Arc(0, 2 * M_PI), 5);
    };
    auto straight = make();
    straight->Iterate();
    straight->Iterate();
    auto first = make();
    first->Iterate();
    const std::string bytes = first->SaveState();
    auto resumed = make();
    resumed->LoadState(bytes);
    EXPECT_EQ(resumed->iterations(), 1);
    resumed->Iterate();
    EXPECT_EQ(resumed->SaveState(), straight->SaveState());
    // Another method's bytes are refused.
    LocalGlobalOptions other = lg;
    other.method =
        method == LocalGlobalMethod::kHndp ? LocalGlobalMethod::kDnc : LocalGlobalMethod::kHndp;
    LocalGlobalTrainer wrong(spec, options, other, Toy(), Quadrants(), Arc(0, 2 * M_PI), 5);
    EXPECT_THROW(wrong.LoadState(bytes), std::runtime_error);
  }
}

}  // namespace
}  // namespace hndp::rl
