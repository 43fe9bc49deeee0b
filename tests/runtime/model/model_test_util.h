// Helpers shared by the model/policy/capi tests: small models built in memory.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "hndp/dmp.h"
#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp/policy.h"

namespace hndp::test {

inline ModelSpec SmallSpec(uint64_t seed = 7, int channels = 3) {
  ModelSpec s = SmallModelSpec(PandaRobotSpec(), channels);
  FillRandomWeights(&s, seed);
  return s;
}

// The small network with a vanilla (baseline) head: 60 points, a 4-term
// polynomial time basis.
inline ModelSpec VanillaSmallSpec(uint64_t seed = 6) {
  ModelSpec spec = SmallSpec(seed);
  HeadSpec& h = spec.head;
  h.kind = HeadKind::kVanilla;
  h.points = 60;
  h.basis_size = 4;
  h.basis.resize(size_t(h.points) * h.basis_size);
  for (int t = 0; t < h.points; ++t)
    for (int k = 0; k < h.basis_size; ++k) {
      float v = 1;
      for (int e = 0; e <= k; ++e) v *= float(t + 1) / float(h.points);
      h.basis[size_t(t * h.basis_size + k)] = v;
    }
  h.traj_scale.assign(7, 0.01f);
  spec.layers.back() = LayerSpec::Dense("head", 16, 7 * h.basis_size);
  FillRandomWeights(&spec, seed);
  return spec;
}

inline ModelSpec FullSpec(Task task, uint64_t seed = 1) {
  ModelSpec s = DefaultModelSpec(task, PandaRobotSpec());
  FillRandomWeights(&s, seed);
  return s;
}

inline Status LoadSpec(const ModelSpec& spec, Model* model, const LoadOptions& options = {}) {
  const std::vector<uint8_t> bytes = BuildModel(spec);
  return Model::LoadBytes(bytes.data(), bytes.size(), model, options);
}

inline std::shared_ptr<const Model> MustLoad(const ModelSpec& spec) {
  auto m = std::make_shared<Model>();
  Status s = LoadSpec(spec, m.get());
  if (!s.ok()) return nullptr;
  return m;
}

// A Policy on the model built from `spec`; null if either step fails.
inline std::unique_ptr<Policy> MakePolicy(const ModelSpec& spec, const PolicyOptions& o = {}) {
  auto model = MustLoad(spec);
  if (!model) return nullptr;
  std::unique_ptr<Policy> p;
  if (!Policy::Create(model, &p, o).ok()) return nullptr;
  return p;
}

// The DMP settings of a spec's NDP head (dof from its robot).
inline DmpSettings HeadDmpSettings(const ModelSpec& spec) {
  const HeadSpec& h = spec.head;
  DmpSettings d;
  d.dof = spec.robot.model.dof;
  d.n_basis = h.n_basis;
  d.points = h.points;
  d.substeps_per_point = h.substeps;
  d.a_x = h.a_x;
  d.a_z = h.a_z;
  d.tau = h.tau;
  d.forcing = h.forcing_scaled ? ForcingMode::kScaled : ForcingMode::kUnscaled;
  return d;
}

// Deterministic test image: smooth gradients + a bright blob, so the spatial
// softmax has something to find. row_bytes may exceed width * channels.
inline std::vector<uint8_t> TestImage(int w, int h, int c, uint32_t seed, size_t row_bytes = 0) {
  if (row_bytes == 0) row_bytes = size_t(w) * c;
  std::vector<uint8_t> img(row_bytes * h, 0xAB);
  uint32_t s = seed * 2654435761u + 1;
  const int bx = int(s % uint32_t(w)), by = int((s >> 8) % uint32_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k) {
        const int dx = x - bx, dy = y - by;
        int v = (x * 255 / (w > 1 ? w - 1 : 1) + y * 97 / (h > 1 ? h - 1 : 1) + k * 40) % 200;
        if (dx * dx + dy * dy < (w * w) / 64 + 2) v = 255;
        img[size_t(y) * row_bytes + size_t(x) * c + k] = uint8_t(v);
      }
  return img;
}

}  // namespace hndp::test
