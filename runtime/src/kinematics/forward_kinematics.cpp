#include <cmath>

#include "hndp/kinematics.h"

namespace hndp {

Pose Compose(const Pose& a, const Pose& b) noexcept {
  Pose c;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      c.rotation[r * 3 + k] = a.rotation[r * 3 + 0] * b.rotation[0 * 3 + k] +
                              a.rotation[r * 3 + 1] * b.rotation[1 * 3 + k] +
                              a.rotation[r * 3 + 2] * b.rotation[2 * 3 + k];
    }
    c.position[r] = a.rotation[r * 3 + 0] * b.position[0] + a.rotation[r * 3 + 1] * b.position[1] +
                    a.rotation[r * 3 + 2] * b.position[2] + a.position[r];
  }
  return c;
}

Pose DhTransform(const DhLink& link, double q) noexcept {
  const double ct = std::cos(q + link.theta_offset), st = std::sin(q + link.theta_offset);
  const double ca = std::cos(link.alpha), sa = std::sin(link.alpha);
  // Rot_x(alpha) Trans_x(a) Rot_z(theta) Trans_z(d), multiplied out (Craig eq. 3.6).
  Pose p;
  p.rotation[0] = ct;
  p.rotation[1] = -st;
  p.rotation[2] = 0;
  p.rotation[3] = st * ca;
  p.rotation[4] = ct * ca;
  p.rotation[5] = -sa;
  p.rotation[6] = st * sa;
  p.rotation[7] = ct * sa;
  p.rotation[8] = ca;
  p.position[0] = link.a;
  p.position[1] = -sa * link.d;
  p.position[2] = ca * link.d;
  return p;
}

namespace {

bool ValidInput(const RobotModel& robot, const double* q) noexcept {
  if (robot.dof < 1 || robot.dof > kMaxJoints || q == nullptr) return false;
  for (int i = 0; i < robot.dof; ++i) {
    if (!std::isfinite(q[i])) return false;
  }
  return true;
}

}  // namespace

bool LinkFrames(const RobotModel& robot, const double* q, Pose* frames) noexcept {
  if (frames == nullptr || !ValidInput(robot, q)) return false;
  frames[0] = Pose{};
  for (int i = 0; i < robot.dof; ++i) {
    frames[i + 1] = Compose(frames[i], DhTransform(robot.links[i], q[i]));
  }
  frames[robot.dof + 1] = Compose(frames[robot.dof], robot.flange);
  frames[robot.dof + 2] = Compose(frames[robot.dof + 1], robot.tool);
  return true;
}

bool ForwardKinematics(const RobotModel& robot, const double* q, Pose* tool_pose,
                       Pose* flange_pose) noexcept {
  if (!ValidInput(robot, q)) return false;
  Pose t;
  for (int i = 0; i < robot.dof; ++i) t = Compose(t, DhTransform(robot.links[i], q[i]));
  const Pose flange = Compose(t, robot.flange);
  if (flange_pose != nullptr) *flange_pose = flange;
  if (tool_pose != nullptr) *tool_pose = Compose(flange, robot.tool);
  return true;
}

bool ToolJacobian(const RobotModel& robot, const double* q, double* jacobian,
                  Pose* tool_pose) noexcept {
  if (jacobian == nullptr || !ValidInput(robot, q)) return false;
  Pose frames[LinkFrameCount(kMaxJoints)];
  LinkFrames(robot, q, frames);
  const int n = robot.dof;
  const Pose& tool = frames[n + 2];
  for (int i = 0; i < n; ++i) {
    // Modified DH: joint i+1 rotates about the z axis of frame i+1.
    const Pose& f = frames[i + 1];
    const double z[3] = {f.rotation[2], f.rotation[5], f.rotation[8]};
    const double r[3] = {tool.position[0] - f.position[0], tool.position[1] - f.position[1],
                         tool.position[2] - f.position[2]};
    jacobian[0 * n + i] = z[1] * r[2] - z[2] * r[1];
    jacobian[1 * n + i] = z[2] * r[0] - z[0] * r[2];
    jacobian[2 * n + i] = z[0] * r[1] - z[1] * r[0];
    jacobian[3 * n + i] = z[0];
    jacobian[4 * n + i] = z[1];
    jacobian[5 * n + i] = z[2];
  }
  if (tool_pose != nullptr) *tool_pose = tool;
  return true;
}

}  // namespace hndp
