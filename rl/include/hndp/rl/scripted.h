// Hand-coded reference controllers, one per task (no learning): they show the
// scenes are solvable, so that an RL policy that fails has failed on its own
// (docs/RL.md, "Scripted controllers", has what each solves). They read the
// simulation directly (object positions, the context), which a policy cannot.
#ifndef HNDP_RL_SCRIPTED_H_
#define HNDP_RL_SCRIPTED_H_

#include <memory>
#include <span>

#include "hndp/rl/jaco_env.h"

namespace hndp::rl {

class ScriptedController {
 public:
  virtual ~ScriptedController() = default;
  // Plans the episode; call after env.Reset.
  virtual void Reset(const JacoEnv& env) = 0;
  // The next action (action_size values in [-1, 1]).
  virtual void Act(const JacoEnv& env, std::span<double> action) = 0;
};

// The controller for env's task.
std::unique_ptr<ScriptedController> MakeScriptedController(const JacoEnv& env);

}  // namespace hndp::rl

#endif  // HNDP_RL_SCRIPTED_H_
