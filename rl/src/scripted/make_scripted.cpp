#include <stdexcept>

#include "scripted_tasks.h"

namespace hndp::rl {

std::unique_ptr<ScriptedController> MakeScriptedController(const JacoEnv& env) {
  const std::string& task = env.spec().task;
  if (task == "throw") return MakeScriptedThrow();
  if (task == "pick") return MakeScriptedPick();
  if (task == "catch") return MakeScriptedCatch();
  throw EnvError("rl: no scripted controller for task '" + task + "'");
}

}  // namespace hndp::rl
