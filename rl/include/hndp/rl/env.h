// A reinforcement-learning environment: one of the simulated Jaco tasks
// (throw, pick, catch) the RL policies act in (docs/RL.md).
//
// One episode: Reset at a context (the task's randomised element: the goal
// box position, the cube's start, the ball's start), then Step with an action
// per control period until StepResult::done. Actions are joint-target deltas:
// q_target = clip(q_target + action_scale * a) per commanded joint.
//
// The observation is a flat state vector; the commanded joints' positions and
// velocities sit at fixed offsets in it, so that a dynamical-system policy
// (NDP) can start its plan at the current state from the observation alone
// (the exported runtime policy sees nothing else).
#ifndef HNDP_RL_ENV_H_
#define HNDP_RL_ENV_H_

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace hndp::rl {

// Input an environment rejects: an unknown task, a context outside its range,
// an action or context of the wrong size or not finite, missing or malformed
// MJCF assets. The message names the task and the field.
struct EnvError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One named slice of the observation vector (docs/RL.md has the table).
struct ObservationField {
  std::string name;  // e.g. "joint_position", "finger_centre", "cube_position"
  int offset = 0;
  int size = 0;
};

struct EnvSpec {
  std::string task;              // "throw", "pick", "catch"
  int observation_size = 0;
  int action_size = 0;           // commanded joints (6 arm hinges + 1 shared finger command)
  int episode_steps = 50;        // 2.5 s at 20 Hz
  double control_period = 0.05;  // [s] between steps
  double action_scale = 0.05;    // [rad] per unit action
  // Offsets into the observation of the commanded joints' positions and
  // velocities (action_size values each, in action order).
  int joint_position_offset = 0;
  int joint_velocity_offset = 0;
  // The randomised element and its documented range (uniform).
  int context_size = 0;
  std::vector<double> context_low, context_high;
  std::vector<std::string> context_names;  // e.g. {"goal_y"}, for logs and docs
  // Every observation value belongs to exactly one field, in order.
  std::vector<ObservationField> observation_fields;
};

struct StepResult {
  double reward = 0;
  bool done = false;     // the episode is over (time limit)
  bool success = false;  // the task's success criterion holds now
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvSpec& spec() const = 0;

  // Starts an episode at `context` (spec().context_size values in range) and
  // writes the first observation (spec().observation_size values).
  virtual void Reset(std::span<const double> context, std::span<double> observation) = 0;

  // Applies one action (spec().action_size values, clipped to [-1, 1]), runs
  // the physics for one control period, writes the next observation.
  virtual StepResult Step(std::span<const double> action, std::span<double> observation) = 0;
};

// "throw", "pick" or "catch"; an unknown name is a user-input error naming it.
// `seed` drives whatever the task randomises within an episode.
std::unique_ptr<Env> MakeEnv(const std::string& task, uint64_t seed);

// The task names MakeEnv knows, in the paper's order.
const std::vector<std::string>& TaskNames();

}  // namespace hndp::rl

#endif  // HNDP_RL_ENV_H_
