// The robot as the runtime sees it: kinematic chain (Craig's modified
// Denavit-Hartenberg convention, as Franka documents the Panda) and per-joint
// limits. Plain data, fixed capacity, no allocation: safe on a controller.
// C++17.
#ifndef HNDP_ROBOT_H_
#define HNDP_ROBOT_H_

namespace hndp {

inline constexpr int kMaxJoints = 16;

// One link in modified DH (Craig): the transform from frame i-1 to frame i is
// Rot_x(alpha) * Trans_x(a) * Rot_z(theta + theta_offset) * Trans_z(d).
struct DhLink {
  double a = 0;             // [m]   a_{i-1}
  double d = 0;             // [m]   d_i
  double alpha = 0;         // [rad] alpha_{i-1}
  double theta_offset = 0;  // [rad] added to the joint angle
};

// Per-joint limits, SI units. Jerk limits matter: libfranka rejects motions
// that exceed them, and so does the runtime's safety check.
struct JointLimits {
  double q_min = 0, q_max = 0;  // [rad]
  double v_max = 0;             // [rad/s]   |velocity|
  double a_max = 0;             // [rad/s^2] |acceleration|
  double j_max = 0;             // [rad/s^3] |jerk|
};

// A rigid transform: row-major 3x3 rotation and a translation [m].
struct Pose {
  double rotation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double position[3] = {0, 0, 0};
};

struct RobotModel {
  int dof = 0;
  DhLink links[kMaxJoints];
  JointLimits limits[kMaxJoints];
  // Fixed transforms after the last joint: flange (e.g. Panda d = 0.107 m)
  // and the tool centre point relative to the flange (spoon tip, pen, cup lip).
  Pose flange;
  Pose tool;
};

}  // namespace hndp

#endif  // HNDP_ROBOT_H_
