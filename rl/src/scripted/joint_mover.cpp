#include "joint_mover.h"

#include <cmath>

namespace hndp::rl {

double MoveHandToward(const JacoEnv& env, const ArmIk& ik, const HandTarget& goal, double step,
                      std::span<double> action) {
  std::array<double, kArmJoints> commanded;
  std::copy(env.joint_targets().begin(), env.joint_targets().begin() + kArmJoints,
            commanded.begin());
  std::array<double, 3> at;
  ik.Forward(commanded, &at, nullptr);
  const double dx = goal.position[0] - at[0], dy = goal.position[1] - at[1],
               dz = goal.position[2] - at[2];
  const double distance = std::sqrt(dx * dx + dy * dy + dz * dz);
  HandTarget next = goal;
  if (distance > step) {
    const double f = step / distance;
    next.position = {at[0] + f * dx, at[1] + f * dy, at[2] + f * dz};
  }
  MoveArmToward(env, ik.Solve(next, commanded).q, action, /*synchronized=*/true);
  return distance;
}

}  // namespace hndp::rl
