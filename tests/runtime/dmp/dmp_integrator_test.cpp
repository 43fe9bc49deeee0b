// The step integrator (the oracle) against DMP facts that do not need a reference.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "dmp_test_util.h"
#include "hndp/dmp.h"

namespace hndp {
namespace {

using test::DmpProblem;
using test::RandomDmpProblem;

struct Out {
  std::vector<double> y, dy, ddy;
};

Out Integrate(const DmpSettings& s, const DmpProblem& p) {
  Out o;
  const size_t n = static_cast<size_t>(s.points) * s.dof;
  o.y.resize(n);
  o.dy.resize(n);
  o.ddy.resize(n);
  DmpIntegrate<double>(s, p.w.data(), p.goal.data(), p.y0.data(), p.dy0.data(), o.y.data(),
                       o.dy.data(), o.ddy.data());
  return o;
}

TEST(DmpSettings, RejectsBadSettingsWithAReason) {
  DmpSettings s{2, 5, 100};
  EXPECT_EQ(DmpSettingsError(s), nullptr);
  auto expect = [](DmpSettings b, const char* word) {
    const char* e = DmpSettingsError(b);
    ASSERT_NE(e, nullptr);
    EXPECT_NE(std::string(e).find(word), std::string::npos) << e;
  };
  DmpSettings b = s;
  b.n_basis = 1;
  expect(b, "n_basis must be >= 2");
  b = s, b.dof = 0;
  expect(b, "dof");
  b = s, b.points = 0;
  expect(b, "points");
  b = s, b.substeps_per_point = 0;
  expect(b, "substeps_per_point");
  b = s, b.tau = 0;
  expect(b, "tau");
  b = s, b.a_z = NAN;
  expect(b, "a_z");
  b = s, b.a_x = -1;
  expect(b, "a_x");
  b = s, b.n_basis = 1;
  double w[2] = {0, 0}, g[2] = {1, 1}, y0[2] = {0, 0}, dy0[2] = {0, 0}, y[200];
  EXPECT_THROW(DmpIntegrate<double>(b, w, g, y0, dy0, y, nullptr, nullptr), std::invalid_argument);
}

// Unforced: Euler converges to the critically damped spring
// y(t) = g + (y0 - g)(1 + a_z t / (2 tau)) exp(-a_z t / (2 tau)).
TEST(DmpIntegrate, UnforcedMatchesCriticallyDampedSpring) {
  DmpSettings s{1, 4, 200, 50};  // S = 10000 sub-steps
  s.tau = 1.5;
  const double w[4] = {0, 0, 0, 0}, g = 0.7, y0 = -0.3, dy0 = 0;
  std::vector<double> y(200);
  DmpIntegrate<double>(s, w, &g, &y0, &dy0, y.data(), nullptr, nullptr);
  for (int j = 0; j < 200; ++j) {
    const double t = (j + 1) * s.tau / 200, a = s.a_z * t / (2 * s.tau);
    const double exact = g + (y0 - g) * (1 + a) * std::exp(-a);
    EXPECT_NEAR(y[j], exact, 2e-3) << "point " << j + 1;
  }
}

// T points with l sub-steps are every l-th point of a T*l-point, l=1 rollout.
TEST(DmpIntegrate, SubstepsPerPointSamplesTheFinerRollout) {
  std::mt19937 rng(7);
  for (ForcingMode m : {ForcingMode::kScaled, ForcingMode::kUnscaled}) {
    DmpProblem p = RandomDmpProblem(rng, m);
    p.s.substeps_per_point = 3;
    DmpSettings fine = p.s;
    fine.points = p.s.points * 3;
    fine.substeps_per_point = 1;
    const Out a = Integrate(p.s, p), b = Integrate(fine, p);
    for (int j = 0; j < p.s.points; ++j)
      for (int d = 0; d < p.s.dof; ++d) {
        const size_t i = j * p.s.dof + d, k = (3 * j + 2) * p.s.dof + d;
        EXPECT_EQ(a.y[i], b.y[k]);
        EXPECT_EQ(a.dy[i], b.dy[k]);
        EXPECT_EQ(a.ddy[i], b.ddy[k]);
      }
  }
}

// Velocity and acceleration are at the instant of the point: with l = 1,
// y_{j+1} = y_j + dy_j dt exactly; without forcing also dy_{j+1} = dy_j + ddy_j dt.
TEST(DmpIntegrate, DerivativesRefertoThePointsInstant) {
  std::mt19937 rng(11);
  DmpProblem p = RandomDmpProblem(rng, ForcingMode::kUnscaled);
  p.s.substeps_per_point = 1;
  p.s.points = 150;
  const double dt = p.s.tau / p.s.points;
  const int D = p.s.dof;
  Out o = Integrate(p.s, p);
  for (int j = 0; j + 1 < p.s.points; ++j)
    for (int d = 0; d < D; ++d)
      EXPECT_NEAR(o.y[(j + 1) * D + d], o.y[j * D + d] + o.dy[j * D + d] * dt, 1e-12);
  std::fill(p.w.begin(), p.w.end(), 0.0);
  o = Integrate(p.s, p);
  for (int j = 0; j + 1 < p.s.points; ++j)
    for (int d = 0; d < D; ++d)
      EXPECT_NEAR(o.dy[(j + 1) * D + d], o.dy[j * D + d] + o.ddy[j * D + d] * dt, 1e-10);
}

// The scaled limitation: a joint with g == y0 cannot move in kScaled mode,
// while kUnscaled still draws the shape.
TEST(DmpIntegrate, ScaledModeCannotShapeAJointThatReturnsToItsStart) {
  DmpSettings s{1, 6, 100};
  const double w[6] = {300, -200, 150, 400, -100, 50}, g = 0.4, y0 = 0.4, dy0 = 0;
  std::vector<double> y(100);
  DmpIntegrate<double>(s, w, &g, &y0, &dy0, y.data(), nullptr, nullptr);
  for (double v : y) EXPECT_EQ(v, 0.4);
  s.forcing = ForcingMode::kUnscaled;
  DmpIntegrate<double>(s, w, &g, &y0, &dy0, y.data(), nullptr, nullptr);
  double excursion = 0;
  for (double v : y) excursion = std::max(excursion, std::abs(v - 0.4));
  EXPECT_GT(excursion, 0.1);
}

// tau stretches DMP time: dy is dy/dt, so a rollout with tau = 2 has half the
// velocity of the same rollout with tau = 1 at the same point index.
TEST(DmpIntegrate, VelocityIsDerivativeInDmpTime) {
  std::mt19937 rng(5);
  DmpProblem p = RandomDmpProblem(rng, ForcingMode::kScaled);
  std::fill(p.dy0.begin(), p.dy0.end(), 0.0);
  p.s.tau = 1;
  const Out a = Integrate(p.s, p);
  p.s.tau = 2;
  const Out b = Integrate(p.s, p);
  for (size_t i = 0; i < a.y.size(); ++i) {
    EXPECT_NEAR(a.y[i], b.y[i], 1e-9 * (1 + std::abs(a.y[i])));
    EXPECT_NEAR(a.dy[i], 2 * b.dy[i], 1e-9 * (1 + std::abs(a.dy[i])));
    EXPECT_NEAR(a.ddy[i], 4 * b.ddy[i], 1e-9 * (1 + std::abs(a.ddy[i])));
  }
}

}  // namespace
}  // namespace hndp
