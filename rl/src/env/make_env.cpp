#include <string>
#include <vector>

#include "hndp/rl/env.h"
#include "hndp/rl/jaco_env.h"
#include "tasks.h"

namespace hndp::rl {

EnvSpec TaskSpec(const std::string& task, const std::vector<ObservationField>& task_fields,
                 const std::vector<std::string>& context_names, const std::vector<double>& low,
                 const std::vector<double>& high) {
  EnvSpec spec;
  spec.task = task;
  spec.action_size = kCommands;
  spec.episode_steps = 50;
  spec.control_period = 0.05;
  spec.action_scale = 0.05;
  spec.joint_position_offset = kJointPositionOffset;
  spec.joint_velocity_offset = kJointVelocityOffset;
  spec.observation_fields = {{"joint_position", kJointPositionOffset, kCommands},
                             {"joint_velocity", kJointVelocityOffset, kCommands},
                             {"finger_centre", kFingerCentreOffset, 3}};
  int offset = kTaskObservationOffset;
  for (ObservationField f : task_fields) {
    f.offset = offset;
    offset += f.size;
    spec.observation_fields.push_back(f);
  }
  spec.observation_size = offset;
  spec.context_size = int(context_names.size());
  spec.context_names = context_names;
  spec.context_low = low;
  spec.context_high = high;
  return spec;
}

const std::vector<std::string>& TaskNames() {
  static const std::vector<std::string> names = {"throw", "pick", "catch"};
  return names;
}

std::unique_ptr<JacoEnv> MakeJacoEnv(const std::string& task, uint64_t seed) {
  if (task == "throw") return MakeThrowEnv(seed);
  if (task == "pick") return MakePickEnv(seed);
  if (task == "catch") return MakeCatchEnv(seed);
  throw EnvError("rl: unknown task '" + task + "' (throw, pick or catch)");
}

std::unique_ptr<Env> MakeEnv(const std::string& task, uint64_t seed) {
  return MakeJacoEnv(task, seed);
}

}  // namespace hndp::rl
