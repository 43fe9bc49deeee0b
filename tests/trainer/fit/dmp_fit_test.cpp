// Ceres local DMP fits: recovery, the scaled-mode limitation, robustness,
// Jacobians, bounds and coupling.
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "hndp/dmp.h"
#include "hndp/trainer/dmp_fit.h"

namespace hndp::trainer {
namespace {

struct Truth {
  DmpSettings s;
  std::vector<double> w, goal, y0, dy0, y;
};

Truth KnownDmp(int dof, int N, int T, ForcingMode mode, unsigned seed, bool with_dy0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Truth t;
  t.s = DmpSettings{dof, N, T};
  t.s.forcing = mode;
  for (int d = 0; d < dof; ++d) {
    t.y0.push_back(u(rng));
    t.goal.push_back(t.y0.back() + 0.8 * u(rng));
    t.dy0.push_back(with_dy0 ? 0.3 * u(rng) : 0.0);
    for (int i = 0; i < N; ++i) t.w.push_back((mode == ForcingMode::kScaled ? 60 : 40) * u(rng));
  }
  t.y.resize(static_cast<size_t>(T) * dof);
  DmpIntegrate<double>(t.s, t.w.data(), t.goal.data(), t.y0.data(), t.dy0.data(), t.y.data(),
                       nullptr, nullptr);
  return t;
}

double Rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / a.size());
}

TEST(DmpFit, RecoversAKnownDmp) {
  for (ForcingMode mode : {ForcingMode::kScaled, ForcingMode::kUnscaled}) {
    const Truth t = KnownDmp(3, 8, 200, mode, 42, true);
    DmpFitOptions o;
    o.settings = t.s;
    const DmpFitResult r = FitDmp(t.y, t.y0, t.dy0, o);
    for (int d = 0; d < 3; ++d) EXPECT_LT(r.rmse[d], 1e-6) << "joint " << d;
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(r.params.goal[d], t.goal[d], 1e-3);
    EXPECT_TRUE(r.converged) << r.brief_report;
  }
}

// The same through the demo path: a CSV-like demo whose first row is y0 at
// t = 0 and whose row j is point j (so resampling to T = rows - 1 is exact).
TEST(DmpFit, RecoversAKnownDmpFromADemoSampledAtThePoints) {
  const Truth t = KnownDmp(7, 10, 350, ForcingMode::kScaled, 7, false);
  Demo demo;
  demo.source = "known.csv";
  for (int d = 0; d < 7; ++d) demo.joints.push_back(std::to_string(d + 1).insert(0, "j"));
  demo.t.push_back(0);
  demo.q = t.y0;
  for (int j = 0; j < 350; ++j) {
    demo.t.push_back((j + 1) * 0.02);
    for (int d = 0; d < 7; ++d) demo.q.push_back(t.y[j * 7 + d]);
  }
  DmpFitOptions o;
  o.settings = DmpSettings{7, 10, 350};
  const DmpFitResult r = FitDmpToDemo(demo, o);
  for (int d = 0; d < 7; ++d) EXPECT_LT(r.rmse[d], 1e-6) << "joint " << d;
  EXPECT_LT(Rms(r.fitted, t.y), 1e-6);
}

// A 7-DoF demo where joint j3 goes out and comes back to its start angle.
Demo OutAndBackDemo() {
  Demo demo;
  demo.source = "out_and_back.csv";
  const double home[7] = {0, -0.785, 0, -2.356, 0, 1.571, 0.785};
  const double move[7] = {0.6, 0.35, 0.0, 0.5, -0.2, -0.3, 0.4};
  const double bump[7] = {0.15, -0.2, 0.45, 0.25, -0.35, 0.2, 0.0};
  for (int d = 0; d < 7; ++d) demo.joints.push_back(std::to_string(d + 1).insert(0, "j"));
  for (int i = 0; i <= 400; ++i) {
    const double u = i / 400.0, mj = u * u * u * (10 - 15 * u + 6 * u * u);
    const double b = std::pow(std::sin(M_PI * u), 2) * std::sin(1.5 * M_PI * u + 0.3);
    demo.t.push_back(i * 0.01);
    for (int d = 0; d < 7; ++d) demo.q.push_back(home[d] + move[d] * mj + bump[d] * b);
  }
  return demo;
}

double MaxAbsWeight(const DmpFitResult& r, int d) {
  const int N = r.params.settings.n_basis;
  double m = 0;
  for (int i = 0; i < N; ++i) m = std::max(m, std::abs(r.params.w[d * N + i]));
  return m;
}

// The scaled-mode limitation (docs/DMP.md): the forcing is multiplied by
// (g - y0), so for a joint that ends where it started the shape costs weights
// ~ 1/|g - y0|, and with the goal where the motion ends there is no shape at all.
TEST(DmpFit, StartEqualsGoalJointFitsInUnscaledModeButNotInScaled) {
  const Demo demo = OutAndBackDemo();
  const int j3 = 2, last = demo.rows() - 1;
  ASSERT_NEAR(demo.at(0, j3), demo.at(last, j3), 1e-12);
  DmpFitOptions o;
  o.settings = DmpSettings{7, 10, 100};
  o.settings.forcing = ForcingMode::kUnscaled;
  const DmpFitResult un = FitDmpToDemo(demo, o);
  for (int d = 0; d < 7; ++d) EXPECT_LT(un.rmse[d], 1e-3) << "unscaled joint " << d;

  auto goal_near_end = [&](double tol) {
    GoalBounds b;
    for (int d = 0; d < 7; ++d) {
      b.q_min.push_back(demo.at(last, d) - tol);
      b.q_max.push_back(demo.at(last, d) + tol);
    }
    return b;
  };
  o.settings.forcing = ForcingMode::kScaled;
  o.bounds = goal_near_end(1e-6);  // the goal is where the motion ends
  const DmpFitResult pinned = FitDmpToDemo(demo, o);
  EXPECT_GT(pinned.rmse[j3], 0.05) << "scaled j3 with g = y0 has no shape";
  // Each joint is its own problem, so the stuck joint does not stall the rest.
  for (int d = 0; d < 7; ++d) {
    if (d == j3) continue;
    EXPECT_LT(pinned.rmse[d], 1e-3) << "joint " << d << " moves and fits";
  }

  o.bounds = goal_near_end(0.05);  // |g - y0| <= 0.05 rad
  const DmpFitResult near = FitDmpToDemo(demo, o);
  EXPECT_LT(near.rmse[j3], 1e-3);
  EXPECT_GT(MaxAbsWeight(near, j3), 20 * MaxAbsWeight(un, j3)) << "weights blow up as 1/|g-y0|";
}

// Each DoF is reported: the brief report is the joint that fits worst.
TEST(DmpFit, ReportsEveryJointAndNamesTheWorst) {
  Truth t = KnownDmp(3, 8, 200, ForcingMode::kUnscaled, 7, false);
  for (int k = 0; k < 200; ++k) t.y[k * 3 + 1] += (k % 2 ? 0.01 : -0.01);  // joint 1 is noisy
  DmpFitOptions o;
  o.settings = t.s;
  const DmpFitResult r = FitDmp(t.y, t.y0, t.dy0, o);
  EXPECT_TRUE(r.converged) << r.full_report;
  EXPECT_EQ(r.worst_dof, 1) << r.brief_report;
  EXPECT_NE(r.brief_report.find("CONVERGENCE"), std::string::npos) << r.brief_report;
  size_t at = 0;
  for (int d = 0; d < 3; ++d) {
    at = r.full_report.find("joint " + std::to_string(d) + ":\n", at);
    ASSERT_NE(at, std::string::npos) << "joint " << d << " missing from the full report";
  }
}

TEST(DmpFit, IsolatedSpikesBarelyMoveARobustFit) {
  const Truth t = KnownDmp(2, 10, 300, ForcingMode::kUnscaled, 3, false);
  std::vector<double> spiky = t.y;
  for (int k : {40, 90, 150, 151, 220, 280}) spiky[k * 2 + (k % 2)] += (k % 3 ? 0.3 : -0.3);
  DmpFitOptions o;
  o.settings = t.s;
  const DmpFitResult plain = FitDmp(spiky, t.y0, t.dy0, o);
  o.loss = ParseRobustLoss("huber:0.01");
  const DmpFitResult huber = FitDmp(spiky, t.y0, t.dy0, o);
  o.loss = ParseRobustLoss("cauchy:0.01");
  const DmpFitResult cauchy = FitDmp(spiky, t.y0, t.dy0, o);
  const double e_plain = Rms(plain.fitted, t.y), e_huber = Rms(huber.fitted, t.y),
               e_cauchy = Rms(cauchy.fitted, t.y);
  EXPECT_GT(e_plain, 5e-3);
  EXPECT_LT(e_huber, e_plain / 5);
  EXPECT_LT(e_cauchy, 1e-3);
  EXPECT_LT(e_cauchy, e_plain / 20);
}

TEST(DmpFit, GoalStaysInsideJointLimits) {
  const Truth t = KnownDmp(2, 6, 100, ForcingMode::kUnscaled, 9, false);
  DmpFitOptions o;
  o.settings = t.s;
  o.bounds.q_min = {t.goal[0] + 0.1, -10};
  o.bounds.q_max = {t.goal[0] + 0.5, 10};
  const DmpFitResult r = FitDmp(t.y, t.y0, t.dy0, o);
  EXPECT_NEAR(r.params.goal[0], t.goal[0] + 0.1, 1e-9);
  EXPECT_NEAR(r.params.goal[1], t.goal[1], 1e-4);
}

// Eq. 5: the coupling term pulls the local fit toward the global trajectory.
TEST(DmpFit, CouplingPullsTowardTheGlobalTrajectory) {
  const Truth demo = KnownDmp(1, 8, 150, ForcingMode::kUnscaled, 5, false);
  std::vector<double> global = demo.y;
  for (size_t j = 0; j < global.size(); ++j) global[j] += 0.2 * std::sin(j * 0.05);
  DmpFitOptions o;
  o.settings = demo.s;
  const DmpFitResult alone = FitDmp(demo.y, demo.y0, demo.dy0, o);
  o.couple = global;
  o.couple_weight = 0.1;
  const DmpFitResult weak = FitDmp(demo.y, demo.y0, demo.dy0, o);
  o.couple_weight = 10;
  const DmpFitResult strong = FitDmp(demo.y, demo.y0, demo.dy0, o);
  const double a = Rms(alone.fitted, global), b = Rms(weak.fitted, global),
               c = Rms(strong.fitted, global);
  EXPECT_LT(b, a);
  EXPECT_LT(c, b);
  // Weighted least squares: with weight 0.1 the optimum is ~1/1.1 of the way.
  EXPECT_NEAR(Rms(weak.fitted, demo.y) / Rms(global, demo.y), 0.1 / 1.1, 0.02);
}

// The analytic Jacobian of the fit residual against central differences and
// against ceres::Jet through the templated step integrator.
TEST(DmpFit, ResidualJacobiansMatchFiniteDifferencesAndAutodiff) {
  using Jet = ceres::Jet<double, 9>;  // w (8) + g
  for (ForcingMode mode : {ForcingMode::kScaled, ForcingMode::kUnscaled}) {
    const Truth t = KnownDmp(1, 8, 120, mode, 17, true);
    const DmpResponseMap<double> map(t.s);
    std::vector<Jet> wj(8), yj(120);
    for (int i = 0; i < 8; ++i) wj[i] = Jet(t.w[i], i);
    const Jet gj(t.goal[0], 8), y0j(t.y0[0]), dy0j(t.dy0[0]);
    DmpIntegrate<Jet>(t.s, wj.data(), &gj, &y0j, &dy0j, yj.data(), nullptr, nullptr);
    for (int pt : {0, 17, 60, 119}) {
      const double target = 0.3, scale = 0.7;
      std::unique_ptr<ceres::CostFunction> cost(
          NewDmpPointCost(&map, pt, target, t.y0[0], t.dy0[0], scale));
      std::vector<double> w = t.w;
      double g = t.goal[0], r = 0, jw[8], jg = 0;
      const double* params[2] = {w.data(), &g};
      double* jac[2] = {jw, &jg};
      ASSERT_TRUE(cost->Evaluate(params, &r, jac));
      EXPECT_NEAR(r, scale * (yj[pt].a - target), 1e-10);
      auto eval = [&]() {
        double v = 0;
        cost->Evaluate(params, &v, nullptr);
        return v;
      };
      for (int i = 0; i < 8; ++i) {
        const double h = 1e-5 * (1 + std::abs(w[i]));
        w[i] += h;
        const double up = eval();
        w[i] -= 2 * h;
        const double down = eval();
        w[i] += h;
        EXPECT_NEAR(jw[i], (up - down) / (2 * h), 1e-7 * (1 + std::abs(jw[i]))) << "w" << i;
        EXPECT_NEAR(jw[i], scale * yj[pt].v[i], 1e-9 * (1 + std::abs(jw[i]))) << "w" << i;
      }
      const double h = 1e-6;
      g += h;
      const double up = eval();
      g -= 2 * h;
      const double down = eval();
      g += h;
      EXPECT_NEAR(jg, (up - down) / (2 * h), 1e-6 * (1 + std::abs(jg)));
      EXPECT_NEAR(jg, scale * yj[pt].v[8], 1e-9 * (1 + std::abs(jg)));
    }
  }
}

TEST(DmpFit, RobustLossSpecErrors) {
  EXPECT_EQ(ParseRobustLoss("none").kind, RobustLossKind::kNone);
  const RobustLoss h = ParseRobustLoss("huber:0.05");
  EXPECT_EQ(h.kind, RobustLossKind::kHuber);
  EXPECT_DOUBLE_EQ(h.scale, 0.05);
  EXPECT_EQ(ParseRobustLoss("cauchy:2").kind, RobustLossKind::kCauchy);
  for (const char* bad : {"huber", "huber:", "huber:-1", "huber:x", "tukey:0.1", "cauchy:0"}) {
    EXPECT_THROW(ParseRobustLoss(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace hndp::trainer
