// Board geometry and the pen on the Panda (see pen_writing.h).
#include <cmath>

#include "hndp/kinematics.h"
#include "hndp/trainer/writing/pen_writing.h"

namespace hndp::trainer::writing {

WritingBoard WritingBoard::FromPose(const ObjectPose& pose) {
  WritingBoard b;
  b.centre = Eigen::Vector3d(pose.x, pose.y, pose.z);
  b.yaw = pose.yaw;
  return b;
}

ObjectPose WritingBoard::Pose() const { return {centre.x(), centre.y(), centre.z(), yaw}; }

Eigen::Vector3d WritingBoard::U() const { return {std::sin(yaw), -std::cos(yaw), 0}; }
Eigen::Vector3d WritingBoard::V() const { return Eigen::Vector3d::UnitZ(); }
Eigen::Vector3d WritingBoard::N() const { return {-std::cos(yaw), -std::sin(yaw), 0}; }

Eigen::Vector3d WritingBoard::Point(double u, double v, double d) const {
  return centre + u * U() + v * V() + d * N();
}

Eigen::Quaterniond WritingBoard::PenOrientation() const {
  Eigen::Matrix3d r;
  const Eigen::Vector3d z = -N(), y = V();
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return Eigen::Quaterniond(r);
}

bool WritingBoard::Inside(double u, double v) const {
  return std::abs(u) <= width / 2 && std::abs(v) <= height / 2;
}

RobotModel PenRobot() {
  RobotModel r = PandaRobot();
  // Tool axes in the flange frame. The Panda hand is mounted -45 deg about
  // the flange z; the pen lies across the fingers along the hand's x
  // (forward at home): tool z = hand x, tool y = -flange z, tool x = y x z.
  const double c = std::sqrt(0.5);
  const Eigen::Vector3d z(c, -c, 0), y(0, 0, -1);
  const Eigen::Vector3d x = y.cross(z);
  for (int i = 0; i < 3; ++i) {
    r.tool.rotation[i * 3 + 0] = x[i];
    r.tool.rotation[i * 3 + 1] = y[i];
    r.tool.rotation[i * 3 + 2] = z[i];
  }
  const Eigen::Vector3d tip = kFingertipDepth * Eigen::Vector3d::UnitZ() + kPenForward * z;
  for (int i = 0; i < 3; ++i) r.tool.position[i] = tip[i];
  return r;
}

}  // namespace hndp::trainer::writing
