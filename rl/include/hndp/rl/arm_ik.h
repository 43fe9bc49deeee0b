// Inverse kinematics of the Jaco's grip centre on a JacoEnv's own model
// (damped least squares on MuJoCo's site Jacobians). The scripted reference
// controllers use it; it is not part of what the RL policies see.
#ifndef HNDP_RL_ARM_IK_H_
#define HNDP_RL_ARM_IK_H_

#include <array>
#include <optional>

#include "hndp/rl/jaco_env.h"

namespace hndp::rl {

// Where the hand should be: the grip centre's position, optionally the
// direction the hand points (its z axis, out of the palm; without it the
// orientation is free) and also the direction of the thumb (its x axis;
// without it the roll about z is free). World frame.
struct HandTarget {
  std::array<double, 3> position{};
  std::optional<std::array<double, 3>> z_axis = std::array<double, 3>{0, 0, -1};
  std::optional<std::array<double, 3>> x_axis;
};

struct IkResult {
  std::array<double, kArmJoints> q{};  // Kinova angles [rad], within the target limits
  double position_error = 0;           // [m]
  double angle_error = 0;              // [rad], between the requested and reached axes (0 if free)
  bool converged = false;              // both below the solver's tolerances
};

class ArmIk {
 public:
  explicit ArmIk(const JacoEnv& env);
  ~ArmIk();
  ArmIk(const ArmIk&) = delete;
  ArmIk& operator=(const ArmIk&) = delete;

  // Solves from `start` (6 arm angles); converged means within 1e-4 m and
  // 1e-3 rad.
  IkResult Solve(const HandTarget& target, const std::array<double, kArmJoints>& start) const;

  // The grip centre's position and rotation (row-major, columns = hand axes)
  // at arm angles `q`.
  void Forward(const std::array<double, kArmJoints>& q, std::array<double, 3>* position,
               std::array<double, 9>* rotation) const;

 private:
  const JacoEnv& env_;
  mjData* scratch_;
  std::array<int, kArmJoints> qpos_adr_{}, dof_adr_{};
  int site_ = -1;
};

}  // namespace hndp::rl

#endif  // HNDP_RL_ARM_IK_H_
