#include "hndp/rl/policy_export.h"

#include "hndp/trainer/utc_time.h"

namespace hndp::rl {

RobotSpec JacoRobotSpec(const JacoEnv& env) {
  const EnvSpec& s = env.spec();
  RobotSpec r;
  r.name = "jaco-j2n6s300-sim";
  r.model.dof = s.action_size;
  for (int j = 0; j < s.action_size; ++j) {
    r.joint_names.push_back(j + 1 < s.action_size ? "j" + std::to_string(j + 1) : "fingers");
    JointLimits& l = r.model.limits[j];
    l.q_min = env.target_low(j);
    l.q_max = env.target_high(j);
    l.v_max = s.action_scale / s.control_period;
    l.a_max = 100;
    l.j_max = 10000;
  }
  return r;
}

ModelSpec PolicyModelSpec(const PpoAgent& agent, const JacoEnv& env, const ExportInfo& info) {
  const PolicySpec& p = agent.policy_spec();
  const EnvSpec& es = env.spec();
  if (p.observation_size != es.observation_size || p.action_size != es.action_size)
    throw ExportError("export: the policy's observation/action sizes are not the " + es.task +
                      " task's");
  if (!agent.options().normalize_observations)
    throw ExportError("export: the policy was trained without observation normalisation");
  ModelSpec m = StateModelSpec(JacoRobotSpec(env), p.observation_size, es.joint_position_offset,
                               es.joint_velocity_offset, p.hidden);
  if (p.kind == PolicyKind::kGaussianMlp) {  // the output layer emits the mean actions
    LayerSpec& out = m.layers.back();
    out = LayerSpec::Dense(out.name, out.in_features, DecisionSize(p));
  }
  m.name = "rl-" + info.task + "-" + info.method;
  const ObservationNormalizer& norm = agent.observation_normalizer();
  m.state.mean = norm.stats().mean;
  m.state.variance = norm.stats().var;
  m.state.epsilon = norm.epsilon();
  m.state.clip = norm.clip();
  // Dense layers in order: W [out][in] then b [out], the same layout in both.
  const Mlp<float>& mlp = agent.model().policy().mlp();
  const float* params = agent.parameters().data();
  int dense = 0;
  for (LayerSpec& l : m.layers) {
    if (l.kind != LayerKind::kDense) continue;
    const float* w = params + mlp.weight_offset(dense);
    l.weights.assign(w, w + size_t(l.in_features) * l.out_features);
    const float* b = w + size_t(l.in_features) * l.out_features;
    l.bias.assign(b, b + l.out_features);
    ++dense;
  }
  HeadSpec& h = m.head;
  m.trainer_version = "hndp rl train";
  m.dataset_id = "rl:" + info.task + ":" + info.method + ":" + std::to_string(info.env_steps);
  m.task = info.task;
  m.seed = info.seed;
  m.created_utc = trainer::UtcNow();
  if (p.kind == PolicyKind::kGaussianMlp) {
    // Per-step actions (schema v3, docs/MODEL.md): the vanilla head whose
    // plan is the joint path the mean actions command from the observed q,
    // y_t = q + action_scale (a_0 + ... + a_t).
    const int steps = p.action_steps;
    h = HeadSpec{};
    h.kind = HeadKind::kVanilla;
    h.points = steps;
    h.basis_size = steps;
    h.control_period = es.control_period;
    h.basis.assign(size_t(steps) * size_t(steps), 0.0f);
    for (int t = 0; t < steps; ++t)
      for (int k = 0; k <= t; ++k) h.basis[size_t(t) * size_t(steps) + size_t(k)] = 1.0f;
    h.traj_scale.assign(size_t(p.action_size), float(es.action_scale));
    return m;
  }
  h.kind = HeadKind::kNdp;
  h.points = p.dmp.points;
  h.n_basis = p.dmp.n_basis;
  h.substeps = p.dmp.substeps_per_point;
  h.a_x = p.dmp.a_x;
  h.a_z = p.dmp.a_z;
  h.tau = p.dmp.tau;
  h.forcing_scaled = p.dmp.forcing == ForcingMode::kScaled;
  h.control_period = p.control_period;
  h.goal_scale.assign(size_t(p.action_size), float(p.goal_scale));
  h.weight_scale.assign(size_t(p.action_size), float(p.weight_scale));
  return m;
}

void ExportPolicy(const PpoAgent& agent, const JacoEnv& env, const ExportInfo& info,
                  const std::string& path) {
  const Status s = WriteModelFile(PolicyModelSpec(agent, env, info), path);
  if (!s.ok()) throw ExportError(path + ": " + s.message());
}

}  // namespace hndp::rl
