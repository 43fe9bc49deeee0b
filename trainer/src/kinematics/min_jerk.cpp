#include "hndp/trainer/min_jerk.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hndp::trainer {

double MinJerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

std::vector<CartesianSample> MinJerkCartesianPath(const CartesianSample& start,
                                                  const std::vector<CartesianWaypoint>& waypoints,
                                                  double period, int points) {
  if (!(period > 0) || points <= 0) throw std::invalid_argument("period and points must be > 0");
  std::vector<CartesianSample> out;
  out.reserve(points);
  CartesianSample from = start;
  double t0 = 0;  // start time of the current segment
  int k = 0;      // next sample, at time (k+1)*period
  for (size_t s = 0; s < waypoints.size(); ++s) {
    const CartesianWaypoint& w = waypoints[s];
    if (!(w.duration > 0)) {
      throw std::invalid_argument("waypoint " + std::to_string(s) + ": duration must be > 0");
    }
    Eigen::Quaterniond q_to = w.orientation.normalized();
    // Shortest way round.
    if (from.orientation.dot(q_to) < 0) q_to.coeffs() = -q_to.coeffs();
    const double t1 = t0 + w.duration;
    for (; (k + 1) * period <= t1 + 1e-9; ++k) {
      if (k >= points) {
        throw std::invalid_argument("waypoints last " + std::to_string(t1) + " s, more than " +
                                    std::to_string(points) + " points at " +
                                    std::to_string(period) + " s");
      }
      const double s_u = MinJerk(((k + 1) * period - t0) / w.duration);
      out.push_back({from.position + s_u * (w.position - from.position),
                     from.orientation.slerp(s_u, q_to).normalized()});
    }
    from = {w.position, q_to};
    t0 = t1;
  }
  while (static_cast<int>(out.size()) < points) out.push_back(from);
  return out;
}

}  // namespace hndp::trainer
