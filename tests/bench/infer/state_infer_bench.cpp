// Latency of one RL policy decision on one thread (docs/RUNTIME.md, InferState):
// Policy::InferState end to end on the paper's state network (observation of
// 33 values, normalise and clip, 2 x 100 tanh, head 7 x (goal + 5 weights),
// NDP rollout T = 5 points x l = 8 sub-steps, plan-chunk safety check), fast
// and reference kernels, from the builder's StateModelSpec with seeded weights.
//
//   state_infer_bench [benchmark flags]   time
//   state_infer_bench --export FILE       write the network, one observation
//                                         and our plan as JSON for the peer
// tools/peers/infer_state_torch.py runs the same decision in PyTorch (the NDP
// code's way: nn.Linear + tanh, then the Euler loop) and checks our plan.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp/policy.h"
#include "hndp/trainer/rng.h"

namespace {

constexpr int kSize = 33, kPos = 0, kVel = 7;  // observation: q, dq, then 19 object/goal values

[[noreturn]] void Fail(const char* what, const hndp::Status& s) {
  std::fprintf(stderr, "state_infer_bench: %s: %s\n", what, s.message());
  std::exit(1);
}

struct Setup {
  hndp::ModelSpec spec;
  std::shared_ptr<hndp::Model> model = std::make_shared<hndp::Model>();
  std::unique_ptr<hndp::Policy> policy;
  std::vector<double> observation;
  hndp::TrajectoryView plan;

  explicit Setup(bool reference) {
    spec = hndp::StateModelSpec(hndp::PandaRobotSpec(), kSize, kPos, kVel);
    hndp::FillRandomWeights(&spec, 1);
    hndp::trainer::Rng rng(2);
    for (hndp::LayerSpec& l : spec.layers)
      for (float& b : l.bias) b = float(rng.Uniform(-0.1, 0.1));
    for (int i = 0; i < kSize; ++i) {
      spec.state.mean[size_t(i)] = rng.Uniform(-0.5, 0.5);
      spec.state.variance[size_t(i)] = rng.Uniform(0.05, 2);
    }
    const std::vector<uint8_t> bytes = hndp::BuildModel(spec);
    hndp::Status s = hndp::Model::LoadBytes(bytes.data(), bytes.size(), model.get());
    if (!s.ok()) Fail("load", s);
    hndp::PolicyOptions o;
    o.reference_kernels = reference;
    s = hndp::Policy::Create(model, &policy, o);
    if (!s.ok()) Fail("policy", s);
    const double home[7] = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
    observation.resize(kSize);
    for (int i = 0; i < kSize; ++i) observation[size_t(i)] = rng.Uniform(-1, 1);
    for (int d = 0; d < 7; ++d) {
      observation[size_t(kPos + d)] = home[d];
      observation[size_t(kVel + d)] = 0.2 * std::sin(d + 1.0);
    }
  }

  hndp::Status Infer() {
    return policy->InferState(hndp::StateView{observation.data(), kSize}, &plan);
  }
};

Setup& Get(bool reference) {
  static std::unique_ptr<Setup> setups[2];
  if (!setups[reference]) setups[reference] = std::make_unique<Setup>(reference);
  return *setups[reference];
}

void BM_InferState(benchmark::State& state) {
  Setup& s = Get(state.range(0) == 1);
  for (auto _ : state) {
    const hndp::Status st = s.Infer();
    if (!st.ok()) {
      state.SkipWithError(st.message());
      break;
    }
    benchmark::DoNotOptimize(s.plan.position);
  }
  state.SetLabel(s.policy->kernel_name());
}

BENCHMARK(BM_InferState)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(0.1)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);

// ---- --export ------------------------------------------------------------------------
void Append(std::string* out, const char* key, const double* v, size_t n, bool last = false) {
  *out += std::string("\"") + key + "\": [";
  char buf[40];
  for (size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%s%.17g", i ? ", " : "", v[i]);
    *out += buf;
  }
  *out += last ? "]\n" : "],\n";
}

void Append(std::string* out, const char* key, const float* v, size_t n, bool last = false) {
  const std::vector<double> d(v, v + n);
  Append(out, key, d.data(), n, last);
}

int Export(const char* path) {
  Setup& s = Get(false);
  const hndp::Status st = s.Infer();
  if (!st.ok()) Fail("infer", st);
  const hndp::ModelSpec& m = s.spec;
  const hndp::HeadSpec& h = m.head;
  std::string j = "{\n";
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "\"hidden_activation\": \"tanh\", \"size\": %d, \"pos\": %d, \"vel\": %d,\n"
                "\"eps\": %.17g, \"clip\": %.17g,\n"
                "\"dof\": 7, \"n_basis\": %d, \"points\": %d, \"substeps\": %d, \"a_x\": %.17g, "
                "\"a_z\": %.17g, \"tau\": %.17g, \"period\": %.17g,\n",
                kSize, kPos, kVel, m.state.epsilon, m.state.clip, h.n_basis, h.points, h.substeps,
                h.a_x, h.a_z, h.tau, h.control_period);
  j += buf;
  Append(&j, "mean", m.state.mean.data(), m.state.mean.size());
  Append(&j, "variance", m.state.variance.data(), m.state.variance.size());
  Append(&j, "goal_scale", h.goal_scale.data(), h.goal_scale.size());
  Append(&j, "weight_scale", h.weight_scale.data(), h.weight_scale.size());
  int dense = 0;
  for (const hndp::LayerSpec& l : m.layers) {
    if (l.kind != hndp::LayerKind::kDense) continue;
    std::snprintf(buf, sizeof buf, "\"w%d_shape\": [%d, %d],\n", dense, l.out_features,
                  l.in_features);
    j += buf;
    Append(&j, ("w" + std::to_string(dense)).c_str(), l.weights.data(), l.weights.size());
    Append(&j, ("b" + std::to_string(dense)).c_str(), l.bias.data(), l.bias.size());
    ++dense;
  }
  Append(&j, "observation", s.observation.data(), s.observation.size());
  Append(&j, "ours", s.plan.position, size_t(s.plan.points) * 7, true);
  j += "}\n";
  const std::string tmp = std::string(path) + ".tmp";  // atomic: temp + rename
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  const bool written = f && std::fwrite(j.data(), 1, j.size(), f) == j.size();
  if (f && std::fclose(f) != 0) f = nullptr;
  if (!written || !f || std::rename(tmp.c_str(), path) != 0) {
    std::fprintf(stderr, "state_infer_bench: cannot write %s\n", path);
    std::remove(tmp.c_str());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--export") == 0) return Export(argv[2]);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
