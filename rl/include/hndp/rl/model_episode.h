// An exported RL policy (.hndp, a state-input model) driving a simulated
// Jaco through the runtime (docs/RL.md, "Export"): every T steps
// Policy::InferState plans T joint positions from the observation, and each
// step executes the plan's increment a_k = (y_k - y_{k-1}) / action_scale
// (y_0 the observed joint positions), the trainer's decision in float as
// the trainer computes it.
#ifndef HNDP_RL_MODEL_EPISODE_H_
#define HNDP_RL_MODEL_EPISODE_H_

#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/model.h"
#include "hndp/policy.h"
#include "hndp/rl/env.h"
#include "hndp/rl/rollout.h"

namespace hndp::rl {

// A model that does not fit the env (input kind, observation size, dof,
// joint offsets) or a runtime failure; the message names the field.
struct ModelEnvError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ModelController {
 public:
  // Throws ModelEnvError when the model does not fit `spec`.
  ModelController(std::shared_ptr<const Model> model, const EnvSpec& spec);
  ~ModelController();

  // A new episode: the next Act plans.
  void Restart() { step_ = 0; }
  // The action for this step (spec.action_size values).
  void Act(std::span<const double> observation, std::span<double> action);
  // Plans the runtime's safety check flagged (kUnsafeTrajectory: faster than
  // the env's target rate, or outside its range); the env clips them, so
  // they are executed as the trainer's would be.
  int unsafe_plans() const { return unsafe_plans_; }
  int plans() const { return plans_; }

 private:
  EnvSpec spec_;
  std::unique_ptr<Policy> policy_;
  std::vector<float> actions_;  // [T][action_size] of the current plan
  int points_ = 0, step_ = 0, unsafe_plans_ = 0, plans_ = 0;
};

// One episode at `context`: the return, the last step's success.
EpisodeStats RunModelEpisode(ModelController& controller, Env& env,
                             std::span<const double> context);

}  // namespace hndp::rl

#endif  // HNDP_RL_MODEL_EPISODE_H_
