#include "hndp/rl/gae.h"

namespace hndp::rl {

void ComputeGae(int n, const double* reward, const double* discount, const double* mask,
                const double* value, double last_value, double lambda, double* advantage,
                double* ret) {
  double gae = 0;
  for (int i = n - 1; i >= 0; --i) {
    const double next_value = i + 1 < n ? value[i + 1] : last_value;
    const double delta = reward[i] + discount[i] * mask[i] * next_value - value[i];
    gae = delta + discount[i] * lambda * mask[i] * gae;
    advantage[i] = gae;
    ret[i] = gae + value[i];
  }
}

}  // namespace hndp::rl
