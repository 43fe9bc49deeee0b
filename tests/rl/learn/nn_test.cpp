// The RL networks against direct definitions and central finite differences
// (double): the tanh MLP, the orthogonal init, the diagonal Gaussian, and the
// NDP policy's plan (DMP rollout through the NDP head) and its gradient.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "finite_difference.h"
#include "hndp/rl/diag_gaussian.h"
#include "hndp/rl/mlp.h"
#include "hndp/rl/policy_net.h"

namespace hndp::rl {
namespace {

using test::Dot;
using test::GradientError;
using test::Uniform;

// y = W2 tanh(W1 x + b1) + b2 written out.
TEST(Mlp, ForwardMatchesTheDefinition) {
  const Mlp<double> mlp(3, {4}, 2);
  ASSERT_EQ(mlp.param_count(), 4 * 3 + 4 + 2 * 4 + 2);
  trainer::Rng rng(1);
  const std::vector<double> p = Uniform(rng, mlp.param_count()), x = Uniform(rng, 2 * 3);
  Mlp<double>::Workspace ws;
  std::vector<double> y(2 * 2);
  mlp.Forward(p.data(), x.data(), 2, ws, y.data());
  for (int b = 0; b < 2; ++b) {
    double h[4];
    for (int o = 0; o < 4; ++o) {
      double acc = p[12 + o];
      for (int i = 0; i < 3; ++i) acc += p[o * 3 + i] * x[b * 3 + i];
      h[o] = std::tanh(acc);
    }
    for (int o = 0; o < 2; ++o) {
      double acc = p[16 + 8 + o];
      for (int i = 0; i < 4; ++i) acc += p[16 + o * 4 + i] * h[i];
      EXPECT_NEAR(y[b * 2 + o], acc, 1e-14);
    }
  }
}

TEST(Mlp, BackwardMatchesFiniteDifferences) {
  const Mlp<double> mlp(5, {7, 6}, 3);
  trainer::Rng rng(2);
  const int batch = 4;
  std::vector<double> p = Uniform(rng, mlp.param_count()), x = Uniform(rng, batch * 5);
  const std::vector<double> w = Uniform(rng, batch * 3);  // L = sum w . y
  Mlp<double>::Workspace ws;
  std::vector<double> y(batch * 3);
  auto loss = [&] {
    mlp.Forward(p.data(), x.data(), batch, ws, y.data());
    return Dot(w, y);
  };
  loss();
  std::vector<double> dp(p.size(), 0.0), dx(x.size());
  mlp.Backward(p.data(), x.data(), batch, w.data(), ws, dp.data(), dx.data());
  EXPECT_LT(GradientError(p, dp, loss), 1e-8);
  EXPECT_LT(GradientError(x, dx, loss), 1e-8);
  // Backward adds into dparams.
  std::vector<double> twice = dp;
  loss();
  mlp.Backward(p.data(), x.data(), batch, w.data(), ws, twice.data(), nullptr);
  for (size_t i = 0; i < dp.size(); ++i) EXPECT_NEAR(twice[i], 2 * dp[i], 1e-12);
}

TEST(Mlp, FloatAgreesWithDouble) {
  const Mlp<double> md(6, {100, 100}, 4);
  const Mlp<float> mf(6, {100, 100}, 4);
  trainer::Rng rng(3);
  std::vector<double> p(md.param_count());
  md.InitializeOrthogonal(rng, std::sqrt(2.0), 1.0, p.data());
  const std::vector<double> x = Uniform(rng, 15 * 6, -3, 3);
  std::vector<float> pf(p.begin(), p.end()), xf(x.begin(), x.end());
  Mlp<double>::Workspace wd;
  Mlp<float>::Workspace wf;
  std::vector<double> yd(15 * 4);
  std::vector<float> yf(15 * 4);
  md.Forward(p.data(), x.data(), 15, wd, yd.data());
  mf.Forward(pf.data(), xf.data(), 15, wf, yf.data());
  for (size_t i = 0; i < yd.size(); ++i) EXPECT_NEAR(yf[i], yd[i], 1e-4);
}

TEST(Mlp, RejectsEmptyLayers) {
  EXPECT_THROW(Mlp<float>(0, {4}, 1), std::invalid_argument);
  EXPECT_THROW(Mlp<float>(3, {0}, 1), std::invalid_argument);
}

// Rows (fan-out <= fan-in) or columns orthonormal, times the gain; seeded.
TEST(OrthogonalInit, IsOrthogonalTimesGainAndSeeded) {
  for (auto [rows, cols] : {std::pair{4, 9}, std::pair{9, 4}, std::pair{5, 5}}) {
    trainer::Rng rng(7);
    std::vector<double> w(rows * cols);
    OrthogonalMatrix(rng, rows, cols, 2.0, w.data());
    const int k = std::min(rows, cols);
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) {
        double dot = 0;
        for (int i = 0; i < std::max(rows, cols); ++i)
          dot +=
              rows <= cols ? w[a * cols + i] * w[b * cols + i] : w[i * cols + a] * w[i * cols + b];
        EXPECT_NEAR(dot, a == b ? 4.0 : 0.0, 1e-12) << rows << "x" << cols;
      }
    trainer::Rng again(7);
    std::vector<double> w2(rows * cols);
    OrthogonalMatrix(again, rows, cols, 2.0, w2.data());
    EXPECT_EQ(w, w2);
  }
}

TEST(DiagGaussian, LogProbEntropyAndKlMatchTheFormulas) {
  const double mean[2] = {0.3, -1.0}, log_std[2] = {-0.5, 0.2}, x[2] = {1.0, 0.5};
  double expect = 0;
  for (int d = 0; d < 2; ++d) {
    const double s = std::exp(log_std[d]);
    expect +=
        -0.5 * std::log(2 * M_PI) - std::log(s) - (x[d] - mean[d]) * (x[d] - mean[d]) / (2 * s * s);
  }
  EXPECT_NEAR(GaussianLogProb(2, mean, log_std, x), expect, 1e-14);
  EXPECT_NEAR(GaussianEntropy(2, log_std),
              2 * 0.5 * (1 + std::log(2 * M_PI)) + log_std[0] + log_std[1], 1e-14);
  // The paper's KL: log(sg/si) + (si^2 + (mi - mg)^2) / (2 sg^2) - 1/2 per dim.
  const double mg[2] = {0.0, 0.4}, lg[2] = {0.1, -0.3};
  double kl = 0;
  for (int d = 0; d < 2; ++d) {
    const double si = std::exp(log_std[d]), sg = std::exp(lg[d]);
    kl +=
        std::log(sg / si) + (si * si + (mean[d] - mg[d]) * (mean[d] - mg[d])) / (2 * sg * sg) - 0.5;
  }
  EXPECT_NEAR(GaussianKl(2, mean, log_std, mg, lg), kl, 1e-14);
  EXPECT_NEAR(GaussianKl(2, mean, log_std, mean, log_std), 0.0, 1e-15);
}

TEST(DiagGaussian, GradientsMatchFiniteDifferences) {
  trainer::Rng rng(4);
  const int dim = 6;
  // [mean_p | log_std_p | mean_q | log_std_q | x]
  std::vector<double> v = Uniform(rng, 5 * dim);
  auto at = [&](int block) { return v.data() + block * dim; };
  std::vector<double> g(v.size(), 0.0);
  GaussianLogProbBackward(dim, at(0), at(1), at(4), 1.0, g.data(), g.data() + dim);
  std::vector<double> g_lp(v.size(), 0.0);
  std::copy(g.begin(), g.begin() + 2 * dim, g_lp.begin());
  // The x block is not differentiated: check the mean and log_std blocks only.
  std::vector<double> head(v.begin(), v.begin() + 2 * dim),
      gh(g_lp.begin(), g_lp.begin() + 2 * dim);
  auto lp = [&] { return GaussianLogProb(dim, head.data(), head.data() + dim, at(4)); };
  EXPECT_LT(GradientError(head, gh, lp), 1e-8);

  std::vector<double> gk(4 * dim, 0.0);
  GaussianKlBackward(dim, at(0), at(1), at(2), at(3), 1.0, gk.data(), gk.data() + dim,
                     gk.data() + 2 * dim, gk.data() + 3 * dim);
  std::vector<double> four(v.begin(), v.begin() + 4 * dim);
  auto kl = [&] {
    return GaussianKl(dim, four.data(), four.data() + dim, four.data() + 2 * dim,
                      four.data() + 3 * dim);
  };
  EXPECT_LT(GradientError(four, gk, kl), 1e-8);
}

PolicySpec SmallNdpSpec() {
  // obs = [q (3), dq (3), goal (2)]
  PolicySpec s = NdpPolicySpec(8, 3, 0.05, 0.05, 0, 3);
  s.hidden = {6, 5};
  s.dmp.n_basis = 4;
  s.dmp.points = 5;
  s.weight_scale = 3;  // keeps the finite differences well scaled
  return s;
}

// The NDP decision is the DMP plan from y0 = q, dy0 = dq / k, in action units:
// a_k = (y_k - y_{k-1}) / action_scale, with g = q + goal_scale o_g, w = weight_scale o_w.
TEST(NdpPolicy, PlanIsTheDmpRolloutFromTheObservedState) {
  const PolicySpec spec = SmallNdpSpec();
  const PolicyNet<double> net(spec);
  ASSERT_EQ(net.decision_size(), 5 * 3);
  trainer::Rng rng(5);
  std::vector<double> p(net.param_count());
  net.Initialize(rng, p.data());
  const std::vector<double> obs_raw = Uniform(rng, 8), obs_norm = Uniform(rng, 8);
  auto ws = net.MakeWorkspace();
  std::vector<double> mean(15);
  net.Forward(p.data(), obs_norm.data(), obs_raw.data(), 1, ws, mean.data());

  // The same by hand: MLP outputs, decoded, integrated by DmpIntegrate.
  std::vector<double> o(3 * 5);
  typename Mlp<double>::Workspace mws;
  net.mlp().Forward(p.data(), obs_norm.data(), 1, mws, o.data());
  const double k = DmpTimeScale(spec.dmp, spec.control_period);
  std::vector<double> goal(3), w(3 * 4), y0(obs_raw.begin(), obs_raw.begin() + 3), dy0(3), y(15);
  for (int d = 0; d < 3; ++d) {
    goal[d] = y0[d] + spec.goal_scale * o[d * 5];
    for (int i = 0; i < 4; ++i) w[d * 4 + i] = spec.weight_scale * o[d * 5 + 1 + i];
    dy0[d] = obs_raw[3 + d] / k;
  }
  DmpIntegrate<double>(spec.dmp, w.data(), goal.data(), y0.data(), dy0.data(), y.data(), nullptr,
                       nullptr);
  // The decision is the plan's per-step increments, step k's action: the
  // env's joint target, moved by them, follows the plan.
  for (int t = 0; t < 5; ++t) {
    const double* a = DecisionAction(spec, mean.data(), t);
    for (int d = 0; d < 3; ++d) {
      const double prev = t == 0 ? y0[d] : y[(t - 1) * 3 + d];
      EXPECT_NEAR(a[d], (y[t * 3 + d] - prev) / spec.action_scale, 1e-9);
    }
  }
}

TEST(NdpPolicy, BackwardMatchesFiniteDifferences) {
  const PolicySpec spec = SmallNdpSpec();
  const PolicyNet<double> net(spec);
  trainer::Rng rng(6);
  std::vector<double> p = Uniform(rng, net.param_count(), -0.5, 0.5);
  const int batch = 3;
  const std::vector<double> obs_raw = Uniform(rng, batch * 8), obs_norm = Uniform(rng, batch * 8);
  const std::vector<double> w = Uniform(rng, batch * 15);
  auto ws = net.MakeWorkspace();
  std::vector<double> mean(batch * 15);
  auto loss = [&] {
    net.Forward(p.data(), obs_norm.data(), obs_raw.data(), batch, ws, mean.data());
    return Dot(w, mean);
  };
  loss();
  std::vector<double> dp(p.size(), 0.0);
  net.Backward(p.data(), obs_norm.data(), obs_raw.data(), batch, w.data(), ws, dp.data());
  EXPECT_LT(GradientError(p, dp, loss), 1e-7);
}

TEST(PolicySpec, ErrorsNameTheField) {
  PolicySpec s = NdpPolicySpec(8, 3, 0.05, 0.05, 0, 3);
  EXPECT_EQ(PolicySpecError(s), "");
  s.joint_velocity_offset = 6;
  EXPECT_EQ(PolicySpecError(s),
            "policy: joint_velocity_offset + action_size exceeds observation_size");
  s = NdpPolicySpec(8, 3, 0.05, 0.05, 0, 3);
  s.dmp.dof = 2;
  EXPECT_EQ(PolicySpecError(s), "policy: dmp.dof must equal action_size");
  EXPECT_THROW(PolicyNet<float>{s}, std::invalid_argument);
}

}  // namespace
}  // namespace hndp::rl
