#include "hndp/trainer/example_demo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace hndp::trainer {
namespace {

TEST(ExampleDemo, ReachAndReturnFromTheHomePose) {
  const Demo d = ExampleDemo({});  // 100 Hz for 7 s
  ASSERT_EQ(d.rows(), 701);
  ASSERT_EQ(d.dof(), 7);
  EXPECT_EQ(d.joints.front(), "j1");
  EXPECT_DOUBLE_EQ(d.t[350], 3.5);
  const double home[7] = {0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4};
  const double move[7] = {0.6, 0.35, 0.0, 0.5, 0.0, -0.3, 0.4};
  for (int j = 0; j < 7; ++j) {
    EXPECT_DOUBLE_EQ(d.at(0, j), home[j]) << j;
    EXPECT_NEAR(d.at(700, j), home[j] + move[j], 1e-12) << j;  // j3, j5 back where they began
  }
  // j3 and j5 do move on the way (what scaled forcing cannot represent).
  EXPECT_GT(std::abs(d.at(350, 2) - home[2]), 0.1);
  EXPECT_GT(std::abs(d.at(350, 4) - home[4]), 0.1);
}

TEST(ExampleDemo, SpikesAreIsolatedGlitchesPlacedByTheSeed) {
  ExampleDemoOptions o;
  o.rate = 50;
  o.duration = 2;
  const Demo clean = ExampleDemo(o);
  o.spikes = 3;
  const Demo spiky = ExampleDemo(o);
  EXPECT_EQ(ExampleDemo(o).q, spiky.q);
  int changed = 0;
  for (size_t i = 0; i < clean.q.size(); ++i)
    if (spiky.q[i] != clean.q[i]) {
      ++changed;
      EXPECT_NEAR(std::abs(spiky.q[i] - clean.q[i]), 0.3, 1e-12) << i;
      EXPECT_GE(i, 7u);                  // never the first row
      EXPECT_LT(i, clean.q.size() - 7);  // nor the last
    }
  EXPECT_EQ(changed, 3);
  o.seed = 2;
  EXPECT_NE(ExampleDemo(o).q, spiky.q);
}

TEST(ExampleDemo, TooFewOrTooManySamplesAreRefused) {
  ExampleDemoOptions o;
  o.rate = 1;
  o.duration = 2;
  EXPECT_THROW(ExampleDemo(o), std::invalid_argument);
  o.rate = 1e6;
  o.duration = 10;
  EXPECT_THROW(ExampleDemo(o), std::invalid_argument);
  o.rate = NAN;
  EXPECT_THROW(ExampleDemo(o), std::invalid_argument);
}

}  // namespace
}  // namespace hndp::trainer
