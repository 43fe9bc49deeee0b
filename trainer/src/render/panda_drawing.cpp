// The Panda drawn the way a webcam sees it: white links, dark joints, grey hand.
#include "hndp/kinematics.h"
#include "hndp/trainer/render.h"

namespace hndp::trainer {

void DrawPandaArm(SceneCanvas& canvas, const RobotModel& robot, const double* q) {
  Pose frames[LinkFrameCount(kMaxJoints)];
  if (!LinkFrames(robot, q, frames)) return;
  auto origin = [&](int i) {
    return Eigen::Vector3d(frames[i].position[0], frames[i].position[1], frames[i].position[2]);
  };
  auto axis = [&](int i, int c) {
    return Eigen::Vector3d(frames[i].rotation[c], frames[i].rotation[3 + c],
                           frames[i].rotation[6 + c]);
  };
  const Rgb white(0.92, 0.92, 0.90), dark(0.18, 0.18, 0.2), grey(0.55, 0.56, 0.58);
  // Base pedestal.
  canvas.Capsule({0, 0, 0.0}, {0, 0, 0.14}, 0.075, dark);
  const int n = robot.dof;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d a = origin(i), b = origin(i + 1);
    if ((b - a).norm() > 1e-6) canvas.Capsule(a, b, 0.06, white);
    // Joint housings: short dark cylinders along each joint axis.
    const Eigen::Vector3d z = axis(i + 1, 2);
    canvas.Capsule(b - 0.05 * z, b + 0.05 * z, 0.062, i % 2 ? white : dark);
  }
  const Eigen::Vector3d flange = origin(n + 1), fz = axis(n + 1, 2);
  canvas.Capsule(origin(n), flange, 0.045, dark);
  // Hand: a grey body across the fingers' axis and two fingers (the Panda
  // hand's fingers open along the flange y axis rotated by -45 deg).
  const Eigen::Vector3d fx = axis(n + 1, 0), fy = axis(n + 1, 1);
  const Eigen::Vector3d across = (fy - fx).normalized();
  const Eigen::Vector3d palm = flange + 0.055 * fz;
  canvas.Capsule(palm - 0.09 * across, palm + 0.09 * across, 0.03, grey);
  for (double side : {-0.03, 0.03}) {
    canvas.Capsule(palm + side * across, palm + side * across + 0.05 * fz, 0.011, dark);
  }
}

}  // namespace hndp::trainer
