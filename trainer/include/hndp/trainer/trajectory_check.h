// Does a joint trajectory respect the robot's limits? The same question the
// runtime's safety check and libfranka ask: positions inside [q_min, q_max],
// and velocity, acceleration and jerk by finite differences at the control
// period inside their limits — with the robot at rest before the start
// (three copies of start_q) and after the end (three copies of the last
// point), so a motion that does not start or end at rest fails on the
// acceleration/jerk it would take to get there.
#pragma once

#include <string>
#include <vector>

#include "hndp/robot.h"
#include "hndp/trainer/task.h"

namespace hndp::trainer {

struct LimitCheck {
  bool ok = true;
  // ok = path_ok && rates_ok. The path: right shape, finite, every position
  // inside its range (what a judge still asks with its rate-limit check off,
  // Task::SetRateLimitCheck). The rates: velocity, acceleration and jerk,
  // rest before and after included (not measured, so true, for a path of
  // the wrong shape or with NaN).
  bool path_ok = true, rates_ok = true;
  // One line per violated quantity and joint, worst case first, e.g.
  // "j2 acceleration 9.10 rad/s^2 at t=0.46 s exceeds 7.50".
  std::vector<std::string> violations;
  // Worst ratio |value| / limit over all joints per quantity (1 = at the limit).
  double position_ratio = 0, velocity_ratio = 0, acceleration_ratio = 0, jerk_ratio = 0;
  // Largest joint velocity of the last step (rest check) [rad/s].
  double final_speed = 0;
};

// `start_q` holds robot.dof values. A trajectory of the wrong dof, empty, or
// with NaN/Inf is a violation, not an exception.
LimitCheck CheckJointLimits(const RobotModel& robot, const double* start_q,
                            const JointTrajectory& trajectory);

// Every judge's limit step: CheckJointLimits, its ratios and rate_limits_ok
// (1/0) added to v->metrics; false, with the worst violation as v's reason,
// when the trajectory is refused (with check_rates off, only for its path).
bool PassesJointLimits(const RobotModel& robot, const double* start_q,
                       const JointTrajectory& trajectory, bool check_rates, Verdict* v);

}  // namespace hndp::trainer
