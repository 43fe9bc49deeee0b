// Central finite differences in double for the layer tests.
#ifndef HNDP_TESTS_TRAINER_NN_GRADIENT_CHECK_H_
#define HNDP_TESTS_TRAINER_NN_GRADIENT_CHECK_H_

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace hndp::trainer::nn::test {

inline std::vector<double> RandomVector(size_t n, std::mt19937_64& rng, double lo = -1,
                                        double hi = 1) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

// Relative error ||analytic - numeric|| / max(||analytic||, ||numeric||) over
// the coordinates `indices` of x, where numeric = (L(x+h e_i) - L(x-h e_i)) / 2h.
inline double GradientError(std::vector<double>& x, const std::vector<double>& analytic,
                            const std::function<double()>& loss, const std::vector<size_t>& indices,
                            double h = 1e-6) {
  double diff2 = 0, a2 = 0, n2 = 0;
  for (size_t i : indices) {
    const double keep = x[i];
    x[i] = keep + h;
    const double lp = loss();
    x[i] = keep - h;
    const double lm = loss();
    x[i] = keep;
    const double numeric = (lp - lm) / (2 * h);
    diff2 += (numeric - analytic[i]) * (numeric - analytic[i]);
    a2 += analytic[i] * analytic[i];
    n2 += numeric * numeric;
  }
  const double scale = std::sqrt(std::max(a2, n2));
  return scale > 0 ? std::sqrt(diff2) / scale : std::sqrt(diff2);
}

// Every index when n <= max_count, else max_count distinct ones drawn with rng.
inline std::vector<size_t> SomeIndices(size_t n, size_t max_count, std::mt19937_64& rng) {
  std::vector<size_t> all(n);
  for (size_t i = 0; i < n; ++i) all[i] = i;
  if (n <= max_count) return all;
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(max_count);
  return all;
}

inline double Dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace hndp::trainer::nn::test

#endif  // HNDP_TESTS_TRAINER_NN_GRADIENT_CHECK_H_
