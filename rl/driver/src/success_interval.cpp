#include "hndp/rl/success_interval.h"

#include <algorithm>
#include <cmath>

namespace hndp::rl {

SuccessInterval WilsonInterval(int successes, int trials, double z) {
  SuccessInterval s;
  if (trials < 1) return s;
  const double n = trials, p = double(successes) / n, z2 = z * z;
  const double denom = 1 + z2 / n;
  const double centre = (p + z2 / (2 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denom;
  s.rate = p;
  s.low = std::max(0.0, centre - half);
  s.high = std::min(1.0, centre + half);
  return s;
}

}  // namespace hndp::rl
