#include "hndp/bridge/hermite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hndp::bridge {
namespace {

TEST(Hermite, PassesThroughKnotsAndStartsAtTheStartState) {
  std::vector<float> q = {1.0f, 2.0f, 4.0f, 4.0f};
  TrajectoryView v{4, 1, 0.02, q.data(), nullptr, nullptr};
  const double start = 0.5;
  HermiteSampler h;
  h.Reset(v, &start);
  double out = 0;
  h.Sample(0.0, &out);
  EXPECT_DOUBLE_EQ(out, 0.5);
  for (int i = 0; i < 4; ++i) {
    h.Sample((i + 1) * 0.02, &out);
    EXPECT_NEAR(out, q[static_cast<size_t>(i)], 1e-6) << i;
  }
  // Midpoint of knots 1 (1.0, tangent (2-0.5)/0.04) and 2 (2.0, tangent (4-1)/0.04):
  // h00=h01=0.5, h10=0.125, h11=-0.125.
  h.Sample(0.03, &out);
  const double expect =
      0.5 * 1.0 + 0.125 * 0.02 * (1.5 / 0.04) + 0.5 * 2.0 - 0.125 * 0.02 * (3.0 / 0.04);
  EXPECT_NEAR(out, expect, 1e-6);
  // Clamped beyond the end: final point, at rest.
  h.Sample(1.0, &out);
  EXPECT_NEAR(out, 4.0, 1e-6);
}

TEST(Hermite, UsesGivenVelocitiesAndIsC1) {
  std::vector<float> q(100), v(100);
  for (int i = 0; i < 100; ++i) {
    const double t = (i + 1) * 0.02;
    q[static_cast<size_t>(i)] = static_cast<float>(std::sin(t));
    v[static_cast<size_t>(i)] = static_cast<float>(std::cos(t));
  }
  TrajectoryView view{100, 1, 0.02, q.data(), v.data(), nullptr};
  const double start = 0.0;
  HermiteSampler h;
  h.Reset(view, &start);
  // Interior: cubic Hermite with exact tangents is O(h^4) accurate.
  for (double t = 0.5; t < 1.9; t += 0.0037) {
    double out;
    h.Sample(t, &out);
    EXPECT_NEAR(out, std::sin(t), 2e-6) << t;
  }
  EXPECT_EQ(h.KnotsNeeded(0.5), 26);
}

}  // namespace
}  // namespace hndp::bridge
