// Latency of the default H-NDP policy on one thread (docs/KERNELS.md):
// Policy::Infer end to end (resize/normalise, conv7x7/2 64, conv5x5 32,
// conv5x5 32 (ReLU each), spatial softmax, + q + tool position (FK), FC 40,
// FC 40, NDP head, DMP rollout 350 x 7, safety check) at 224x224x3 (scoop) and
// 100x100x1 (write), from the model builder's default network with seeded
// random weights. Each benchmark repetition is one inference, so the
// aggregates over the repetitions are the latency distribution (p50, p99).
// BM_Conv times each conv layer alone through the dispatched kernels.
//
//   infer_bench [--runs N] [benchmark flags]   time (N repetitions, default 500)
//   infer_bench --latency N HxWxC              N inferences, one JSON line (below)
//   infer_bench --export DIR                   write weights, input and our output
// --latency times each inference alone (wall clock and thread CPU time) and
// counts the page faults and context switches it saw (getrusage of the
// thread), so a slow inference can be told apart as ours (CPU time up, no
// switch) or the machine's (switched out); it prints every run's numbers for
// tools/bench.d/20-infer.sh to pool over interleaved rounds.
// --export writes DIR/net_<H>x<W>x<C>.{txt,bin}: a manifest (name, offset,
// shape) of float32 tensors and their raw little-endian data, so that the peer
// scripts (tools/peers/infer_*.py) run the same network on the same weights
// and input and check that they compute our output.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp/policy.h"
#include "kernels/kernels.h"

namespace hk = hndp::kernels;

namespace {

int g_runs = 500;  // --runs N

// "prefix" followed by the numbers joined with 'x' (snprintf: GCC 12 warns
// falsely about std::string concatenation in this file, -Wrestrict).
std::string Name(const char* prefix, int a, int b = -1, int c = -1) {
  char buf[64];
  if (b < 0)
    std::snprintf(buf, sizeof buf, "%s%d", prefix, a);
  else
    std::snprintf(buf, sizeof buf, "%s%dx%dx%d", prefix, a, b, c);
  return buf;
}

[[noreturn]] void Fail(const char* what, const hndp::Status& s) {
  std::fprintf(stderr, "infer_bench: %s: %s\n", what, s.message());
  std::exit(1);
}

// The default network of a task with seeded random weights, loaded and ready.
struct Setup {
  std::shared_ptr<hndp::Model> model = std::make_shared<hndp::Model>();
  std::unique_ptr<hndp::Policy> policy;
  std::vector<uint8_t> image;  // camera image at the network's input size
  double q[7] = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};  // Panda home pose
  hndp::TrajectoryView trajectory;

  Setup(hndp::Task task, uint64_t seed) {
    hndp::ModelSpec spec = hndp::DefaultModelSpec(task, hndp::PandaRobotSpec());
    hndp::FillRandomWeights(&spec, seed);
    // Small non-zero conv biases, so that the peers' bias handling is checked too.
    std::mt19937 rng(uint32_t(seed) + 100);
    std::uniform_real_distribution<float> bias(-0.05f, 0.05f);
    for (hndp::LayerSpec& l : spec.layers)
      if (l.kind == hndp::LayerKind::kConv2D)
        for (float& b : l.bias) b = bias(rng);
    const std::vector<uint8_t> bytes = hndp::BuildModel(spec);
    hndp::Status s = hndp::Model::LoadBytes(bytes.data(), bytes.size(), model.get());
    if (!s.ok()) Fail("load", s);
    s = hndp::Policy::Create(model, &policy);
    if (!s.ok()) Fail("policy", s);
    const hndp::ImageSpec& im = model->image();
    // A smooth image with a bright blob, so that the features are not flat.
    image.resize(size_t(im.width) * im.height * im.channels);
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        for (int c = 0; c < im.channels; ++c) {
          const float dx = float(x - im.width / 3), dy = float(y - im.height / 2);
          const float v = 40.0f +
                          200.0f * std::exp(-(dx * dx + dy * dy) / (0.02f * im.width * im.height)) +
                          10.0f * float(c) + float(rng() % 16);
          image[(size_t(y) * im.width + x) * im.channels + c] =
              uint8_t(std::clamp(v, 0.0f, 255.0f));
        }
  }

  hndp::Status Infer() {
    const hndp::ImageSpec& im = model->image();
    const hndp::ImageView view{image.data(), im.width, im.height, im.channels, 0};
    const hndp::JointState state{q, nullptr, 7};
    return policy->Infer(view, state, &trajectory);
  }
  std::string Label() const {
    const hndp::ImageSpec& im = model->image();
    return Name("", im.height, im.width, im.channels);
  }
};

Setup& Get(int which) {
  static std::unique_ptr<Setup> setups[2];
  if (!setups[which])
    setups[which] = std::make_unique<Setup>(which == 0 ? hndp::Task::kScoop : hndp::Task::kWrite,
                                            which == 0 ? 1 : 2);
  return *setups[which];
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v.back();
}

void AddLatencyStats(benchmark::internal::Benchmark* b) {
  b->Iterations(1)
      ->Repetitions(g_runs)
      ->ReportAggregatesOnly(true)
      ->ComputeStatistics("p99", [](const std::vector<double>& v) { return Percentile(v, 0.99); })
      ->ComputeStatistics("p50", [](const std::vector<double>& v) { return Percentile(v, 0.5); })
      ->ComputeStatistics(
          "min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

void BM_Infer(benchmark::State& state) {
  Setup& s = Get(int(state.range(0)));
  for (auto _ : state) {
    const hndp::Status st = s.Infer();
    if (!st.ok()) {
      state.SkipWithError(st.message());
      break;
    }
    benchmark::DoNotOptimize(s.trajectory.position);
  }
  // The FLOP count, not a rate: a rate per repetition aggregates badly (its
  // p99 would be the fastest run). GFLOP/s = GFLOP / p50.
  state.counters["GFLOP"] = 2 * s.model->total_macs() * 1e-9;
  state.SetLabel(s.Label().append(" ").append(s.policy->kernel_name()));
}

// One conv layer of the 224x224x3 network through the dispatched kernels.
void BM_Conv(benchmark::State& state) {
  Setup& s = Get(0);
  int seen = -1, i = 0;
  for (; i < s.model->layer_count(); ++i)
    if (s.model->layer(i).kind == hndp::LayerKind::kConv2D && ++seen == state.range(0)) break;
  const hndp::LayerInfo& L = s.model->layer(i);
  const hk::ConvShape shape{L.input.h,  L.input.w,  L.input.c, L.output.c,
                            L.kernel_h, L.kernel_w, L.stride,  L.padding};
  const hk::KernelSet& k = hk::BestKernels();
  auto buf = [](size_t n) { return std::vector<float>(n + 16, 0.5f); };
  std::vector<float> packed = buf(hk::PackedConvWeightsFloats(shape)),
                     in = buf(shape.input_floats()), out = buf(shape.output_floats()),
                     scratch = buf(hk::ConvScratchFloats(shape));
  hk::PackConvWeights(shape, L.weights, packed.data());
  for (auto _ : state) {
    k.conv2d(shape, in.data(), packed.data(), L.bias, true, scratch.data(), out.data());
    benchmark::ClobberMemory();
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(2 * shape.macs() * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(Name("conv", int(state.range(0)) + 1).append(" ").append(hk::IsaName(k.isa)));
}

BENCHMARK(BM_Conv)
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.05)
    ->Repetitions(20)
    ->ReportAggregatesOnly(true)
    ->ComputeStatistics("min", [](const std::vector<double>& v) {
      return *std::min_element(v.begin(), v.end());
    });

// ---- --latency ------------------------------------------------------------------------
double Seconds(clockid_t clock) {
  timespec ts;
  clock_gettime(clock, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

void PrintList(const char* name, const std::vector<double>& v, const char* format) {
  std::printf(", \"%s\": [", name);
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) std::printf(", ");
    std::printf(format, v[i]);
  }
  std::printf("]");
}

int Latency(int runs, const std::string& net) {
  int which = -1;
  for (int w : {0, 1})
    if (Get(w).Label() == net) which = w;
  if (which < 0) {
    std::fprintf(stderr, "infer_bench: --latency: no network '%s' (224x224x3, 100x100x1)\n",
                 net.c_str());
    return 2;
  }
  Setup& s = Get(which);
  for (int i = 0; i < 20; ++i)  // warm-up, unmeasured (as the peers)
    if (const hndp::Status st = s.Infer(); !st.ok()) Fail("infer", st);
  const size_t n = size_t(runs);
  std::vector<double> wall(n), cpu(n), faults(n), switches(n);
  rusage r0, r1;
  getrusage(RUSAGE_THREAD, &r0);  // the first calls fault in their own pages: not ours
  Seconds(CLOCK_THREAD_CPUTIME_ID);
  Seconds(CLOCK_MONOTONIC);
  getrusage(RUSAGE_THREAD, &r1);
  for (int i = 0; i < runs; ++i) {
    getrusage(RUSAGE_THREAD, &r0);
    const double c0 = Seconds(CLOCK_THREAD_CPUTIME_ID), w0 = Seconds(CLOCK_MONOTONIC);
    const hndp::Status st = s.Infer();
    const double w1 = Seconds(CLOCK_MONOTONIC), c1 = Seconds(CLOCK_THREAD_CPUTIME_ID);
    getrusage(RUSAGE_THREAD, &r1);
    if (!st.ok()) Fail("infer", st);
    wall[size_t(i)] = (w1 - w0) * 1e3;
    cpu[size_t(i)] = (c1 - c0) * 1e3;
    faults[size_t(i)] = double(r1.ru_minflt - r0.ru_minflt + r1.ru_majflt - r0.ru_majflt);
    switches[size_t(i)] = double(r1.ru_nivcsw - r0.ru_nivcsw + r1.ru_nvcsw - r0.ru_nvcsw);
  }
  // FLOPs: the direct convolution's count, and the one the kernels execute
  // (Winograd layers fewer; padded lanes included).
  const hndp::Model& m = *s.model;
  double direct = 2 * m.total_macs(), executed = direct;
  for (int i = 0; i < m.layer_count(); ++i) {
    const hndp::LayerInfo& L = m.layer(i);
    if (L.kind != hndp::LayerKind::kConv2D) continue;
    const hk::ConvShape shape{L.input.h,  L.input.w,  L.input.c, L.output.c,
                              L.kernel_h, L.kernel_w, L.stride,  L.padding};
    executed += hk::ConvExecutedFlops(shape) - 2 * shape.macs();
  }
  std::printf(
      "{\"peer\": \"ours\", \"net\": \"%s\", \"kernels\": \"%s\", \"runs\": %d, "
      "\"gflop\": %.6f, \"gflop_executed\": %.6f",
      net.c_str(), s.policy->kernel_name(), runs, direct * 1e-9, executed * 1e-9);
  PrintList("wall_ms", wall, "%.4f");
  PrintList("cpu_ms", cpu, "%.4f");
  PrintList("faults", faults, "%.0f");
  PrintList("switches", switches, "%.0f");
  std::printf("}\n");
  return 0;
}

// ---- --export ------------------------------------------------------------------------
struct Writer {
  std::string txt;
  std::vector<float> data;
  // Entries without data carry their value in the shape column.
  void Add(const std::string& name, const float* p, size_t n, std::initializer_list<int> shape) {
    txt += name;
    txt += ' ';
    txt += std::to_string(data.size());
    for (int d : shape) {
      txt += ' ';
      txt += std::to_string(d);
    }
    txt += '\n';
    if (p) data.insert(data.end(), p, p + n);
  }
};

bool WriteFile(const std::string& path, const void* p, size_t bytes) {
  const std::string tmp = std::string(path).append(".tmp");
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(p, 1, bytes, f) == bytes;
  if (std::fclose(f) != 0 || !ok) return false;
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

int Export(const std::string& dir) {
  for (int which : {0, 1}) {
    Setup& s = Get(which);
    const hndp::Status st = s.Infer();
    if (!st.ok()) Fail("infer", st);
    const hndp::Model& m = *s.model;
    const hndp::ImageSpec& im = m.image();
    Writer wr;
    const std::vector<float> image(s.image.begin(), s.image.end());
    wr.Add("image", image.data(), image.size(), {im.height, im.width, im.channels});  // 8-bit
    wr.Add("mean", im.mean, size_t(im.channels), {im.channels});
    wr.Add("std", im.std, size_t(im.channels), {im.channels});
    int conv = 0, dense = 0, spatial = 0;
    for (int i = 0; i < m.layer_count(); ++i) {
      const hndp::LayerInfo& L = m.layer(i);
      if (L.kind == hndp::LayerKind::kConv2D) {
        const std::string n = Name("conv", ++conv);
        wr.Add(std::string(n).append(".weight"), L.weights, L.weight_count,
               {L.output.c, L.kernel_h, L.kernel_w, L.input.c});
        wr.Add(std::string(n).append(".bias"), L.bias, size_t(L.output.c), {L.output.c});
        wr.Add(std::string(n).append(".stride"), nullptr, 0, {L.stride});
        wr.Add(std::string(n).append(".padding"), nullptr, 0, {L.padding});
      } else if (L.kind == hndp::LayerKind::kDense) {
        const std::string n = Name("dense", ++dense);
        wr.Add(std::string(n).append(".weight"), L.weights, L.weight_count,
               {L.output.c, L.input.c});
        wr.Add(std::string(n).append(".bias"), L.bias, size_t(L.output.c), {L.output.c});
      } else if (L.kind == hndp::LayerKind::kSpatialSoftmax) {
        wr.Add("softmax.temperature", &L.temperature, 1, {1});
        spatial = 2 * L.input.c;
      }
    }
    const float* f = s.policy->features();
    const int robot = s.policy->feature_count() - spatial;  // q and tool position (FK)
    wr.Add("robot", f + spatial, size_t(robot), {robot});
    wr.Add("expected.features", f, size_t(spatial), {spatial});
    wr.Add("expected.output", s.policy->head_output(), size_t(m.head().outputs),
           {m.head().outputs});
    wr.Add("flops", nullptr, 0, {int(2 * m.total_macs())});
    const std::string base =
        std::string(dir).append("/").append(Name("net_", im.height, im.width, im.channels));
    if (!WriteFile(std::string(base).append(".bin"), wr.data.data(),
                   wr.data.size() * sizeof(float)) ||
        !WriteFile(std::string(base).append(".txt"), wr.txt.data(), wr.txt.size())) {
      std::fprintf(stderr, "infer_bench: cannot write %s.{bin,txt}\n", base.c_str());
      return 1;
    }
    std::printf("%s.bin\n", base.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--export") == 0) return Export(argv[2]);
  if (argc == 4 && std::strcmp(argv[1], "--latency") == 0) {
    const int runs = std::atoi(argv[2]);
    if (runs < 1 || runs > 1000000) {
      std::fprintf(stderr, "infer_bench: --latency needs a count in 1..1000000, got '%s'\n",
                   argv[2]);
      return 2;
    }
    return Latency(runs, argv[3]);
  }
  if (argc >= 3 && std::strcmp(argv[1], "--runs") == 0) {
    g_runs = std::atoi(argv[2]);
    if (g_runs < 2) {
      std::fprintf(stderr, "infer_bench: --runs needs a count >= 2, got '%s'\n", argv[2]);
      return 2;
    }
    argv[2] = argv[0];  // drop "--runs N" before benchmark parses the rest
    argc -= 2;
    argv += 2;
  }
  benchmark::RegisterBenchmark("BM_Infer", BM_Infer)->DenseRange(0, 1)->Apply(AddLatencyStats);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
