// The response map (fast path) against the step integrator (oracle).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "alloc_counter.h"
#include "dmp_test_util.h"
#include "hndp/dmp.h"

namespace hndp {
namespace {

using test::DmpProblem;
using test::RandomDmpProblem;
using test::RelErr;

std::vector<float> ToFloat(const std::vector<double>& v) { return {v.begin(), v.end()}; }
std::vector<double> ToDouble(const std::vector<float>& v) { return {v.begin(), v.end()}; }

TEST(DmpResponseMap, MatchesStepIntegratorOnRandomSettings) {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 60; ++trial) {
    const ForcingMode mode = trial % 2 ? ForcingMode::kUnscaled : ForcingMode::kScaled;
    const DmpProblem p = RandomDmpProblem(rng, mode);
    const DmpSettings& s = p.s;
    SCOPED_TRACE(testing::Message()
                 << "trial " << trial << ": dof " << s.dof << " N " << s.n_basis << " T "
                 << s.points << " l " << s.substeps_per_point << " tau " << s.tau);
    const size_t n = static_cast<size_t>(s.points) * s.dof;
    std::vector<double> y(n), dy(n), ddy(n), ry(n), rdy(n), rddy(n);
    DmpIntegrate<double>(s, p.w.data(), p.goal.data(), p.y0.data(), p.dy0.data(), y.data(),
                         dy.data(), ddy.data());
    DmpResponseMap<double> map(s);
    map.Rollout(p.w.data(), p.goal.data(), p.y0.data(), p.dy0.data(), ry.data(), rdy.data(),
                rddy.data());
    EXPECT_LT(RelErr(ry, y), 1e-6);
    EXPECT_LT(RelErr(rdy, dy), 1e-6);
    EXPECT_LT(RelErr(rddy, ddy), 1e-6);

    DmpResponseMap<float> fmap(s);
    const auto w = ToFloat(p.w), g = ToFloat(p.goal), y0 = ToFloat(p.y0), dy0 = ToFloat(p.dy0);
    std::vector<float> fy(n), fdy(n), fddy(n);
    fmap.Rollout(w.data(), g.data(), y0.data(), dy0.data(), fy.data(), fdy.data(), fddy.data());
    EXPECT_LT(RelErr(ToDouble(fy), y), 2e-5);
    EXPECT_LT(RelErr(ToDouble(fdy), dy), 2e-5);
    EXPECT_LT(RelErr(ToDouble(fddy), ddy), 2e-5);

    // Any subset of outputs; the others untouched.
    std::vector<double> only(n, -7.0);
    map.Rollout(p.w.data(), p.goal.data(), p.y0.data(), p.dy0.data(), nullptr, only.data(),
                nullptr);
    EXPECT_EQ(only, rdy);
  }
}

TEST(DmpResponseMap, RejectsBadSettings) {
  DmpSettings s{7, 1, 350};
  try {
    DmpResponseMap<float> map(s);
    FAIL() << "n_basis = 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DMP settings: n_basis must be >= 2 (basis centres c_i use N-1)");
  }
}

// Backward is the exact gradient of L = <a, y> + <b, dy> + <c, ddy>
// (central differences are exact for the bilinear scaled map up to rounding).
TEST(DmpResponseMap, BackwardMatchesFiniteDifferences) {
  std::mt19937 rng(99);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 8; ++trial) {
    const ForcingMode mode = trial % 2 ? ForcingMode::kUnscaled : ForcingMode::kScaled;
    DmpProblem p = RandomDmpProblem(rng, mode);
    const DmpSettings& s = p.s;
    const size_t n = static_cast<size_t>(s.points) * s.dof;
    std::vector<double> a(n), b(n), c(n);
    for (size_t i = 0; i < n; ++i) a[i] = nd(rng), b[i] = nd(rng), c[i] = nd(rng);
    DmpResponseMap<double> map(s);
    std::vector<double> y(n), dy(n), ddy(n);
    auto loss = [&](const DmpProblem& q) {
      map.Rollout(q.w.data(), q.goal.data(), q.y0.data(), q.dy0.data(), y.data(), dy.data(),
                  ddy.data());
      double L = 0;
      for (size_t i = 0; i < n; ++i) L += a[i] * y[i] + b[i] * dy[i] + c[i] * ddy[i];
      return L;
    };
    std::vector<double> gw(p.w.size()), gg(s.dof), gy0(s.dof), gdy0(s.dof);
    map.Backward(a.data(), b.data(), c.data(), p.w.data(), p.goal.data(), p.y0.data(), gw.data(),
                 gg.data(), gy0.data(), gdy0.data());
    auto check = [&](std::vector<double> DmpProblem::*field, const std::vector<double>& grad,
                     const char* name) {
      for (size_t i = 0; i < grad.size(); ++i) {
        DmpProblem q = p;
        const double h = 1e-4 * (1 + std::abs((p.*field)[i]));
        (q.*field)[i] += h;
        const double up = loss(q);
        (q.*field)[i] -= 2 * h;
        const double fd = (up - loss(q)) / (2 * h);
        EXPECT_NEAR(grad[i], fd, 1e-6 * (1 + std::abs(fd))) << name << "[" << i << "]";
      }
    };
    check(&DmpProblem::w, gw, "w");
    check(&DmpProblem::goal, gg, "goal");
    check(&DmpProblem::y0, gy0, "y0");
    check(&DmpProblem::dy0, gdy0, "dy0");
  }
}

TEST(DmpResponseMap, RolloutAndBackwardAllocateNothing) {
  DmpProblem p;
  p.s = DmpSettings{7, 10, 350};
  p.w.assign(70, 30.0), p.goal.assign(7, 0.5), p.y0.assign(7, 0.1), p.dy0.assign(7, 0.0);
  DmpResponseMap<float> fmap(p.s);
  DmpResponseMap<double> dmap(p.s);
  const auto w = ToFloat(p.w), g = ToFloat(p.goal), y0 = ToFloat(p.y0), dy0 = ToFloat(p.dy0);
  std::vector<float> y(350 * 7), dy(350 * 7), ddy(350 * 7), gw(70), gg(7);
  std::vector<double> yd(350 * 7), gwd(70), ggd(7);
  test::AllocationScope scope;
  for (int i = 0; i < 2000; ++i) {
    fmap.Rollout(w.data(), g.data(), y0.data(), dy0.data(), y.data(), dy.data(), ddy.data());
    fmap.Backward(y.data(), dy.data(), ddy.data(), w.data(), g.data(), y0.data(), gw.data(),
                  gg.data());
    dmap.Rollout(p.w.data(), p.goal.data(), p.y0.data(), p.dy0.data(), yd.data(), nullptr, nullptr);
    dmap.Backward(yd.data(), nullptr, nullptr, p.w.data(), p.goal.data(), p.y0.data(), gwd.data(),
                  ggd.data());
  }
  EXPECT_EQ(scope.Count(), 0u);
  EXPECT_TRUE(std::isfinite(gw[0]) && std::isfinite(gwd[0]));
}

}  // namespace
}  // namespace hndp
