#include "hndp/bridge/hermite.h"

#include <algorithm>
#include <cmath>

namespace hndp::bridge {

void HermiteSampler::Reset(const TrajectoryView& view, const double* start) {
  view_ = view;
  for (int j = 0; j < view.dof && j < 16; ++j) start_[j] = start[j];
}

// Knot 0 = start, knot k (1..points) = trajectory point k-1.
double HermiteSampler::Knot(int k, int j) const {
  if (k <= 0) return start_[j];
  return view_.q(std::min(k, view_.points) - 1, j);
}

double HermiteSampler::Tangent(int k, int j) const {
  if (k <= 0 || k >= view_.points) return 0.0;  // at rest at both ends
  if (view_.velocity != nullptr) return view_.velocity[(k - 1) * view_.dof + j];
  return (Knot(k + 1, j) - Knot(k - 1, j)) / (2.0 * view_.period);
}

int HermiteSampler::KnotsNeeded(double t) const {
  const int i = static_cast<int>(std::floor(t / view_.period + 1e-9));  // t on a knot: that knot
  // Interval [i, i+1] and the tangent at i+1 (needs knot i+2 without velocities).
  return std::min(view_.points, i + (view_.velocity ? 1 : 2));
}

void HermiteSampler::Sample(double t, double* q) const {
  const double h = view_.period;
  const double T = duration();
  t = std::clamp(t, 0.0, T);
  int i = static_cast<int>(std::floor(t / h + 1e-9));
  if (i >= view_.points) i = view_.points - 1;
  const double s = (t - i * h) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  for (int j = 0; j < view_.dof; ++j) {
    q[j] = h00 * Knot(i, j) + h10 * h * Tangent(i, j) + h01 * Knot(i + 1, j) +
           h11 * h * Tangent(i + 1, j);
  }
}

}  // namespace hndp::bridge
