#include "hndp/rl/rl_method.h"

namespace hndp::rl {

const std::vector<std::string>& RlMethodNames() {
  static const std::vector<std::string> names = {"hndp", "ndp", "ppo", "dnc", "mppo"};
  return names;
}

const char* RlMethodName(RlMethod method) {
  switch (method) {
    case RlMethod::kHndp:
      return "hndp";
    case RlMethod::kNdp:
      return "ndp";
    case RlMethod::kPpo:
      return "ppo";
    case RlMethod::kDnc:
      return "dnc";
    case RlMethod::kMultiPpo:
      return "mppo";
  }
  return "?";
}

bool ParseRlMethod(const std::string& name, RlMethod* method) {
  for (RlMethod m :
       {RlMethod::kHndp, RlMethod::kNdp, RlMethod::kPpo, RlMethod::kDnc, RlMethod::kMultiPpo}) {
    if (name == RlMethodName(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

bool UsesRegions(RlMethod method) { return method == RlMethod::kHndp || method == RlMethod::kDnc; }

bool IsNdpMethod(RlMethod method) { return method == RlMethod::kHndp || method == RlMethod::kNdp; }

PolicySpec MethodPolicySpec(RlMethod method, const EnvSpec& env) {
  // The plan length of the NDP and multi-action policies (NDP-PPO's T).
  constexpr int kDecisionSteps = 5;
  if (IsNdpMethod(method)) {
    return NdpPolicySpec(env.observation_size, env.action_size, env.control_period,
                         env.action_scale, env.joint_position_offset, env.joint_velocity_offset,
                         env.task == "throw" ? 5.0 : 25.0);
  }
  if (method == RlMethod::kMultiPpo)
    return MultiActionPolicySpec(env.observation_size, env.action_size, kDecisionSteps);
  PolicySpec p;
  p.kind = PolicyKind::kGaussianMlp;
  p.observation_size = env.observation_size;
  p.action_size = env.action_size;
  return p;
}

}  // namespace hndp::rl
