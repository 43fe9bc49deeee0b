#include "hndp/trainer/example_demo.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include "hndp/trainer/input_range.h"

namespace hndp::trainer {

std::string ExampleDemoOptionsError(const ExampleDemoOptions& a) {
  if (!(a.rate > 0) || !(a.duration > 0) || a.rate * a.duration < 3)
    return "--rate and --duration must give at least 3 samples";
  if (const std::string bad = OutOfRange(a.rate * a.duration, 3, 1e6); !bad.empty())
    return "--rate x --duration (samples) " + bad;
  // -1 was written as "-1 spikes"; 2e9 looped for seconds.
  const int rows = static_cast<int>(std::lround(a.rate * a.duration)) + 1;
  if (const std::string bad = OutOfRange(a.spikes, 0, rows); !bad.empty())
    return "--spikes (at most one per row) " + bad;
  return "";
}

Demo ExampleDemo(const ExampleDemoOptions& a) {
  if (const std::string bad = ExampleDemoOptionsError(a); !bad.empty())
    throw std::invalid_argument(bad);
  const double home[7] = {0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4};
  const double move[7] = {0.6, 0.35, 0.0, 0.5, 0.0, -0.3, 0.4};  // net change
  const double bump[7] = {0.15, -0.2, 0.45, 0.25, -0.35, 0.2, 0.0};
  const int rows = static_cast<int>(std::lround(a.rate * a.duration)) + 1;
  Demo demo;
  demo.source = "example demo";
  demo.joints = {"j1", "j2", "j3", "j4", "j5", "j6", "j7"};
  std::vector<double>& t = demo.t;
  std::vector<double>& q = demo.q;
  t.resize(rows);
  q.resize(static_cast<size_t>(rows) * 7);
  for (int i = 0; i < rows; ++i) {
    t[i] = i / a.rate;
    const double u = t[i] / a.duration;
    const double mj = u * u * u * (10 - 15 * u + 6 * u * u);  // minimum jerk 0 -> 1
    const double b = std::pow(std::sin(M_PI * u), 2) * std::sin(M_PI * u * 1.5 + 0.3);
    for (int d = 0; d < 7; ++d) q[i * 7 + d] = home[d] + move[d] * mj + bump[d] * b;
  }
  std::mt19937 rng(a.seed);
  std::uniform_int_distribution<int> row(1, rows - 2), joint(0, 6);
  for (int k = 0; k < a.spikes; ++k) {
    q[static_cast<size_t>(row(rng)) * 7 + joint(rng)] += (k % 2 ? -0.3 : 0.3);
  }
  return demo;
}

}  // namespace hndp::trainer
