// The trajectory heads: NDP layer against the step-by-step DMP integrator and
// finite differences through the response map; vanilla head and time basis.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "gradient_check.h"
#include "hndp/dmp.h"
#include "hndp/trainer/nn/ndp_head.h"
#include "hndp/trainer/nn/vanilla_head.h"

namespace hndp::trainer::nn {
namespace {

using test::Dot;
using test::GradientError;
using test::RandomVector;
using test::SomeIndices;

DmpSettings Settings(ForcingMode mode) {
  DmpSettings s;
  s.dof = 3;
  s.n_basis = 6;
  s.points = 40;
  s.substeps_per_point = 2;
  s.forcing = mode;
  return s;
}

class NdpHeadModes : public ::testing::TestWithParam<ForcingMode> {};

TEST_P(NdpHeadModes, ForwardDecodesGoalsAndWeightsLikeTheIntegrator) {
  const DmpSettings s = Settings(GetParam());
  const std::vector<float> gs{0.5f, 1.0f, 2.0f}, ws{30.0f, 10.0f, 5.0f};
  const double period = 0.02;  // k = tau / (T * period) = 1.25
  NdpHead<double> head(s, period, gs, ws);
  const double k = DmpTimeScale(s, period);
  EXPECT_DOUBLE_EQ(head.time_scale(), k);
  std::mt19937_64 rng(7);
  const auto o = RandomVector(head.input_size(), rng);
  const auto q = RandomVector(3, rng), dq = RandomVector(3, rng, -0.2, 0.2);
  auto work = head.MakeWorkspace();
  std::vector<double> y(s.points * 3), dy(y.size()), ddy(y.size());
  head.Forward(o.data(), q.data(), dq.data(), work, y.data(), dy.data(), ddy.data());

  std::vector<double> goal(3), w(3 * s.n_basis);
  for (int d = 0; d < 3; ++d) {
    goal[d] = q[d] + gs[d] * o[d * (s.n_basis + 1)];
    for (int i = 0; i < s.n_basis; ++i)
      w[d * s.n_basis + i] = ws[d] * o[d * (s.n_basis + 1) + 1 + i];
  }
  // The runtime's convention: dq is physical, the DMP starts at dy0 = dq / k.
  std::vector<double> dy0(3);
  for (int d = 0; d < 3; ++d) dy0[d] = dq[d] / k;
  std::vector<double> yr(y.size()), dyr(y.size()), ddyr(y.size());
  DmpIntegrate<double>(s, w.data(), goal.data(), q.data(), dy0.data(), yr.data(), dyr.data(),
                       ddyr.data());
  for (size_t i = 0; i < y.size(); ++i) {
    ASSERT_NEAR(y[i], yr[i], 1e-9 * (1 + std::abs(yr[i]))) << i;
    ASSERT_NEAR(dy[i], k * dyr[i], 1e-8 * (1 + std::abs(dyr[i]))) << i;
    ASSERT_NEAR(ddy[i], k * k * ddyr[i], 1e-7 * (1 + std::abs(ddyr[i]))) << i;
  }
}

TEST_P(NdpHeadModes, GradientThroughTheDmpMatchesFiniteDifferences) {
  const DmpSettings s = Settings(GetParam());
  NdpHead<double> head(s, 0.03, {0.5f, 1.0f, 2.0f}, {30.0f, 10.0f, 5.0f});
  std::mt19937_64 rng(8);
  auto o = RandomVector(head.input_size(), rng);
  const auto q = RandomVector(3, rng), dq = RandomVector(3, rng, -0.2, 0.2);
  const size_t n = size_t(s.points) * 3;
  const auto ry = RandomVector(n, rng), rdy = RandomVector(n, rng), rddy = RandomVector(n, rng);
  auto work = head.MakeWorkspace();
  std::vector<double> y(n), dy(n), ddy(n), dout(o.size());
  // L = ry.y + 0.1 rdy.dy + 0.01 rddy.ddy: exercises all three output blocks.
  auto loss = [&] {
    head.Forward(o.data(), q.data(), dq.data(), work, y.data(), dy.data(), ddy.data());
    return Dot(ry, y) + 0.1 * Dot(rdy, dy) + 0.01 * Dot(rddy, ddy);
  };
  loss();
  std::vector<double> gdy(n), gddy(n);
  for (size_t i = 0; i < n; ++i) gdy[i] = 0.1 * rdy[i], gddy[i] = 0.01 * rddy[i];
  head.Backward(ry.data(), gdy.data(), gddy.data(), q.data(), work, dout.data());
  EXPECT_LT(GradientError(o, dout, loss, SomeIndices(o.size(), 100, rng)), 1e-7);
  // Positions only.
  auto loss_y = [&] {
    head.Forward(o.data(), q.data(), dq.data(), work, y.data(), nullptr, nullptr);
    return Dot(ry, y);
  };
  loss_y();
  head.Backward(ry.data(), nullptr, nullptr, q.data(), work, dout.data());
  EXPECT_LT(GradientError(o, dout, loss_y, SomeIndices(o.size(), 100, rng)), 1e-7);
}

INSTANTIATE_TEST_SUITE_P(Forcing, NdpHeadModes,
                         ::testing::Values(ForcingMode::kScaled, ForcingMode::kUnscaled));

TEST(NdpHead, RestingAtZeroOutputsStaysAtTheStart) {
  // goal_raw = 0 and w = 0: g = y0, no forcing -> the DMP holds y0.
  const DmpSettings s = Settings(ForcingMode::kUnscaled);
  NdpHead<float> head(s, 0.02, {1, 1, 1}, {10, 10, 10});
  std::vector<float> o(head.input_size(), 0.0f), q{0.1f, -0.4f, 1.2f}, y(s.points * 3);
  auto work = head.MakeWorkspace();
  head.Forward(o.data(), q.data(), nullptr, work, y.data(), nullptr, nullptr);
  for (int t = 0; t < s.points; ++t)
    for (int d = 0; d < 3; ++d) ASSERT_FLOAT_EQ(y[t * 3 + d], q[d]);
}

TEST(NdpHead, RejectsScalesOfTheWrongLength) {
  EXPECT_THROW(NdpHead<float>(Settings(ForcingMode::kScaled), 0.02, {1, 1}, {1, 1, 1}),
               std::invalid_argument);
}

TEST(VanillaHead, TimeBasis) {
  const auto id = HatTimeBasis(5, 5);
  for (int t = 0; t < 5; ++t)
    for (int k = 0; k < 5; ++k) EXPECT_EQ(id[t * 5 + k], t == k ? 1.0f : 0.0f);
  const auto b = HatTimeBasis(11, 3);  // knots at 0, 5, 10
  for (int t = 0; t < 11; ++t) {
    float sum = 0;
    for (int k = 0; k < 3; ++k) sum += b[t * 3 + k];
    EXPECT_NEAR(sum, 1.0f, 1e-6f);
  }
  EXPECT_FLOAT_EQ(b[5 * 3 + 1], 1.0f);
  EXPECT_FLOAT_EQ(b[2 * 3 + 0], 0.6f);
  EXPECT_THROW(HatTimeBasis(4, 5), std::invalid_argument);
}

TEST(VanillaHead, ForwardAndGradient) {
  const int dof = 2, points = 12, knots = 4;
  VanillaHead<double> head(dof, points, knots, HatTimeBasis(points, knots), {0.5f, 2.0f});
  std::mt19937_64 rng(9);
  auto o = RandomVector(head.input_size(), rng);
  const auto q = RandomVector(dof, rng), r = RandomVector(points * dof, rng);
  std::vector<double> y(points * dof), dout(o.size());
  head.Forward(o.data(), q.data(), y.data());
  // At a knot the trajectory is q + scale * that knot's output.
  EXPECT_NEAR(y[0 * dof + 1], q[1] + 2.0 * o[0 * dof + 1], 1e-12);
  EXPECT_NEAR(y[(points - 1) * dof + 0], q[0] + 0.5 * o[(knots - 1) * dof + 0], 1e-12);
  auto loss = [&] {
    head.Forward(o.data(), q.data(), y.data());
    return Dot(r, y);
  };
  head.Backward(r.data(), dout.data());
  EXPECT_LT(GradientError(o, dout, loss, SomeIndices(o.size(), 100, rng)), 1e-8);
}

}  // namespace
}  // namespace hndp::trainer::nn
