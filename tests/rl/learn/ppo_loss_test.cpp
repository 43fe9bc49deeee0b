// The PPO minibatch loss: the clipped surrogate and clipped value loss against
// their definitions on hand-picked samples, and the whole loss (+ the H-NDP KL
// and L_BC terms) of both policy kinds against central finite differences
// over every parameter (double).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "finite_difference.h"
#include "hndp/rl/diag_gaussian.h"
#include "hndp/rl/policy_targets.h"
#include "hndp/rl/ppo_loss.h"
#include "hndp/rl/ppo_model.h"

namespace hndp::rl {
namespace {

using test::GradientError;
using test::Uniform;

TEST(PpoLoss, TermsMatchTheDefinitionsInsideAndOutsideTheClip) {
  // ratio = exp(log_prob - old): 1.05 (inside), 1.5 and 0.5 (outside), with
  // both signs of advantage; values inside and outside the 0.1 clip.
  const double lp[4] = {std::log(1.05), std::log(1.5), std::log(0.5), std::log(1.5)};
  const double old[4] = {0, 0, 0, 0};
  const double adv[4] = {1.0, 2.0, -1.0, -0.5};
  const double v[4] = {0.5, 1.0, -0.3, 0.2};
  const double ov[4] = {0.45, 0.5, 0.0, 0.2};
  const double ret[4] = {1.0, 0.0, 0.5, 1.0};
  PpoLossOptions o;  // clip 0.1, value 0.5, entropy 0.01
  double dlp[4], dv[4];
  const PpoLossTerms t = PpoLoss(4, lp, old, adv, v, ov, ret, 2.0, o, dlp, dv);
  // surrogate: min(r A, clamp(r) A): 1.05, min(3, 2.2) = 2.2, min(-0.5, -0.9) = -0.9, min(-0.75,
  // -0.55)
  EXPECT_NEAR(t.action_loss, -(1.05 + 2.2 - 0.9 - 0.75) / 4, 1e-12);
  // value: max((v - R)^2, (v_clip - R)^2), v_clip = ov + clamp(v - ov, +-0.1)
  const double l0 = std::max(0.25, 0.25), l1 = std::max(1.0, 0.36), l2 = std::max(0.64, 0.36),
               l3 = std::max(0.64, 0.64);
  EXPECT_NEAR(t.value_loss, 0.5 * (l0 + l1 + l2 + l3) / 4, 1e-12);
  EXPECT_NEAR(t.total, 0.5 * t.value_loss + t.action_loss - 0.01 * 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.clip_fraction, 0.75);
  // Gradients: through ratio where the unclipped branch is the min, else 0.
  EXPECT_NEAR(dlp[0], -1.0 * 1.05 / 4, 1e-12);
  EXPECT_NEAR(dlp[1], 0.0, 1e-15);            // clipped branch active
  EXPECT_NEAR(dlp[2], 0.0, 1e-15);            // A < 0, ratio < 1 - clip: clipped is the min
  EXPECT_NEAR(dlp[3], 0.5 * 1.5 / 4, 1e-12);  // A < 0, ratio > 1 + clip: unclipped is the min
  EXPECT_NEAR(dv[0], 0.5 * (0.5 - 1.0) / 4, 1e-12);
  EXPECT_NEAR(dv[1], 0.5 * (1.0 - 0.0) / 4, 1e-12);
  EXPECT_NEAR(dv[2], 0.5 * (-0.3 - 0.5) / 4, 1e-12);
  EXPECT_NEAR(dv[3], 0.5 * (0.2 - 1.0) / 4, 1e-12);
  o.clipped_value_loss = false;
  const PpoLossTerms u = PpoLoss(4, lp, old, adv, v, ov, ret, 2.0, o, dlp, dv);
  EXPECT_NEAR(u.value_loss, 0.5 * (0.25 + 1.0 + 0.64 + 0.64) / 4, 1e-12);
}

// A minibatch whose ratios and value changes sit well inside or well outside
// the clip range (never near a kink, where finite differences are undefined).
struct Minibatch {
  std::vector<double> obs_norm, obs_raw, decision, old_log_prob, advantage, old_value, ret;
  std::vector<double> kl_mean, kl_log_std, bc_obs_norm, bc_obs_raw, bc_mean;
};

Minibatch MakeMinibatch(const PpoModel<double>& model, const std::vector<double>& params, int n,
                        trainer::Rng& rng) {
  const int obs = model.policy().spec().observation_size, dim = model.decision_size();
  Minibatch m;
  m.obs_norm = Uniform(rng, n * obs, -2, 2);
  m.obs_raw = Uniform(rng, n * obs, -1, 1);
  auto ws = model.MakeWorkspace();
  std::vector<double> mean(n * dim), value(n);
  model.Evaluate(params.data(), m.obs_norm.data(), m.obs_raw.data(), n, ws, mean.data(),
                 value.data());
  m.decision = mean;
  for (double& x : m.decision) x += rng.Uniform(-1, 1);
  const double* log_std = params.data() + model.log_std_offset();
  const double offsets[4] = {0.02, -0.5, 0.6, -0.03};  // inside, outside, outside, inside
  for (int i = 0; i < n; ++i) {
    const double lp =
        GaussianLogProb(dim, mean.data() + i * dim, log_std, m.decision.data() + i * dim);
    m.old_log_prob.push_back(lp + offsets[i % 4]);
    m.advantage.push_back(rng.Uniform(-2, 2));
    m.old_value.push_back(value[i] + (i % 3 == 0 ? 0.5 : i % 3 == 1 ? -0.02 : -0.4));
    m.ret.push_back(rng.Uniform(-1, 1));
  }
  m.kl_mean = Uniform(rng, n * dim, -1, 1);
  m.kl_log_std = Uniform(rng, dim, -0.5, 0.5);
  const int nb = 3;
  m.bc_obs_norm = Uniform(rng, nb * obs, -2, 2);
  m.bc_obs_raw = Uniform(rng, nb * obs, -1, 1);
  m.bc_mean = Uniform(rng, nb * dim, -1, 1);
  return m;
}

void CheckGradient(const PolicySpec& spec, uint64_t seed) {
  const PpoModel<double> model(spec, {8, 7});
  trainer::Rng rng(seed);
  std::vector<double> params(model.param_count());
  model.Initialize(rng, 0.0, params.data());
  for (int i = model.log_std_offset(); i < model.value_offset(); ++i)
    params[i] = rng.Uniform(-0.3, 0.3);
  const int n = 8;
  const Minibatch m = MakeMinibatch(model, params, n, rng);
  const PpoBatch<double> batch{n,
                               m.obs_norm.data(),
                               m.obs_raw.data(),
                               m.decision.data(),
                               m.old_log_prob.data(),
                               m.advantage.data(),
                               m.old_value.data(),
                               m.ret.data()};
  PpoExtras<double> extras;
  extras.kl_mean = m.kl_mean.data();
  extras.kl_log_std = m.kl_log_std.data();
  extras.kl_alpha = 0.3;
  extras.bc_count = 3;
  extras.bc_obs_norm = m.bc_obs_norm.data();
  extras.bc_obs_raw = m.bc_obs_raw.data();
  extras.bc_target_mean = m.bc_mean.data();
  extras.bc_coef = 0.7;
  PpoLossOptions options;
  auto ws = model.MakeWorkspace();
  std::vector<double> grad(params.size());
  const PpoLossTerms t = model.Gradient(params.data(), batch, options, extras, ws, grad.data());
  EXPECT_GT(t.clip_fraction, 0.3);  // both branches of the surrogate are exercised
  EXPECT_LT(t.clip_fraction, 0.7);
  EXPECT_GT(t.kl_loss, 0);
  EXPECT_GT(t.bc_loss, 0);
  std::vector<double> scratch(params.size());
  auto loss = [&] {
    return model.Gradient(params.data(), batch, options, extras, ws, scratch.data()).total;
  };
  EXPECT_LT(GradientError(params, grad, loss), 1e-6);
  // The PPO part alone, the value loss unclipped, no entropy.
  options.clipped_value_loss = false;
  options.entropy_coef = 0;
  const PpoExtras<double> none;
  model.Gradient(params.data(), batch, options, none, ws, grad.data());
  auto plain = [&] {
    return model.Gradient(params.data(), batch, options, none, ws, scratch.data()).total;
  };
  EXPECT_LT(GradientError(params, grad, plain), 1e-6);
}

TEST(PpoModel, GaussianMlpGradientMatchesFiniteDifferences) {
  PolicySpec spec;
  spec.observation_size = 5;
  spec.action_size = 3;
  spec.hidden = {9, 6};
  CheckGradient(spec, 11);
}

TEST(PpoModel, NdpGradientMatchesFiniteDifferences) {
  PolicySpec spec = NdpPolicySpec(7, 2, 0.05, 0.05, 0, 2);  // obs = [q (2), dq (2), goal (3)]
  spec.hidden = {6, 5};
  spec.dmp.points = 4;
  spec.weight_scale = 2;
  CheckGradient(spec, 12);
}

// L_BC compares plans as positions: increments (1, 1) and (2, 0) differ by
// (1, -1) step by step but end at the same place: positions 1 and 2 vs 2 and 2.
TEST(PolicyTargets, BehaviourCloningComparesPlanPositions) {
  const double mean[4] = {1, 0, 1, 0};    // 2 steps x 2 joints: joint 0 moves 1, 1
  const double target[4] = {2, 0, 0, 0};  // joint 0 moves 2, 0
  const GaussianTargets<double> t{1, 4, target, nullptr};
  double d[4] = {0, 0, 0, 0};
  // positions: (1, 2) vs (2, 2) -> squared error 1; gradient 2 * (sum_{k >= j} diff_k).
  EXPECT_DOUBLE_EQ(BehaviourCloningLoss(t, 2, mean, 0.5, d), 0.5);
  EXPECT_DOUBLE_EQ(d[0], 0.5 * 2 * (-1 + 0));
  EXPECT_DOUBLE_EQ(d[2], 0.0);
  EXPECT_DOUBLE_EQ(d[1], 0.0);
  // One step per decision: the plain L2 between the means.
  double e[4] = {0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(BehaviourCloningLoss(t, 1, mean, 1.0, e), 1.0 + 1.0);
}

// DnC distillation: KL(pi_local || pi_global) differentiated for the global.
TEST(PolicyTargets, KlFromTargetsDifferentiatesTheSecondArgument) {
  trainer::Rng rng(13);
  const int n = 4, dim = 3;
  const std::vector<double> mq = Uniform(rng, n * dim), lq = Uniform(rng, dim, -0.5, 0.5);
  std::vector<double> p = Uniform(rng, n * dim + dim, -0.5, 0.5);  // [mean | log_std]
  const GaussianTargets<double> q{n, dim, mq.data(), lq.data()};
  std::vector<double> g(p.size(), 0.0);
  const double v =
      KlFromTargets(q, p.data(), p.data() + n * dim, 0.5, g.data(), g.data() + n * dim);
  std::vector<double> scratch(p.size());
  auto loss = [&] {
    return KlFromTargets(q, p.data(), p.data() + n * dim, 0.5, scratch.data(),
                         scratch.data() + n * dim);
  };
  EXPECT_NEAR(loss(), v, 1e-15);
  EXPECT_LT(GradientError(p, g, loss), 1e-8);
  // Zero at the target itself.
  std::vector<double> at(mq);
  at.insert(at.end(), lq.begin(), lq.end());
  EXPECT_NEAR(KlFromTargets(q, at.data(), at.data() + n * dim, 1.0, scratch.data(),
                            scratch.data() + n * dim),
              0.0, 1e-15);
}

}  // namespace
}  // namespace hndp::rl
