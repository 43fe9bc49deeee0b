// Random DMP problems shared by the DMP tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hndp/dmp.h"

namespace hndp::test {

struct DmpProblem {
  DmpSettings s;
  std::vector<double> w, goal, y0, dy0;
};

inline DmpProblem RandomDmpProblem(std::mt19937& rng, ForcingMode mode) {
  std::uniform_int_distribution<int> dof(1, 11), basis(2, 20), points(1, 160), sub(1, 4);
  std::uniform_real_distribution<double> u(-1, 1), tau(0.5, 2.0), az(8, 40), ax(0.5, 3);
  DmpProblem p;
  p.s.dof = dof(rng);
  p.s.n_basis = basis(rng);
  p.s.points = points(rng);
  p.s.substeps_per_point = sub(rng);
  p.s.tau = tau(rng);
  p.s.a_z = az(rng);
  p.s.a_x = ax(rng);
  p.s.forcing = mode;
  const double wscale = mode == ForcingMode::kScaled ? 50 : 100;
  for (int i = 0; i < p.s.dof * p.s.n_basis; ++i) p.w.push_back(wscale * u(rng));
  for (int d = 0; d < p.s.dof; ++d) {
    p.y0.push_back(u(rng));
    p.goal.push_back(u(rng));
    p.dy0.push_back(0.5 * u(rng));
  }
  return p;
}

// max |a - b| / (1 + max |b|)
inline double RelErr(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0, m = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    e = std::max(e, std::abs(a[i] - b[i]));
    m = std::max(m, std::abs(b[i]));
  }
  return e / (1 + m);
}

}  // namespace hndp::test
