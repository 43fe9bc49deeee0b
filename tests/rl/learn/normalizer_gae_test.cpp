// Running normalisers against the pooled statistics they stand for, the
// return scaling step by step, and GAE against its sum form.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "finite_difference.h"
#include "hndp/rl/gae.h"
#include "hndp/rl/normalizer.h"

namespace hndp::rl {
namespace {

// Merging batches equals the pooled mean/variance of all samples plus the
// prior (mean 0, var 1, weight 1e-4) the statistics start from.
TEST(RunningMeanStd, EqualsThePooledStatistics) {
  trainer::Rng rng(1);
  RunningMeanStd s(2);
  std::vector<double> all;
  for (int b = 0; b < 5; ++b) {
    const std::vector<double> x = test::Uniform(rng, 2 * (3 + b), -4, 7);
    s.Update(x.data(), 3 + b);
    all.insert(all.end(), x.begin(), x.end());
  }
  const double n = double(all.size() / 2), prior = 1e-4;
  ASSERT_NEAR(s.count, n + prior, 1e-12);
  for (int d = 0; d < 2; ++d) {
    double sum = 0;
    for (size_t i = d; i < all.size(); i += 2) sum += all[i];
    const double mean = sum / (n + prior);    // the prior's mean is 0
    double m2 = prior * (1.0 + mean * mean);  // the prior's var 1 around its mean 0
    for (size_t i = d; i < all.size(); i += 2) m2 += (all[i] - mean) * (all[i] - mean);
    EXPECT_NEAR(s.mean[d], mean, 1e-12);
    EXPECT_NEAR(s.var[d], m2 / (n + prior), 1e-10);
  }
}

TEST(ObservationNormalizer, CentresScalesAndClips) {
  ObservationNormalizer n(1, 10, 1e-8);
  const double x[4] = {1, 2, 3, 1e6};
  std::vector<double> out(4);
  n.UpdateAndNormalize(x, 3, out.data());  // the last value is not part of the batch
  const RunningMeanStd& s = n.stats();
  EXPECT_NEAR(out[0], (1 - s.mean[0]) / std::sqrt(s.var[0] + 1e-8), 1e-12);
  n.Normalize(x + 3, 1, out.data() + 3);
  EXPECT_EQ(out[3], 10.0);
}

// ret = gamma ret + r per env; r / sqrt(var(ret) + eps), clipped; ret = 0 after an episode's end.
TEST(ReturnNormalizer, ScalesByTheDiscountedReturnsStd) {
  ReturnNormalizer n(2, 0.9, 10, 1e-8);
  RunningMeanStd ref(1);
  double ret[2] = {0, 0};
  const double rewards[3][2] = {{1, 2}, {0.5, -1}, {3, 0}};
  const unsigned char done[3][2] = {{0, 1}, {0, 0}, {1, 0}};
  for (int t = 0; t < 3; ++t) {
    double scaled[2];
    n.Scale(rewards[t], done[t], scaled);
    for (int e = 0; e < 2; ++e) ret[e] = 0.9 * ret[e] + rewards[t][e];
    ref.Update(ret, 2);
    for (int e = 0; e < 2; ++e) {
      EXPECT_NEAR(scaled[e], rewards[t][e] / std::sqrt(ref.var[0] + 1e-8), 1e-12);
      if (done[t][e]) ret[e] = 0;
      EXPECT_EQ(n.returns()[e], ret[e]);
    }
  }
}

// A_t = sum_l prod_{j<l} (discount_j lambda mask_j) delta_{t+l}.
TEST(Gae, EqualsTheDiscountedSumOfTdErrors) {
  const int n = 6;
  const double r[n] = {1, 0, 2, -1, 0.5, 3};
  const double disc[n] = {0.99, 0.99, 0.95, 0.99, 0.9, 0.99};  // mixed decision lengths
  const double mask[n] = {1, 1, 0, 1, 1, 1};                   // an episode ends at 2
  const double v[n] = {0.3, -0.2, 1.0, 0.0, 0.4, -0.5};
  const double last = 0.7, lambda = 0.95;
  double adv[n], ret[n];
  ComputeGae(n, r, disc, mask, v, last, lambda, adv, ret);
  double delta[n];
  for (int t = 0; t < n; ++t)
    delta[t] = r[t] + disc[t] * mask[t] * (t + 1 < n ? v[t + 1] : last) - v[t];
  for (int t = 0; t < n; ++t) {
    double sum = 0, w = 1;
    for (int l = t; l < n; ++l) {
      sum += w * delta[l];
      w *= disc[l] * lambda * mask[l];
    }
    EXPECT_NEAR(adv[t], sum, 1e-12) << t;
    EXPECT_NEAR(ret[t], sum + v[t], 1e-12);
  }
}

}  // namespace
}  // namespace hndp::rl
