#include "hndp/bridge/target_guard.h"

#include <algorithm>
#include <cmath>

namespace hndp::bridge {

void TargetGuard::Configure(const JointMapping& m, const JointLimits& lim, double period) {
  map_ = m;
  // Bounds in counts such that CountsToRad(bound) is still inside [q_min, q_max]:
  // round inward after the affine map (direction may flip the interval).
  const double a = m.offset_counts + m.direction * m.counts_per_rad * lim.q_min;
  const double b = m.offset_counts + m.direction * m.counts_per_rad * lim.q_max;
  const double lo = std::ceil(std::min(a, b)), hi = std::floor(std::max(a, b));
  lo_ = static_cast<int32_t>(std::clamp(lo, -2147483647.0, 2147483647.0));
  hi_ = static_cast<int32_t>(std::clamp(hi, -2147483647.0, 2147483647.0));
  step_ = static_cast<int32_t>(
      std::clamp(std::floor(lim.v_max * period * m.counts_per_rad), 0.0, 2147483647.0));
  last_ = lo_;
}

bool TargetGuard::Reset(int32_t measured) {
  last_ = std::clamp(measured, lo_, hi_);
  return measured >= lo_ && measured <= hi_;
}

int32_t TargetGuard::Next(double q, bool* clamped) {
  *clamped = false;
  if (!std::isfinite(q)) {
    *clamped = true;
    return last_;
  }
  const double want = map_.offset_counts + map_.direction * std::nearbyint(map_.counts_per_rad * q);
  double c = std::clamp(want, static_cast<double>(lo_), static_cast<double>(hi_));
  c = std::clamp(c, static_cast<double>(last_) - step_, static_cast<double>(last_) + step_);
  // The step clamp can only move toward last_, which is inside [lo_, hi_].
  const int32_t out = static_cast<int32_t>(c);
  *clamped = c != want;
  last_ = out;
  return out;
}

}  // namespace hndp::bridge
