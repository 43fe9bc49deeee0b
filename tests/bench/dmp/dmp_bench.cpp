// DMP rollout of the default policy output: 350 points x 7 DoF, N = 10, l = 1.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "hndp/dmp.h"

namespace {

constexpr int kDof = 7, kBasis = 10, kPoints = 350;

template <typename S>
struct Inputs {
  std::vector<S> w, goal, y0, dy0, y, dy, ddy;
  Inputs() {
    for (int i = 0; i < kDof * kBasis; ++i) w.push_back(static_cast<S>(50 * std::sin(i * 0.7)));
    for (int d = 0; d < kDof; ++d) {
      y0.push_back(static_cast<S>(0.1 * d));
      goal.push_back(static_cast<S>(0.1 * d + 0.5));
      dy0.push_back(S(0));
    }
    y.resize(kPoints * kDof), dy.resize(kPoints * kDof), ddy.resize(kPoints * kDof);
  }
};

hndp::DmpSettings Settings() { return hndp::DmpSettings{kDof, kBasis, kPoints}; }

template <typename S>
void BM_ResponseMapPositions(benchmark::State& state) {
  hndp::DmpResponseMap<S> map(Settings());
  Inputs<S> in;
  for (auto _ : state) {
    map.Rollout(in.w.data(), in.goal.data(), in.y0.data(), in.dy0.data(), in.y.data(), nullptr,
                nullptr);
    benchmark::DoNotOptimize(in.y.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK_TEMPLATE(BM_ResponseMapPositions, float)->Name("BM_ResponseMap/float/positions");
BENCHMARK_TEMPLATE(BM_ResponseMapPositions, double)->Name("BM_ResponseMap/double/positions");

template <typename S>
void BM_ResponseMapAll(benchmark::State& state) {
  hndp::DmpResponseMap<S> map(Settings());
  Inputs<S> in;
  for (auto _ : state) {
    map.Rollout(in.w.data(), in.goal.data(), in.y0.data(), in.dy0.data(), in.y.data(), in.dy.data(),
                in.ddy.data());
    benchmark::DoNotOptimize(in.ddy.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK_TEMPLATE(BM_ResponseMapAll, float)->Name("BM_ResponseMap/float/pos_vel_acc");

void BM_ResponseMapBackward(benchmark::State& state) {
  hndp::DmpResponseMap<float> map(Settings());
  Inputs<float> in;
  std::vector<float> gw(kDof * kBasis), gg(kDof);
  for (auto _ : state) {
    map.Backward(in.y.data(), nullptr, nullptr, in.w.data(), in.goal.data(), in.y0.data(),
                 gw.data(), gg.data());
    benchmark::DoNotOptimize(gw.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ResponseMapBackward)->Name("BM_ResponseMap/float/backward_positions");

void BM_StepIntegrator(benchmark::State& state) {
  Inputs<double> in;
  const hndp::DmpSettings s = Settings();
  for (auto _ : state) {
    hndp::DmpIntegrate<double>(s, in.w.data(), in.goal.data(), in.y0.data(), in.dy0.data(),
                               in.y.data(), nullptr, nullptr);
    benchmark::DoNotOptimize(in.y.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_StepIntegrator)->Name("BM_StepIntegrator/double/positions");

void BM_BuildResponseMap(benchmark::State& state) {
  for (auto _ : state) {
    hndp::DmpResponseMap<float> map(Settings());
    benchmark::DoNotOptimize(map.matrix());
  }
}
BENCHMARK(BM_BuildResponseMap)->Name("BM_ResponseMap/float/build")->Unit(benchmark::kMicrosecond);

}  // namespace
