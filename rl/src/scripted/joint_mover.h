// Shared by the scripted controllers: actions that move the joint targets
// toward a goal as fast as the action scale allows.
#ifndef HNDP_RL_SRC_SCRIPTED_JOINT_MOVER_H_
#define HNDP_RL_SRC_SCRIPTED_JOINT_MOVER_H_

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

#include "hndp/rl/arm_ik.h"
#include "hndp/rl/jaco_env.h"

namespace hndp::rl {

// Arm actions that bring the targets to `goal` (6 angles) as fast as the
// action scale allows; returns the largest remaining target distance [rad]
// after this step. Each joint goes at its own full speed, or, `synchronized`,
// all joints slow down with the one that has furthest to go, so the targets
// move along the straight joint-space line.
inline double MoveArmToward(const JacoEnv& env, const std::array<double, kArmJoints>& goal,
                            std::span<double> action, bool synchronized = false) {
  const double scale = env.spec().action_scale;
  double largest = 0;
  for (int j = 0; j < kArmJoints; ++j) {
    largest = std::max(largest, std::abs(goal[size_t(j)] - env.joint_targets()[size_t(j)]));
  }
  const double slow = synchronized && largest > scale ? scale / largest : 1.0;
  double left = 0;
  for (int j = 0; j < kArmJoints; ++j) {
    const double delta = goal[size_t(j)] - env.joint_targets()[size_t(j)];
    action[size_t(j)] = std::clamp(slow * delta / scale, -1.0, 1.0);
    left = std::max(left, std::abs(delta - scale * action[size_t(j)]));
  }
  return left;
}

// The finger action toward command `goal` [rad].
inline double FingerToward(const JacoEnv& env, double goal) {
  return std::clamp((goal - env.joint_targets()[kArmJoints]) / env.spec().action_scale, -1.0, 1.0);
}

// The largest distance between the arm's joints and their targets [rad]:
// how far the servos still lag.
inline double ArmLag(const JacoEnv& env) {
  const auto q = env.JointPositions();
  double lag = 0;
  for (int j = 0; j < kArmJoints; ++j) {
    lag = std::max(lag, std::abs(q[size_t(j)] - env.joint_targets()[size_t(j)]));
  }
  return lag;
}

// Arm actions that move the commanded grip centre along the straight line to
// `goal` (at most `step` metres this control period, orientation as the goal
// asks), so that the hand does not sweep through the floor as a joint-space
// move can. Returns the commanded grip centre's distance to the goal [m].
double MoveHandToward(const JacoEnv& env, const ArmIk& ik, const HandTarget& goal, double step,
                      std::span<double> action);

}  // namespace hndp::rl

#endif  // HNDP_RL_SRC_SCRIPTED_JOINT_MOVER_H_
