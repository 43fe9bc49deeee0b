// Inverse kinematics for the simulated experts (trainer only): damped least
// squares on the tool pose with joint-limit avoidance in the null space, and
// path tracking seeded by the previous solution (so the joint trajectory is
// continuous and the 7th DoF does not jump between branches).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "hndp/robot.h"
#include "hndp/trainer/min_jerk.h"
#include "hndp/trainer/task.h"

namespace hndp::trainer {

struct IkOptions {
  int max_iterations = 200;
  double damping = 0.02;                // lambda of (J J^T + lambda^2 I)
  double position_tolerance = 1e-6;     // [m]
  double orientation_tolerance = 1e-5;  // [rad]
  double null_space_gain = 0.2;         // pull toward `rest` / limit centre
  double limit_margin = 0.05;           // [rad] keep at least this far from q_min/q_max
  double max_step = 0.2;                // [rad] per iteration and joint
  // TrackCartesianPath only: null-space steps (of null_space_gain) per
  // control period, taken before a pose-only solve, and the largest joint
  // speed they may cause.
  int null_space_steps = 3;
  double max_null_space_speed = 0.5;  // [rad/s]
  // The null-space step is scaled by v / (v + null_space_reference_speed),
  // v = tool speed [m/s] + null_space_length [m] * angular speed [rad/s]:
  // no self-motion while the tool is at rest.
  double null_space_reference_speed = 0.05;  // [m/s]
  double null_space_length = 0.1;            // [m]
};

// Conversions between the runtime's plain Pose and Eigen.
Eigen::Isometry3d ToEigen(const Pose& pose);
Pose FromEigen(const Eigen::Isometry3d& t);

// Solves the tool pose starting from `seed` (rad, robot.dof values); the null
// space pulls toward `rest` (nullptr: the seed) while staying inside the
// limits minus the margin. Writes the best solution to `q` and returns true
// if it is within the tolerances.
bool SolveIk(const RobotModel& robot, const Eigen::Isometry3d& target, const double* seed,
             const double* rest, double* q, const IkOptions& options = {});

// Tracks a sampled Cartesian path: point k is solved from point k-1 moved
// by options.null_space_steps null-space steps toward start_q (rate-limited
// to max_null_space_speed), so the self-motion is continuous in time.
// Throws std::runtime_error naming the sample and the residual if IK fails.
JointTrajectory TrackCartesianPath(const RobotModel& robot, const double* start_q,
                                   const std::vector<CartesianSample>& path, double period,
                                   const IkOptions& options = {});

}  // namespace hndp::trainer
