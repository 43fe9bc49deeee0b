// A joint-space trajectory as produced by the runtime and consumed by the
// firmware bridge and the safety check. A view: it owns nothing.
// Layout: row-major [point][joint], SI units (rad, rad/s, rad/s^2). C++17.
#ifndef HNDP_TRAJECTORY_H_
#define HNDP_TRAJECTORY_H_

namespace hndp {

struct TrajectoryView {
  int points = 0;                       // T
  int dof = 0;                          // joints per point
  double period = 0;                    // [s] time between points (0.02 at 50 Hz)
  const float* position = nullptr;      // T*dof, point j is at time (j+1)*period
  const float* velocity = nullptr;      // T*dof, may be null
  const float* acceleration = nullptr;  // T*dof, may be null

  float q(int point, int joint) const { return position[point * dof + joint]; }
};

}  // namespace hndp

#endif  // HNDP_TRAJECTORY_H_
