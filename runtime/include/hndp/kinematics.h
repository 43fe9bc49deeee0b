// Forward kinematics of a serial chain in Craig's modified DH convention,
// and the Franka Emika Panda model (kinematics + joint limits).
//
// Everything here is allocation-free, noexcept and lock-free: the runtime
// calls it inside infer() to compute the end-effector position fed to the
// network, and the trainer calls it to judge simulated rollouts. C++17.
//
// Frames: frame 0 is the robot base (Panda: z up, x forward, table plane at
// z = 0 in the simulated tasks). Frame i (i = 1..dof) is attached to link i
// after joint i. The flange frame follows frame dof by RobotModel::flange,
// the tool centre point (TCP) follows the flange by RobotModel::tool.
#ifndef HNDP_KINEMATICS_H_
#define HNDP_KINEMATICS_H_

#include "hndp/robot.h"

namespace hndp {

inline constexpr int kPandaDof = 7;

// The home pose used as the start of every simulated task.
inline constexpr double kPandaHome[kPandaDof] = {0.0,
                                                 -0.78539816339744831,
                                                 0.0,
                                                 -2.3561944901923448,
                                                 0.0,
                                                 1.5707963267948966,
                                                 0.78539816339744831};

// Franka's published modified-DH parameters, flange d = 0.107 m, identity
// tool, and the limits of libfranka's rate_limiting.h / Franka's
// control-parameters page (position, velocity, acceleration, jerk).
RobotModel PandaRobot() noexcept;
// The name a model and a dataset give that robot.
inline constexpr const char* kPandaRobotName = "franka_panda";

// a * b (apply b in a's frame).
Pose Compose(const Pose& a, const Pose& b) noexcept;

// The transform of one modified-DH link at joint angle q:
// Rot_x(alpha) * Trans_x(a) * Rot_z(q + theta_offset) * Trans_z(d).
Pose DhTransform(const DhLink& link, double q) noexcept;

// Tool (TCP) pose in the base frame at joint angles q[0..dof-1]; optionally
// also the flange pose. Returns false (outputs untouched) if dof is outside
// [1, kMaxJoints], q is null or holds a non-finite value.
bool ForwardKinematics(const RobotModel& robot, const double* q, Pose* tool_pose,
                       Pose* flange_pose = nullptr) noexcept;

// Number of frames LinkFrames writes: the base, one per joint, flange, tool.
constexpr int LinkFrameCount(int dof) noexcept { return dof + 3; }

// All frames along the chain, base first: frames[0] = base (identity),
// frames[i] = frame of link i (i = 1..dof), frames[dof+1] = flange,
// frames[dof+2] = tool. `frames` must hold LinkFrameCount(dof) poses. Used to
// draw the arm and to check link positions against obstacles.
bool LinkFrames(const RobotModel& robot, const double* q, Pose* frames) noexcept;

// Geometric Jacobian of the tool point in the base frame: row-major 6 x dof,
// rows 0..2 linear velocity [m/s per rad/s], rows 3..5 angular velocity.
// `jacobian` must hold 6*dof doubles. Same failure rules as ForwardKinematics.
bool ToolJacobian(const RobotModel& robot, const double* q, double* jacobian,
                  Pose* tool_pose = nullptr) noexcept;

}  // namespace hndp

#endif  // HNDP_KINEMATICS_H_
