// Export of a trained policy of any method to a .hndp state-input model
// (docs/MODEL.md "State-input models", docs/RL.md "Export"): the observation
// normaliser's running mean and variance become the model's StateInput (same
// epsilon and clip), the MLP's dense + tanh layers are copied as they are,
// and the head is the NDP head with the policy's DMP settings and output
// scales (hndp, ndp; schema v2) or, for per-step actions (ppo, dnc, mppo;
// schema v3), the vanilla head whose plan is the joint path the mean actions
// command. Policy::InferState then computes the trainer's mean decision.
#ifndef HNDP_RL_POLICY_EXPORT_H_
#define HNDP_RL_POLICY_EXPORT_H_

#include <cstdint>
#include <stdexcept>
#include <string>

#include "hndp/model_builder.h"
#include "hndp/rl/jaco_env.h"
#include "hndp/rl/ppo_agent.h"

namespace hndp::rl {

// A policy that cannot be expressed (not of the env's sizes, or trained
// without observation normalisation), or a file that cannot be written.
struct ExportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The Jaco's commanded joints as the model's robot: j1..j6 and "fingers"
// (the one command the three fingers share), DH links zero (a state model
// runs no kinematics), position limits the env's target range, v_max the
// env's largest target rate (action_scale / control_period = 1 rad/s; a
// faster plan is clipped by the env), a_max / j_max unchecked for plan
// chunks (set to 100 rad/s^2 / 10000 rad/s^3).
RobotSpec JacoRobotSpec(const JacoEnv& env);

struct ExportInfo {
  std::string task, method;  // provenance: task, dataset_id "rl:<task>:<method>"
  uint64_t seed = 0;
  int64_t env_steps = 0;
};

// The model for `agent`, a policy trained on `env`'s task; ExportError if not.
ModelSpec PolicyModelSpec(const PpoAgent& agent, const JacoEnv& env, const ExportInfo& info);

// PolicyModelSpec, checked by loading it, written atomically.
void ExportPolicy(const PpoAgent& agent, const JacoEnv& env, const ExportInfo& info,
                  const std::string& path);

}  // namespace hndp::rl

#endif  // HNDP_RL_POLICY_EXPORT_H_
