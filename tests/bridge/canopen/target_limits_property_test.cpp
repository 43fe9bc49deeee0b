// Property: no RPDO frame on the bus ever carries a target outside the joint
// limits, nor a step between consecutive targets above the velocity limit —
// over 10^4 randomized trajectories (smooth, out of range, jumping, NaN/Inf),
// through the real master cycle and bus, each frame decoded back to radians.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sim_rig.h"
#include "sniffer.h"

namespace hndp::bridge::test {
namespace {

struct RpdoChecker final : BusNode {
  RpdoChecker(InProcBus& bus, const BusConfig& c, const std::vector<JointLimits>& l, double period)
      : cfg(c), limits(l), period(period) {
    bus.Attach(this);
    for (int j = 0; j < c.joints; ++j) last[j] = std::numeric_limits<double>::quiet_NaN();
  }
  void OnTime(int64_t) override {}
  void OnFrame(const CanFrame& f, int64_t) override {
    if ((f.id & 0x780) != 0x200) return;
    const int node = static_cast<int>(f.id & 0x7F);
    int j = -1;
    for (int k = 0; k < cfg.joints; ++k)
      if (cfg.joint[k].node_id == node) j = k;
    ASSERT_GE(j, 0);
    ASSERT_EQ(f.len, 6);
    const double q = CountsToRad(cfg.joint[j], static_cast<int32_t>(GetU32(f.data)));
    ++frames;
    if (q < limits[j].q_min || q > limits[j].q_max) ++position_violations;
    if (!std::isnan(last[j]) && std::fabs(q - last[j]) > limits[j].v_max * period * (1 + 1e-12))
      ++velocity_violations;
    last[j] = q;
  }
  BusConfig cfg;
  std::vector<JointLimits> limits;
  double period;
  double last[kMaxNodes];
  uint64_t frames = 0, position_violations = 0, velocity_violations = 0;
};

TEST(TargetLimitsProperty, NoFrameEverCarriesATargetOutsideTheLimits) {
  std::mt19937_64 rng(20260612);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<JointLimits> lim = PandaLimits();
  int trajectories = 0;
  uint64_t frames = 0;
  // 10 bus layouts (random resolution, offset, direction) x 1000 trajectories.
  for (int layout = 0; layout < 10; ++layout) {
    BusConfig cfg = PandaConfig();
    cfg.following_error_rad =
        10.0;  // the drives may lag behind clamped jumps: not the subject here
    for (int j = 0; j < 7; ++j) {
      cfg.joint[j].counts_per_rad = std::pow(10.0, 2.0 + 4.0 * u(rng));  // 1e2 .. 1e6 counts/rad
      cfg.joint[j].offset_counts = static_cast<int32_t>((u(rng) - 0.5) * 2e6);
      cfg.joint[j].direction = u(rng) < 0.5 ? -1 : 1;
    }
    const double rate = layout % 2 ? 50.0 : 250.0;
    Rig rig(rate, cfg);
    RpdoChecker check(rig.bus, cfg, lim, 1.0 / rate);
    ASSERT_TRUE(rig.master->BringUp()) << rig.master->fault().message;
    double q[7];
    for (int t = 0; t < 1000; ++t, ++trajectories) {
      const int kind = static_cast<int>(u(rng) * 4);
      const int len = 2 + static_cast<int>(u(rng) * 10);
      double a[7], b[7];
      for (int j = 0; j < 7; ++j) {
        const double span = lim[j].q_max - lim[j].q_min;
        a[j] = lim[j].q_min - 0.5 + (span + 1.0) * u(rng);  // may lie outside
        b[j] = lim[j].q_min - 0.5 + (span + 1.0) * u(rng);
      }
      for (int k = 0; k < len; ++k) {
        const double s = static_cast<double>(k) / (len - 1);
        for (int j = 0; j < 7; ++j) {
          switch (kind) {
            case 0:
              q[j] = a[j] + (b[j] - a[j]) * s;
              break;  // ramp (often too fast)
            case 1:
              q[j] = (k % 2) ? a[j] : b[j];
              break;  // bang-bang jumps
            case 2:
              q[j] = a[j] + 0.01 * std::sin(40.0 * s + j);
              break;    // small wiggle
            default: {  // garbage
              const double r = u(rng);
              q[j] = r < 0.1   ? std::numeric_limits<double>::quiet_NaN()
                     : r < 0.2 ? (u(rng) < 0.5 ? -1 : 1) * std::numeric_limits<double>::infinity()
                     : r < 0.3 ? (u(rng) - 0.5) * 1e12
                               : a[j];
            }
          }
        }
        ASSERT_TRUE(rig.master->Cycle(q)) << rig.master->fault().message;
      }
    }
    EXPECT_EQ(check.position_violations, 0u) << "layout " << layout;
    EXPECT_EQ(check.velocity_violations, 0u) << "layout " << layout;
    EXPECT_GT(rig.master->clamped_targets(), 0u);  // the generator did hit the limits
    frames += check.frames;
  }
  EXPECT_EQ(trajectories, 10000);
  EXPECT_GT(frames, 10000u * 7u * 2u);
}

TEST(TargetGuard, BoundsAreInsideTheLimitsAfterRounding) {
  JointMapping m;
  m.counts_per_rad = 1000.0;
  m.offset_counts = 17;
  m.direction = -1;
  JointLimits l{-1.0004, 2.0006, 1.0, 10, 100};
  TargetGuard g;
  g.Configure(m, l, 0.01);
  // counts = 17 - 1000 q: q_max -> -1983.6 => lo = -1983; q_min -> 1017.4 => hi = 1017.
  EXPECT_EQ(g.min_counts(), -1983);
  EXPECT_EQ(g.max_counts(), 1017);
  EXPECT_EQ(g.max_step(), 10);
  EXPECT_TRUE(g.Reset(17));
  bool clamped = false;
  EXPECT_EQ(g.Next(0.005, &clamped), 12);  // 17 - 5
  EXPECT_FALSE(clamped);
  EXPECT_EQ(g.Next(1.0, &clamped), 2);  // wants -983: limited to 10 counts per step
  EXPECT_TRUE(clamped);
  EXPECT_EQ(g.Next(std::numeric_limits<double>::quiet_NaN(), &clamped), 2);  // holds
  EXPECT_TRUE(clamped);
  EXPECT_FALSE(g.Reset(5000));  // measured outside the limits
}

}  // namespace
}  // namespace hndp::bridge::test
