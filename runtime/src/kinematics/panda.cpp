// Franka Emika Panda: modified DH parameters from Franka's robot and
// interface specifications, limits from libfranka's rate_limiting.h.
#include "hndp/constants.h"
#include "hndp/kinematics.h"

namespace hndp {

RobotModel PandaRobot() noexcept {
  RobotModel r;
  r.dof = kPandaDof;
  //                 a        d      alpha
  const DhLink dh[kPandaDof] = {
      {0.0, 0.333, 0.0, 0.0},      {0.0, 0.0, -kPi / 2, 0.0},       {0.0, 0.316, kPi / 2, 0.0},
      {0.0825, 0.0, kPi / 2, 0.0}, {-0.0825, 0.384, -kPi / 2, 0.0}, {0.0, 0.0, kPi / 2, 0.0},
      {0.088, 0.0, kPi / 2, 0.0},
  };
  const double q_min[kPandaDof] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  const double q_max[kPandaDof] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  const double v_max[kPandaDof] = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
  const double a_max[kPandaDof] = {15, 7.5, 10, 12.5, 15, 20, 20};
  const double j_max[kPandaDof] = {7500, 3750, 5000, 6250, 7500, 10000, 10000};
  for (int i = 0; i < kPandaDof; ++i) {
    r.links[i] = dh[i];
    r.limits[i] = JointLimits{q_min[i], q_max[i], v_max[i], a_max[i], j_max[i]};
  }
  r.flange.position[2] = 0.107;  // flange is 0.107 m along z7, no rotation
  return r;
}

}  // namespace hndp
