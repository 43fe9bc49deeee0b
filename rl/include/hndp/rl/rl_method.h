// The RL methods compared in the paper's Fig. 7 (docs/RL.md, "Training
// runs"), each a policy kind and a learning loop over the rl/learn classes:
//
//   hndp  H-NDP: one local NDP-PPO policy per region (+ alpha KL to the
//         global), a global NDP trained by PPO + L_BC to the locals, K times
//   ndp   NDP-PPO, one global policy
//   ppo   PPO with a per-step Gaussian policy
//   dnc   PPO-DnC: local PPO policies per region distilled into a global one
//   mppo  multi-action PPO (the NDP paper's baseline): T actions per decision
#ifndef HNDP_RL_RL_METHOD_H_
#define HNDP_RL_RL_METHOD_H_

#include <string>
#include <vector>

#include "hndp/rl/env.h"
#include "hndp/rl/policy_net.h"

namespace hndp::rl {

enum class RlMethod { kHndp, kNdp, kPpo, kDnc, kMultiPpo };

// "hndp", "ndp", "ppo", "dnc", "mppo" (the paper's order, then multi-action).
const std::vector<std::string>& RlMethodNames();
const char* RlMethodName(RlMethod method);
// False for an unknown name.
bool ParseRlMethod(const std::string& name, RlMethod* method);

// Regions and a local/global loop (hndp, dnc).
bool UsesRegions(RlMethod method);
// Its policy is an NDP (hndp, ndp); every method exports to .hndp.
bool IsNdpMethod(RlMethod method);

// The policy each method trains on `env`: NDP-PPO's settings
// (NdpPolicySpec, a_z 5 for throwing as the public run_rl.sh, else 25),
// a per-step Gaussian MLP, or T = 5 actions per decision; 2 x 100 tanh.
PolicySpec MethodPolicySpec(RlMethod method, const EnvSpec& env);

}  // namespace hndp::rl

#endif  // HNDP_RL_RL_METHOD_H_
