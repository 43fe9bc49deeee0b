// Minimum-jerk Cartesian motion for the simulated experts: straight-line
// position segments and slerp orientation segments, both timed by the
// quintic s(u) = 10u^3 - 15u^4 + 6u^5 (Flash & Hogan 1985), so every segment
// starts and ends with zero velocity and acceleration.
#pragma once

#include <Eigen/Geometry>
#include <vector>

namespace hndp::trainer {

// Normalised minimum-jerk profile on u in [0, 1] (clamped outside).
double MinJerk(double u);

// A tool pose to reach at the end of a segment lasting `duration` seconds.
// duration 0 is not allowed; hold a pose by repeating it.
struct CartesianWaypoint {
  Eigen::Vector3d position;
  Eigen::Quaterniond orientation;
  double duration = 1.0;  // [s]
};

struct CartesianSample {
  Eigen::Vector3d position;
  Eigen::Quaterniond orientation;
};

// Samples start → waypoints[0] → waypoints[1] ... at `period`, point k at
// time (k+1)*period, padded with the final pose up to `points` samples.
// Throws std::invalid_argument if the segments need more than `points`
// samples or a duration is not positive.
std::vector<CartesianSample> MinJerkCartesianPath(const CartesianSample& start,
                                                  const std::vector<CartesianWaypoint>& waypoints,
                                                  double period, int points);

}  // namespace hndp::trainer
