#include "hndp/rl/policy_net.h"

#include <cmath>
#include <stdexcept>

namespace hndp::rl {

PolicySpec NdpPolicySpec(int observation_size, int action_size, double control_period,
                         double action_scale, int joint_position_offset, int joint_velocity_offset,
                         double a_z) {
  PolicySpec s;
  s.kind = PolicyKind::kNdp;
  s.observation_size = observation_size;
  s.action_size = action_size;
  s.dmp.dof = action_size;
  s.dmp.n_basis = 5;
  s.dmp.points = 5;
  s.dmp.substeps_per_point = 8;  // the public code: l = 35 // T + 1
  s.dmp.a_x = 1;
  s.dmp.a_z = a_z;
  s.dmp.tau = 1;
  s.dmp.forcing = ForcingMode::kScaled;
  s.control_period = control_period;
  s.action_scale = action_scale;
  s.joint_position_offset = joint_position_offset;
  s.joint_velocity_offset = joint_velocity_offset;
  s.goal_scale = s.dmp.points * action_scale;
  s.weight_scale = a_z * a_z / 4;
  s.output_gain = 0.1;
  return s;
}

PolicySpec MultiActionPolicySpec(int observation_size, int action_size, int steps) {
  PolicySpec s;
  s.observation_size = observation_size;
  s.action_size = action_size;
  s.action_steps = steps;
  return s;
}

std::string PolicySpecError(const PolicySpec& s) {
  if (s.observation_size < 1) return "policy: observation_size must be >= 1";
  if (s.action_size < 1) return "policy: action_size must be >= 1";
  for (int h : s.hidden)
    if (h < 1) return "policy: hidden layer sizes must be >= 1";
  if (!(s.output_gain >= 0) || !std::isfinite(s.output_gain))
    return "policy: output_gain must be finite and >= 0";
  if (s.kind == PolicyKind::kGaussianMlp)
    return s.action_steps >= 1 ? std::string() : "policy: action_steps must be >= 1";
  if (s.dmp.dof != s.action_size) return "policy: dmp.dof must equal action_size";
  if (const char* e = DmpSettingsError(s.dmp)) return std::string("policy: dmp: ") + e;
  if (!(s.control_period > 0)) return "policy: control_period must be > 0";
  if (!(s.action_scale > 0)) return "policy: action_scale must be > 0";
  if (!(s.goal_scale > 0) || !(s.weight_scale > 0))
    return "policy: goal_scale and weight_scale must be > 0";
  if (s.joint_position_offset < 0 || s.joint_position_offset + s.action_size > s.observation_size)
    return "policy: joint_position_offset + action_size exceeds observation_size";
  if (s.joint_velocity_offset < 0 || s.joint_velocity_offset + s.action_size > s.observation_size)
    return "policy: joint_velocity_offset + action_size exceeds observation_size";
  return {};
}

int DecisionSteps(const PolicySpec& spec) {
  return spec.kind == PolicyKind::kNdp ? spec.dmp.points : spec.action_steps;
}

int DecisionSize(const PolicySpec& spec) { return DecisionSteps(spec) * spec.action_size; }

namespace {

int MlpOutputSize(const PolicySpec& s) {
  if (const std::string e = PolicySpecError(s); !e.empty()) throw std::invalid_argument(e);
  return s.kind == PolicyKind::kNdp ? s.action_size * (s.dmp.n_basis + 1)
                                    : s.action_size * s.action_steps;
}

}  // namespace

template <typename S>
PolicyNet<S>::PolicyNet(const PolicySpec& spec)
    : spec_(spec), mlp_(spec.observation_size, spec.hidden, MlpOutputSize(spec)) {
  if (spec.kind == PolicyKind::kNdp)
    head_ = std::make_unique<trainer::nn::NdpHead<S>>(
        spec.dmp, spec.control_period, std::vector<float>(spec.action_size, float(spec.goal_scale)),
        std::vector<float>(spec.action_size, float(spec.weight_scale)));
}

template <typename S>
typename PolicyNet<S>::Workspace PolicyNet<S>::MakeWorkspace() const {
  Workspace ws;
  if (head_) {
    ws.head.push_back(head_->MakeWorkspace());
    ws.y.resize(size_t(spec_.dmp.points) * spec_.action_size);
    ws.dy.resize(ws.y.size());
    ws.y0.resize(size_t(spec_.action_size));
  }
  return ws;
}

template <typename S>
void PolicyNet<S>::RollOut(int b, const double* obs_raw, Workspace& ws) const {
  // NdpHead::Forward's decoding, with the goal offset from the double q (the
  // runtime's rounding) rather than from S(q).
  const double* raw = obs_raw + size_t(b) * spec_.observation_size;
  const double* q = raw + spec_.joint_position_offset;
  const double* dq = raw + spec_.joint_velocity_offset;
  const S* o = ws.out.data() + size_t(b) * mlp_.output_size();
  typename trainer::nn::NdpHead<S>::Workspace& h = ws.head[0];
  const int n = spec_.dmp.n_basis;
  const double k = head_->time_scale();
  for (int d = 0; d < spec_.action_size; ++d) {
    const S* od = o + d * (n + 1);
    ws.y0[d] = S(q[d]);
    h.dy0[d] = S(dq[d] / k);
    h.goal[d] = S(q[d] + double(head_->goal_scale()[d]) * double(od[0]));
    for (int i = 0; i < n; ++i) h.weights[d * n + i] = head_->weight_scale()[d] * od[1 + i];
  }
  h.map.Rollout(h.weights.data(), h.goal.data(), ws.y0.data(), h.dy0.data(), ws.y.data(), nullptr,
                nullptr);
}

template <typename S>
void PolicyNet<S>::Forward(const S* params, const S* obs_norm, const double* obs_raw, int batch,
                           Workspace& ws, S* mean) const {
  if (!head_) {
    mlp_.Forward(params, obs_norm, batch, ws.mlp, mean);
    return;
  }
  const int n_out = mlp_.output_size(), dof = spec_.action_size;
  const int traj = spec_.dmp.points * dof;
  ws.out.resize(size_t(batch) * n_out);
  mlp_.Forward(params, obs_norm, batch, ws.mlp, ws.out.data());
  const S inv_scale = S(1 / spec_.action_scale);
  for (int b = 0; b < batch; ++b) {
    RollOut(b, obs_raw, ws);
    const S* q = ws.y0.data();
    S* m = mean + size_t(b) * traj;
    for (int i = 0; i < traj; ++i) m[i] = (ws.y[i] - (i < dof ? q[i] : ws.y[i - dof])) * inv_scale;
  }
}

template <typename S>
void PolicyNet<S>::Backward(const S* params, const S* obs_norm, const double* obs_raw, int batch,
                            const S* dmean, Workspace& ws, S* dparams) const {
  if (!head_) {
    mlp_.Backward(params, obs_norm, batch, dmean, ws.mlp, dparams, nullptr);
    return;
  }
  const int n_out = mlp_.output_size(), dof = spec_.action_size;
  const int traj = spec_.dmp.points * dof;
  ws.dout.resize(size_t(batch) * n_out);
  const S inv_scale = S(1 / spec_.action_scale);
  for (int b = 0; b < batch; ++b) {
    // The head's Backward reads the goal and weights its Forward decoded.
    RollOut(b, obs_raw, ws);
    // a_k = (y_k - y_{k-1}) / scale: dL/dy_k = (dL/da_k - dL/da_{k+1}) / scale.
    const S* dm = dmean + size_t(b) * traj;
    for (int i = 0; i < traj; ++i)
      ws.dy[i] = (dm[i] - (i + dof < traj ? dm[i + dof] : S(0))) * inv_scale;
    head_->Backward(ws.dy.data(), nullptr, nullptr, ws.y0.data(), ws.head[0],
                    ws.dout.data() + size_t(b) * n_out);
  }
  mlp_.Backward(params, obs_norm, batch, ws.dout.data(), ws.mlp, dparams, nullptr);
}

template <typename S>
void PolicyNet<S>::Initialize(trainer::Rng& rng, S* params) const {
  mlp_.InitializeOrthogonal(rng, std::sqrt(2.0), spec_.output_gain, params);
}

template class PolicyNet<float>;
template class PolicyNet<double>;

}  // namespace hndp::rl
