// Internal: a Policy's working state, shared by Infer (policy.cpp) and
// InferState (state_policy.cpp).
#pragma once

#include <cstddef>

#include "hndp/dmp.h"
#include "hndp/policy.h"
#include "kernels/kernels.h"
#include "model/model_impl.h"

namespace hndp {

struct Policy::State {
  AlignedBytes arena;
  const kernels::KernelSet* kernels = nullptr;
  DmpResponseMap<float> response_map;  // Rollout is not reentrant: one per Policy

  float* Region(const ArenaRegion& r) const {
    return reinterpret_cast<float*>(arena.get() + r.offset);
  }

  static bool AllFinite(const float* x, size_t n) noexcept;

  // NDP head (docs/RUNTIME.md, Infer step 4): goal and weights from the raw
  // outputs `o`, the DMP from y0 = q and dy0 = dq (rad/s, null = at rest),
  // positions, velocities, accelerations in physical units into the arena;
  // sets out->velocity and out->acceleration.
  void NdpRollout(const Model::Impl& m, const float* o, const double* q, const double* dq,
                  TrajectoryView* out) noexcept;

  // Vanilla head (docs/RUNTIME.md): y[t][d] = q_d + traj_scale[d] *
  // sum_k basis[t][k] o[k dof + d], positions only, into the arena.
  static void VanillaPlan(const Model::Impl& m, const float* o, const double* q,
                          float* y) noexcept {
    const HeadInfo& head = m.head;
    const int K = head.basis_size, dof = head.dof;
    for (int t = 0; t < head.points; ++t) {
      const float* b = head.basis + size_t(t) * size_t(K);
      for (int d = 0; d < dof; ++d) {
        double acc = 0;
        for (int kk = 0; kk < K; ++kk) acc += double(b[kk]) * o[size_t(kk) * dof + d];
        y[size_t(t) * dof + d] = float(q[d] + head.traj_scale[d] * acc);
      }
    }
  }

  // One dense (+ fused ReLU), ReLU or tanh step on `cur`; returns where its
  // output is (dense writes the other of ping/pong, the others work in place).
  float* VectorStep(const Step& step, const LayerInfo& L, bool ref, float* cur, float* ping,
                    float* pong) const noexcept {
    switch (L.kind) {
      case LayerKind::kDense: {
        float* out = cur == ping ? pong : ping;
        if (ref)
          kernels::ref::Dense(L.input.c, L.output.c, cur, L.weights, L.bias, step.relu, out);
        else
          kernels->dense(L.input.c, L.output.c, cur, L.weights, L.bias, step.relu, out);
        return out;
      }
      case LayerKind::kRelu:
        if (ref)
          kernels::ref::Relu(cur, L.output.size());
        else
          kernels->relu(cur, L.output.size());
        return cur;
      case LayerKind::kTanh:
        kernels::ref::Tanh(cur, L.output.size());
        return cur;
      default:
        return cur;  // not a vector step (the callers handle the others)
    }
  }
};

}  // namespace hndp
