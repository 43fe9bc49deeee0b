// Cubic Hermite interpolation of a trajectory, so a 50 Hz plan can be
// streamed at up to 1 kHz without steps. Knot 0 is the start state (at
// rest); trajectory point i sits at time (i+1)*period (TrajectoryView).
// Tangents: the trajectory's velocities when present, else central
// differences; zero at the start and at the final point (at rest).
#pragma once

#include "hndp/trajectory.h"

namespace hndp::bridge {

class HermiteSampler {
 public:
  // `start` holds view.dof positions (the measured joint state).
  void Reset(const TrajectoryView& view, const double* start);
  double duration() const { return view_.points * view_.period; }
  // Knots needed to evaluate at time t (the last knot index touched), for
  // producers that publish points progressively.
  int KnotsNeeded(double t) const;
  // q[0..dof) at time t in [0, duration()]; clamps outside.
  void Sample(double t, double* q) const;

 private:
  double Knot(int k, int j) const;
  double Tangent(int k, int j) const;
  TrajectoryView view_{};
  double start_[16] = {};
};

}  // namespace hndp::bridge
