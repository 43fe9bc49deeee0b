// Parity with the public NDP reference integrator (tests/data/dmp_golden/*.json,
// float32 rollouts of shikharbahl/neural-dynamic-policies `integrate`).
// Golden row k is the position after k+1 sub-steps: S = substeps points, l = 1.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dmp_test_util.h"
#include "hndp/dmp.h"

#if __has_include(<nlohmann/json.hpp>)
#include <nlohmann/json.hpp>
#define HNDP_HAVE_JSON 1
#endif

namespace hndp {
namespace {

#ifdef HNDP_HAVE_JSON
struct Golden {
  std::string name;
  DmpSettings s;
  std::vector<double> w, goal, y0, dy0, y;
};

std::vector<Golden> LoadGoldens() {
  std::vector<Golden> out;
  const std::filesystem::path dir = std::filesystem::path(HNDP_TEST_DATA_DIR) / "dmp_golden";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f);
    const nlohmann::json j = nlohmann::json::parse(in);
    Golden g;
    g.name = f.filename().string();
    g.s.dof = j.at("dof");
    g.s.n_basis = j.at("n_basis");
    g.s.points = j.at("substeps");
    g.s.substeps_per_point = 1;
    g.s.a_x = j.at("a_x");
    g.s.a_z = j.at("a_z");
    g.s.tau = j.at("tau");
    for (const auto& row : j.at("w"))
      for (double v : row) g.w.push_back(v);
    g.goal = j.at("goal").get<std::vector<double>>();
    g.y0 = j.at("y0").get<std::vector<double>>();
    g.dy0 = j.at("dy0").get<std::vector<double>>();
    for (const auto& row : j.at("y_after_step"))
      for (double v : row) g.y.push_back(v);
    out.push_back(std::move(g));
  }
  return out;
}

double Tolerance(const std::vector<double>& y) {
  double m = 0;
  for (double v : y) m = std::max(m, std::abs(v));
  return 1e-5 * (1 + m);
}

double MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0;
  for (size_t i = 0; i < a.size(); ++i) e = std::max(e, std::abs(a[i] - b[i]));
  return e;
}

TEST(DmpGolden, AllSixFilesArePresent) { EXPECT_EQ(LoadGoldens().size(), 6u); }

TEST(DmpGolden, StepIntegratorAndResponseMapsReproduceTheReference) {
  for (const Golden& g : LoadGoldens()) {
    SCOPED_TRACE(g.name);
    ASSERT_EQ(g.y.size(), static_cast<size_t>(g.s.points) * g.s.dof);
    const double tol = Tolerance(g.y);
    std::vector<double> y(g.y.size());
    DmpIntegrate<double>(g.s, g.w.data(), g.goal.data(), g.y0.data(), g.dy0.data(), y.data(),
                         nullptr, nullptr);
    EXPECT_LT(MaxAbsDiff(y, g.y), tol) << "step integrator";

    DmpResponseMap<double> map(g.s);
    map.Rollout(g.w.data(), g.goal.data(), g.y0.data(), g.dy0.data(), y.data(), nullptr, nullptr);
    EXPECT_LT(MaxAbsDiff(y, g.y), tol) << "response map (double)";

    DmpResponseMap<float> fmap(g.s);
    const std::vector<float> w(g.w.begin(), g.w.end()), goal(g.goal.begin(), g.goal.end()),
        y0(g.y0.begin(), g.y0.end()), dy0(g.dy0.begin(), g.dy0.end());
    std::vector<float> fy(g.y.size());
    fmap.Rollout(w.data(), goal.data(), y0.data(), dy0.data(), fy.data(), nullptr, nullptr);
    EXPECT_LT(MaxAbsDiff(std::vector<double>(fy.begin(), fy.end()), g.y), tol)
        << "response map (float)";
  }
}
#else
TEST(DmpGolden, StepIntegratorAndResponseMapsReproduceTheReference) {
  GTEST_SKIP() << "nlohmann/json.hpp not available: golden JSON files not read";
}
#endif

}  // namespace
}  // namespace hndp
