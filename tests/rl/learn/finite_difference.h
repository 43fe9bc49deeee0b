// Central finite differences in double for the RL learning tests (the
// trainer tests' check), inputs from the project's random stream (trainer/rng.h).
#ifndef HNDP_TESTS_RL_LEARN_FINITE_DIFFERENCE_H_
#define HNDP_TESTS_RL_LEARN_FINITE_DIFFERENCE_H_

#include <functional>
#include <vector>

#include "../../trainer/nn/gradient_check.h"
#include "hndp/trainer/rng.h"

namespace hndp::rl::test {

inline std::vector<double> Uniform(trainer::Rng& rng, size_t n, double lo = -1, double hi = 1) {
  std::vector<double> v(n);
  for (double& x : v) x = rng.Uniform(lo, hi);
  return v;
}

// Relative error of `analytic` against central differences over every
// coordinate of x (tests/trainer/nn/gradient_check.h).
inline double GradientError(std::vector<double>& x, const std::vector<double>& analytic,
                            const std::function<double()>& loss, double h = 1e-6) {
  std::vector<size_t> all(x.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  return trainer::nn::test::GradientError(x, analytic, loss, all, h);
}

using trainer::nn::test::Dot;

}  // namespace hndp::rl::test

#endif  // HNDP_TESTS_RL_LEARN_FINITE_DIFFERENCE_H_
