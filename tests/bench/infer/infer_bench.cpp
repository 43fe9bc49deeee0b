// Latency of the default H-NDP network on one thread (DESIGN.md §4, §10):
//   image -> resize/normalise -> conv7x7/2 64 ReLU -> conv5x5 32 ReLU ->
//   conv5x5 32 ReLU -> spatial softmax -> [feat, q, p] -> 40 ReLU -> 40 ReLU -> head
// at 224x224x3 and 100x100x1. Each benchmark repetition is one inference, so
// the aggregates over >= 500 repetitions are the latency distribution
// (median, p99, p99/p50); GFLOP/s counts the convolution and dense FLOPs.
//
//   infer_bench [--runs N] [benchmark flags]      time (N repetitions, default 500)
//   infer_bench --export DIR                      write weights, input, output
// --export writes DIR/net_<H>x<W>x<C>.{txt,bin}: a manifest of named float32
// tensors (name, offset, shape) and their raw little-endian data, so the peer
// scripts (tools/peers/infer_*.py) run the same network on the same weights and
// check they compute the same output.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "kernels/kernels.h"

namespace hk = hndp::kernels;

namespace {

constexpr int kDof = 7;
constexpr int kBasis = 10;  // DMP basis functions per joint
constexpr int kHeadOut = kDof * (kBasis + 1);

// Float buffer aligned for the kernels, owned by the benchmark (not the
// runtime's arena: the model helper's Policy plans that).
struct Buffer {
  float* p = nullptr;
  size_t n = 0;
  explicit Buffer(size_t count = 0) : n(count) {
    p = static_cast<float*>(std::aligned_alloc(64, (count * sizeof(float) + 63) / 64 * 64 + 64));
    std::memset(p, 0, count * sizeof(float));
  }
  ~Buffer() { std::free(p); }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
};

struct Dense {
  int in, out;
  bool relu;
  std::vector<float> w, b;
};

// The default network with random (seeded) weights, Kaiming-uniform scaled.
struct Net {
  int h, w, c;
  hk::ConvShape conv[3];
  std::vector<float> conv_w[3], conv_b[3];
  std::vector<Buffer*> packed;
  float temperature = 1.0f;
  Dense dense[3];
  std::vector<uint8_t> image;  // native size == model size here
  float mean[3] = {0.485f, 0.456f, 0.406f}, std_dev[3] = {0.229f, 0.224f, 0.225f};
  float q[kDof] = {0.0f, -0.785f, 0.0f, -2.356f, 0.0f, 1.571f, 0.785f};
  float tool[3] = {0.3069f, 0.0f, 0.5903f};
  // Activations.
  Buffer x0, a1, a2, a3, scratch, feat, d1, d2, out;

  Net(int h_, int w_, int c_, uint32_t seed)
      : h(h_),
        w(w_),
        c(c_),
        x0(size_t(h_) * w_ * c_),
        a1(Conv0(h_, w_, c_).output_floats()),
        a2(Conv1(h_, w_, c_).output_floats()),
        a3(Conv2(h_, w_, c_).output_floats()),
        feat(64 + kDof + 3),
        d1(40),
        d2(40),
        out(kHeadOut) {
    std::mt19937 rng(seed);
    conv[0] = Conv0(h, w, c);
    conv[1] = Conv1(h, w, c);
    conv[2] = Conv2(h, w, c);
    for (int i = 0; i < 3; ++i) {
      const hk::ConvShape& s = conv[i];
      const float bound = 1.0f / std::sqrt(float(s.kernel_h * s.kernel_w * s.in_c));
      conv_w[i] = Uniform(s.weight_floats(), bound, rng);
      conv_b[i] = Uniform(size_t(s.out_c), bound, rng);
      packed.push_back(new Buffer(hk::PackedConvWeightsFloats(s)));
      hk::PackConvWeights(s, conv_w[i].data(), packed.back()->p);
    }
    const int sizes[4] = {64 + kDof + 3, 40, 40, kHeadOut};
    for (int i = 0; i < 3; ++i) {
      const float bound = 1.0f / std::sqrt(float(sizes[i]));
      dense[i] =
          Dense{sizes[i], sizes[i + 1], i < 2, Uniform(size_t(sizes[i]) * sizes[i + 1], bound, rng),
                Uniform(size_t(sizes[i + 1]), bound, rng)};
    }
    // A smooth image with a bright blob, so the features are not all zero.
    image.resize(size_t(h) * w * c);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int k = 0; k < c; ++k) {
          const float r2 = float((x - w / 3) * (x - w / 3) + (y - h / 2) * (y - h / 2));
          image[(size_t(y) * w + x) * c + k] = uint8_t(std::clamp(
              40.0f + 200.0f * std::exp(-r2 / (0.02f * w * h)) + 10.0f * k + float(rng() % 16),
              0.0f, 255.0f));
        }
  }
  ~Net() {
    for (Buffer* b : packed) delete b;
  }
  static hk::ConvShape Conv0(int h, int w, int c) { return {h, w, c, 64, 7, 7, 2, 0}; }
  static hk::ConvShape Conv1(int h, int w, int c) {
    const hk::ConvShape p = Conv0(h, w, c);
    return {p.out_h(), p.out_w(), 64, 32, 5, 5, 1, 0};
  }
  static hk::ConvShape Conv2(int h, int w, int c) {
    const hk::ConvShape p = Conv1(h, w, c);
    return {p.out_h(), p.out_w(), 32, 32, 5, 5, 1, 0};
  }
  static std::vector<float> Uniform(size_t n, float bound, std::mt19937& rng) {
    std::uniform_real_distribution<float> d(-bound, bound);
    std::vector<float> v(n);
    for (float& x : v) x = d(rng);
    return v;
  }
  double Flops() const {
    double f = 0;
    for (const auto& s : conv) f += 2 * s.macs();
    for (const auto& d : dense) f += 2.0 * d.in * d.out;
    return f;
  }

  // One inference with kernel set k (everything but the DMP rollout).
  void Infer(const hk::KernelSet& k) {
    k.resize_normalize({image.data(), w, h, c, size_t(w) * c}, w, h, mean, std_dev, x0.p);
    k.conv2d(conv[0], x0.p, packed[0]->p, conv_b[0].data(), true, nullptr, a1.p);
    k.conv2d(conv[1], a1.p, packed[1]->p, conv_b[1].data(), true, nullptr, a2.p);
    k.conv2d(conv[2], a2.p, packed[2]->p, conv_b[2].data(), true, nullptr, a3.p);
    k.spatial_softmax(conv[2].out_h(), conv[2].out_w(), 32, temperature, a3.p, feat.p);
    std::memcpy(feat.p + 64, q, sizeof q);
    std::memcpy(feat.p + 64 + kDof, tool, sizeof tool);
    k.dense(dense[0].in, dense[0].out, feat.p, dense[0].w.data(), dense[0].b.data(), true, d1.p);
    k.dense(dense[1].in, dense[1].out, d1.p, dense[1].w.data(), dense[1].b.data(), true, d2.p);
    k.dense(dense[2].in, dense[2].out, d2.p, dense[2].w.data(), dense[2].b.data(), false, out.p);
  }
};

// "prefix" followed by the numbers joined with 'x' (snprintf: GCC 12 warns
// falsely about std::string concatenation here, -Wrestrict).
std::string Name(const char* prefix, int a, int b = -1, int c = -1) {
  char buf[64];
  if (b < 0)
    std::snprintf(buf, sizeof buf, "%s%d", prefix, a);
  else
    std::snprintf(buf, sizeof buf, "%s%dx%dx%d", prefix, a, b, c);
  return buf;
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const size_t i = size_t(pos);
  return i + 1 < v.size() ? v[i] + (pos - double(i)) * (v[i + 1] - v[i]) : v.back();
}

int g_runs = 500;  // --runs N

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
  static Net* nets[2] = {nullptr, nullptr};
  const int which = int(state.range(0));
  if (!nets[which]) nets[which] = which == 0 ? new Net(224, 224, 3, 1) : new Net(100, 100, 1, 2);
  Net& net = *nets[which];
  const hk::KernelSet& k = hk::SelectKernels(hk::Isa(state.range(1)));
  for (auto _ : state) {
    net.Infer(k);
    benchmark::DoNotOptimize(net.out.p[0]);
  }
  // The FLOP count, not a rate: a rate per repetition aggregates badly
  // (its p99 would be the fastest run). GFLOP/s = GFLOP / p50.
  state.counters["GFLOP"] = net.Flops() * 1e-9;
  state.SetLabel(Name("", net.h, net.w, net.c).append(" ").append(hk::IsaName(k.isa)));
}

void BM_Conv(benchmark::State& state) {
  static Net* net = nullptr;
  if (!net) net = new Net(224, 224, 3, 1);
  const int layer = int(state.range(0));
  const hk::KernelSet& k = hk::SelectKernels(hk::Isa(state.range(1)));
  const float* in[3] = {net->x0.p, net->a1.p, net->a2.p};
  float* out[3] = {net->a1.p, net->a2.p, net->a3.p};
  for (auto _ : state) {
    k.conv2d(net->conv[layer], in[layer], net->packed[layer]->p, net->conv_b[layer].data(), true,
             nullptr, out[layer]);
    benchmark::ClobberMemory();
  }
  state.counters["GFLOP/s"] = benchmark::Counter(2 * net->conv[layer].macs() * 1e-9,
                                                 benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(Name("conv", layer + 1).append(" ").append(hk::IsaName(k.isa)));
}

int BestIsa() { return int(hk::DetectIsa()); }

void InferArgs(benchmark::internal::Benchmark* b) {
  for (int net : {0, 1}) b->Args({net, BestIsa()});
}
void ConvArgs(benchmark::internal::Benchmark* b) {
  for (int layer : {0, 1, 2}) b->Args({layer, BestIsa()});
}

BENCHMARK(BM_Conv)
    ->Apply(ConvArgs)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.05)
    ->Repetitions(20)
    ->ReportAggregatesOnly(true)
    ->ComputeStatistics("min", [](const std::vector<double>& v) {
      return *std::min_element(v.begin(), v.end());
    });

// ---- --export ------------------------------------------------------------------------
struct Writer {
  std::string txt;
  std::vector<float> data;
  void Add(const std::string& name, const float* p, size_t n, std::initializer_list<int> shape) {
    txt += name;
    txt += ' ';
    txt += std::to_string(data.size());
    for (int d : shape) {
      txt += ' ';
      txt += std::to_string(d);
    }
    txt += '\n';
    data.insert(data.end(), p, p + n);
  }
};

bool WriteFile(const std::string& path, const void* p, size_t bytes) {
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(p, 1, bytes, f) == bytes;
  if (std::fclose(f) != 0 || !ok) return false;
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

int Export(const std::string& dir) {
  Net* nets[2] = {new Net(224, 224, 3, 1), new Net(100, 100, 1, 2)};
  for (Net* n : nets) {
    n->Infer(hk::BestKernels());
    Writer wr;
    const std::vector<float> image(n->image.begin(), n->image.end());
    wr.Add("image", image.data(), image.size(), {n->h, n->w, n->c});  // 8-bit values
    wr.Add("mean", n->mean, size_t(n->c), {n->c});
    wr.Add("std", n->std_dev, size_t(n->c), {n->c});
    wr.Add("input", n->x0.p, n->x0.n, {n->h, n->w, n->c});  // normalised
    for (int i = 0; i < 3; ++i) {
      const hk::ConvShape& s = n->conv[i];
      wr.Add(Name("conv", i + 1).append(".weight"), n->conv_w[i].data(), n->conv_w[i].size(),
             {s.out_c, s.kernel_h, s.kernel_w, s.in_c});
      wr.Add(Name("conv", i + 1).append(".bias"), n->conv_b[i].data(), size_t(s.out_c), {s.out_c});
      wr.Add(Name("conv", i + 1).append(".stride"), nullptr, 0, {s.stride});
    }
    wr.Add("softmax.temperature", &n->temperature, 1, {1});
    wr.Add("robot", n->feat.p + 64, kDof + 3, {kDof + 3});
    for (int i = 0; i < 3; ++i)
      wr.Add(Name("dense", i + 1).append(".weight"), n->dense[i].w.data(), n->dense[i].w.size(),
             {n->dense[i].out, n->dense[i].in});
    for (int i = 0; i < 3; ++i)
      wr.Add(Name("dense", i + 1).append(".bias"), n->dense[i].b.data(), n->dense[i].b.size(),
             {n->dense[i].out});
    wr.Add("expected.features", n->feat.p, 64, {64});
    wr.Add("expected.output", n->out.p, kHeadOut, {kHeadOut});
    wr.Add("flops", nullptr, 0, {int(n->Flops())});
    const std::string base = std::string(dir).append("/").append(Name("net_", n->h, n->w, n->c));
    if (!WriteFile(base + ".bin", wr.data.data(), wr.data.size() * sizeof(float)) ||
        !WriteFile(base + ".txt", wr.txt.data(), wr.txt.size())) {
      std::fprintf(stderr, "infer_bench: cannot write %s.{bin,txt}\n", base.c_str());
      return 1;
    }
    std::printf("%s.bin\n", base.c_str());
    delete n;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--export") == 0) return Export(argv[2]);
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
  benchmark::RegisterBenchmark("BM_Infer", BM_Infer)->Apply(InferArgs)->Apply(AddLatencyStats);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
