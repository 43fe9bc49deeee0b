// Training throughput of the default H-NDP network (docs/TRAINING.md):
// forward + backward (+ the deterministic gradient reduction) of one
// minibatch of 32 through conv7x7/2 64, conv5x5 32, conv5x5 32 (ReLU each),
// spatial softmax, + q + tool position, FC 40, FC 40, NDP head and DMP
// rollout (T = 350, N = 10, Panda), trajectory MSE loss. 100x100x1 (writing)
// and 224x224x3 (scooping/pouring), on all cores (HNDP_THREADS to override).
// Counter "images_per_s" = batch / wall time per batch; "images_per_cpu_s"
// the same per CPU second of all threads; "gflop_per_image" the convolutions'
// direct FLOPs of forward + backward (weight gradient, and the input gradient
// of every conv but the first, which skips it): the im2col GEMMs execute
// exactly these, so tools/bench.d/30-train.sh reads them against the FMA peak.
#include <benchmark/benchmark.h>

#include <time.h>

#include <random>
#include <vector>

#include "hndp/kinematics.h"
#include "hndp/trainer/nn/gemm.h"
#include "hndp/trainer/nn/losses.h"
#include "hndp/trainer/nn/minibatch.h"
#include "hndp/trainer/nn/network.h"
#include "hndp/trainer/nn/parallel.h"

namespace nn = hndp::trainer::nn;

namespace {

constexpr int kBatch = 32;

double ProcessCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

void BM_TrainStep(benchmark::State& state) {
  const int side = int(state.range(0)), channels = int(state.range(1));
  const nn::NetworkSpec spec =
      nn::DefaultNetworkSpec(hndp::PandaRobot(), side, side, channels, 350, 10);
  nn::Network<float> net(spec);
  net.Initialize(1);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<std::vector<float>> images(kBatch,
                                         std::vector<float>(size_t(side) * side * channels));
  for (auto& im : images)
    for (float& p : im) p = u(rng);
  std::vector<float> q(hndp::kPandaHome, hndp::kPandaHome + 7);
  std::vector<float> target(350 * 7);
  for (size_t i = 0; i < target.size(); ++i) target[i] = q[i % 7] + 0.1f * u(rng);
  const int threads = nn::DefaultThreadCount();
  nn::MinibatchTrainer<float> trainer(&net, threads);
  auto input = [&](int i) { return nn::SampleInput<float>{images[i].data(), q.data(), nullptr}; };
  auto loss = [&](int, nn::Network<float>::Workspace& ws) {
    return double(
        nn::TrajectoryMse(ws.position.data(), target.data(), 350, 7, 1.0f, ws.d_position.data()));
  };
  double flop = 0;  // per image
  int h = side, w = side, c = channels;
  for (size_t i = 0; i < spec.convs.size(); ++i) {
    const nn::ConvLayerSpec& L = spec.convs[i];
    const int oh = (h + 2 * L.pad - L.kernel) / L.stride + 1;
    const int ow = (w + 2 * L.pad - L.kernel) / L.stride + 1;
    const double forward = 2.0 * oh * ow * L.out_channels * L.kernel * L.kernel * c;
    flop += forward * (i == 0 ? 2 : 3);
    h = oh, w = ow, c = L.out_channels;
  }
  trainer.ComputeGradient(kBatch, input, loss);  // warm-up: workspaces, scratch
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) benchmark::DoNotOptimize(trainer.ComputeGradient(kBatch, input, loss));
  const double cpu = ProcessCpuSeconds() - cpu0;
  const double done = double(kBatch) * state.iterations();
  state.counters["images_per_s"] = benchmark::Counter(done, benchmark::Counter::kIsRate);
  // All threads' CPU time: the steadier number when other work shares the cores.
  state.counters["images_per_cpu_s"] = done / cpu;
  state.counters["threads"] = threads;
  state.counters["gflop_per_image"] = flop * 1e-9;
  state.SetLabel(std::to_string(side) + "x" + std::to_string(side) + "x" +
                 std::to_string(channels) + " " + nn::GemmKernelName());
}

BENCHMARK(BM_TrainStep)
    ->Args({100, 1})
    ->Args({224, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
