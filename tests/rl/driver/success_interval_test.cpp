// The Wilson interval against values computed by hand from its formula and
// against the published example (Newcombe 1998, Table I: 81/263 ->
// 0.2553-0.3662), and the context-seeded start states.
#include <gtest/gtest.h>

#include <vector>

#include "hndp/rl/episode_seeding.h"
#include "hndp/rl/success_interval.h"

namespace hndp::rl {
namespace {

TEST(WilsonInterval, MatchesPublishedValues) {
  const SuccessInterval a = WilsonInterval(81, 263);
  EXPECT_NEAR(a.rate, 81.0 / 263, 1e-12);
  EXPECT_NEAR(a.low, 0.2553, 5e-5);
  EXPECT_NEAR(a.high, 0.3662, 5e-5);
  // 0 of 20: the lower end is 0, the upper z^2 / (n + z^2) = 0.1611.
  const SuccessInterval b = WilsonInterval(0, 20);
  EXPECT_EQ(b.low, 0);
  EXPECT_NEAR(b.high, 3.8414588 / (20 + 3.8414588), 1e-7);
  const SuccessInterval c = WilsonInterval(20, 20);
  EXPECT_EQ(c.high, 1);
  EXPECT_NEAR(c.low, 20 / (20 + 3.8414588), 1e-7);
}

TEST(ContextSeededEnv, StartStateIsAFunctionOfSeedAndContext) {
  ContextSeededEnv a("throw", 5), b("throw", 5), other("throw", 6);
  const int n = a.spec().observation_size;
  std::vector<double> oa(n), ob(n), oc(n);
  const std::vector<double> c1 = {0.1}, c2 = {-0.2};
  a.Reset(c1, oa);
  a.Reset(c2, oa);  // a's history differs from b's
  a.Reset(c1, oa);
  b.Reset(c1, ob);
  EXPECT_EQ(oa, ob);
  other.Reset(c1, oc);
  EXPECT_NE(oa[0], oc[0]);  // another seed, another start pose
  b.Reset(c2, ob);
  EXPECT_NE(oa[0], ob[0]);  // another context, another start pose
}

}  // namespace
}  // namespace hndp::rl
