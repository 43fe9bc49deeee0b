// Regions: k-means over uniform contexts, deterministic, covering the range.
#include "hndp/rl/regions.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hndp/rl/env.h"

namespace hndp::rl {
namespace {

EnvSpec Spec(const std::string& task) { return MakeEnv(task, 1)->spec(); }

TEST(RlRegions, SameSeedSameRegionsBitForBit) {
  const EnvSpec spec = Spec("pick");
  const Regions a = Regions::Fit(spec, 4, 9), b = Regions::Fit(spec, 4, 9);
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(a.Centre(r), b.Centre(r));
    EXPECT_EQ(a.Share(r), b.Share(r));
  }
  trainer::Rng ra(3), rb(3);
  std::vector<double> ca(2), cb(2);
  for (int i = 0; i < 50; ++i) {
    a.Sample(i % 4, ra, ca);
    b.Sample(i % 4, rb, cb);
    ASSERT_EQ(ca, cb);
  }
}

TEST(RlRegions, ThrowSlideSplitsIntoFourEqualIntervals) {
  // k-means of a uniform interval: equal parts, centres at their middles.
  const Regions r = Regions::Fit(Spec("throw"), 4, 1);
  ASSERT_EQ(r.count(), 4);
  const double expected[4] = {-0.3, -0.1, 0.1, 0.3};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(r.Centre(i)[0], expected[i], 0.02) << i;  // numbered along goal_y
    EXPECT_NEAR(r.Share(i), 0.25, 0.03) << i;
  }
  EXPECT_EQ(r.Assign(std::vector<double>{-0.39}), 0);
  EXPECT_EQ(r.Assign(std::vector<double>{0.05}), 2);
  EXPECT_EQ(r.Assign(std::vector<double>{0.39}), 3);
}

TEST(RlRegions, RegionsCoverTheRangeAndSamplesStayInTheirRegion) {
  for (const std::string task : {"pick", "catch"}) {
    const EnvSpec spec = Spec(task);
    const Regions regions = Regions::Fit(spec, 4, 2);
    double total = 0;
    for (int r = 0; r < 4; ++r) {
      EXPECT_GT(regions.Share(r), 0.15) << task << " " << r;
      EXPECT_LT(regions.Share(r), 0.35) << task << " " << r;
      total += regions.Share(r);
      EXPECT_EQ(regions.Assign(regions.Centre(r)), r) << task;
    }
    EXPECT_NEAR(total, 1.0, 1e-9);
    // Uniform contexts land in every region about equally often.
    trainer::Rng rng(4);
    std::vector<int> hits(4, 0);
    std::vector<double> c(2);
    for (int i = 0; i < 4000; ++i) {
      SampleContext(spec, rng, c);
      ++hits[size_t(regions.Assign(c))];
    }
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(hits[size_t(r)] / 4000.0, regions.Share(r), 0.03);
    // A region's samples are in range, in the region, centred on its centre.
    for (int r = 0; r < 4; ++r) {
      double mean[2] = {0, 0};
      for (int i = 0; i < 400; ++i) {
        regions.Sample(r, rng, c);
        for (int d = 0; d < 2; ++d) {
          ASSERT_GE(c[size_t(d)], spec.context_low[size_t(d)]);
          ASSERT_LE(c[size_t(d)], spec.context_high[size_t(d)]);
          mean[d] += c[size_t(d)] / 400;
        }
        ASSERT_EQ(regions.Assign(c), r);
      }
      for (int d = 0; d < 2; ++d) {
        const double range = spec.context_high[size_t(d)] - spec.context_low[size_t(d)];
        EXPECT_NEAR(mean[d], regions.Centre(r)[size_t(d)], 0.05 * range) << task << " " << r;
      }
    }
  }
}

TEST(RlRegions, SizesAreChecked) {
  const EnvSpec spec = Spec("throw");
  auto message = [&](int count, int samples) {
    try {
      Regions::Fit(spec, count, 1, samples);
    } catch (const EnvError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(0, 4000), "throw: 0 regions (1 to 64)");
  EXPECT_EQ(message(65, 4000), "throw: 65 regions (1 to 64)");
  EXPECT_EQ(message(4, 39), "throw: 39 samples for 4 regions (40 to 1000000)");
  EXPECT_EQ(message(1, 10), "no error");
  const Regions one = Regions::Fit(spec, 1, 1, 10);
  EXPECT_EQ(one.Assign(std::vector<double>{0.4}), 0);
  EXPECT_NEAR(one.Share(0), 1.0, 1e-12);
}

}  // namespace
}  // namespace hndp::rl
