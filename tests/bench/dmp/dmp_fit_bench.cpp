// One region's local fit: a 7-DoF, 7 s demo resampled to 350 points, N = 10.
#include <benchmark/benchmark.h>

#include <cmath>

#include "hndp/trainer/dmp_fit.h"

namespace {

hndp::trainer::Demo RegionDemo() {
  hndp::trainer::Demo demo;
  demo.source = "bench";
  for (int d = 0; d < 7; ++d) demo.joints.push_back(std::to_string(d + 1).insert(0, "j"));
  for (int i = 0; i <= 700; ++i) {
    const double u = i / 700.0, mj = u * u * u * (10 - 15 * u + 6 * u * u);
    demo.t.push_back(i * 0.01);
    for (int d = 0; d < 7; ++d)
      demo.q.push_back(0.1 * d + (0.3 + 0.05 * d) * mj + 0.2 * std::sin(M_PI * u * (1 + d % 3)));
  }
  return demo;
}

void BM_FitRegion(benchmark::State& state) {
  const hndp::trainer::Demo demo = RegionDemo();
  hndp::trainer::DmpFitOptions o;
  o.settings = hndp::DmpSettings{7, 10, 350};
  o.settings.forcing = state.range(0) ? hndp::ForcingMode::kUnscaled : hndp::ForcingMode::kScaled;
  if (state.range(1)) o.loss = hndp::trainer::ParseRobustLoss("huber:0.01");
  for (auto _ : state) {
    const auto r = hndp::trainer::FitDmpToDemo(demo, o);
    benchmark::DoNotOptimize(r.rmse.data());
  }
  state.SetLabel(std::string(state.range(0) ? "unscaled" : "scaled") +
                 (state.range(1) ? " huber" : ""));
}
BENCHMARK(BM_FitRegion)
    ->Name("BM_FitRegion/7dof_T350_N10")
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
