// Random state-input models (the RL policies' networks) for the state policy,
// model and C API tests. Deterministic: the project's RNG (hndp/trainer/rng.h,
// header-only).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "hndp/model_builder.h"
#include "hndp/trainer/rng.h"

namespace hndp::test {

// The first `dof` joints of the Panda (a smaller arm for the same tests).
inline RobotSpec PandaPrefix(int dof) {
  RobotSpec r = PandaRobotSpec();
  r.model.dof = dof;
  r.joint_names.resize(size_t(dof));
  return r;
}

inline int UniformInt(trainer::Rng& rng, int lo, int hi) {  // [lo, hi]
  return lo + int(rng.Next() % uint64_t(hi - lo + 1));
}

// Dense weights U(-a, a) with a = sqrt(3 / fan_in) (unit-variance activations),
// non-zero biases, scaled down for the head so that plans stay moderate.
inline void FillStateWeights(ModelSpec* spec, trainer::Rng& rng) {
  for (size_t i = 0; i < spec->layers.size(); ++i) {
    LayerSpec& l = spec->layers[i];
    if (l.kind != LayerKind::kDense) continue;
    const bool head = i + 1 == spec->layers.size();
    const double a = std::sqrt(3.0 / l.in_features) * (head ? 0.3 : 1.0);
    for (float& w : l.weights) w = float(rng.Uniform(-a, a));
    for (float& b : l.bias) b = float(rng.Uniform(-0.2, 0.2));
  }
}

// A state model with random sizes, normaliser, offsets, DMP settings and weights.
inline ModelSpec RandomStateSpec(uint64_t seed) {
  trainer::Rng rng(seed);
  const int dof = seed % 3 == 2 ? UniformInt(rng, 1, 6) : 7;
  const int size = UniformInt(rng, 2 * dof + 2, 40);
  // Two non-overlapping blocks of dof values, in either order.
  const int first = UniformInt(rng, 0, size - 2 * dof);
  const int second = UniformInt(rng, first + dof, size - dof);
  const bool swap = rng.Next() % 2 == 1;
  std::vector<int> hidden(size_t(UniformInt(rng, 1, 3)));
  for (int& h : hidden) h = UniformInt(rng, 5, 100);
  ModelSpec s =
      StateModelSpec(PandaPrefix(dof), size, swap ? second : first, swap ? first : second, hidden);
  s.name = "random-state";
  StateInputSpec& in = s.state;
  for (int i = 0; i < size; ++i) {
    in.mean[size_t(i)] = rng.Uniform(-1, 1);
    in.variance[size_t(i)] = std::exp(rng.Uniform(std::log(1e-3), std::log(4.0)));
  }
  const double eps[] = {0.0, 1e-8, 1e-2};
  in.epsilon = eps[rng.Next() % 3];
  in.clip = rng.Next() % 2 ? 10.0 : rng.Uniform(0.5, 3);  // small clips do bite
  HeadSpec& h = s.head;
  h.n_basis = UniformInt(rng, 2, 8);
  h.points = UniformInt(rng, 1, 10);
  h.a_z = rng.Next() % 2 ? 25 : 5;
  h.tau = rng.Uniform(0.5, 2);
  // Enough Euler sub-steps for a stable rollout (a_z dt <= 1), sometimes more.
  h.substeps = int(std::ceil(h.a_z * h.tau / h.points)) + UniformInt(rng, 0, 2);
  h.forcing_scaled = rng.Next() % 2 == 0;
  for (int d = 0; d < dof; ++d) {
    h.goal_scale[size_t(d)] = float(rng.Uniform(0.1, 2));
    h.weight_scale[size_t(d)] = float(rng.Uniform(1, 50));
  }
  s.layers.back() = LayerSpec::Dense("head", hidden.back(), dof * (h.n_basis + 1));
  FillStateWeights(&s, rng);
  return s;
}

// The per-step action head (schema v3, docs/MODEL.md): a vanilla head of
// `steps` points whose basis is the lower triangle of ones and traj_scale
// `action_scale`, the output layer resized to steps x dof (weights zero:
// fill them after).
inline void UseActionHead(ModelSpec* spec, int steps, double action_scale) {
  const int dof = spec->robot.model.dof;
  const double period = spec->head.control_period;
  HeadSpec h;
  h.kind = HeadKind::kVanilla;
  h.points = steps;
  h.basis_size = steps;
  h.control_period = period;
  h.basis.assign(size_t(steps) * size_t(steps), 0.0f);
  for (int t = 0; t < steps; ++t)
    for (int k = 0; k <= t; ++k) h.basis[size_t(t) * size_t(steps) + size_t(k)] = 1.0f;
  h.traj_scale.assign(size_t(dof), float(action_scale));
  spec->head = h;
  const LayerSpec last = spec->layers.back();
  spec->layers.back() = LayerSpec::Dense(last.name, last.in_features, steps * dof);
}

// An observation for `spec`: values around the normaliser's mean (some beyond
// its clip), joint positions inside the robot's limits, velocities in +-1 rad/s.
inline std::vector<double> RandomState(const ModelSpec& spec, trainer::Rng& rng) {
  const StateInputSpec& in = spec.state;
  std::vector<double> s(size_t(in.size));
  for (int i = 0; i < in.size; ++i)
    s[size_t(i)] = in.mean[size_t(i)] + rng.Uniform(-4, 4) * std::sqrt(in.variance[size_t(i)]);
  const RobotModel& r = spec.robot.model;
  for (int d = 0; d < r.dof; ++d) {
    const JointLimits& l = r.limits[d];
    s[size_t(in.joint_position_offset + d)] =
        rng.Uniform(0.8 * l.q_min + 0.2 * l.q_max, 0.2 * l.q_min + 0.8 * l.q_max);
    s[size_t(in.joint_velocity_offset + d)] = rng.Uniform(-1, 1);
  }
  return s;
}

}  // namespace hndp::test
