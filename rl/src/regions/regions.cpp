#include "hndp/rl/regions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace hndp::rl {
namespace {

constexpr int kMaxIterations = 300;
constexpr int kMaxTries = 1000000;  // rejection draws for one Sample

double SquaredDistance(const double* a, const double* b, int dims) {
  double s = 0;
  for (int d = 0; d < dims; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
  return s;
}

int Nearest(const std::vector<double>& centres, int count, const double* x, int dims) {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int c = 0; c < count; ++c) {
    const double d = SquaredDistance(centres.data() + size_t(c) * size_t(dims), x, dims);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace

void SampleContext(const EnvSpec& spec, trainer::Rng& rng, std::span<double> context) {
  if (int(context.size()) != spec.context_size) {
    throw EnvError(spec.task + ": context buffer has " + std::to_string(context.size()) +
                   " values, the task takes " + std::to_string(spec.context_size));
  }
  for (int d = 0; d < spec.context_size; ++d) {
    context[size_t(d)] = rng.Uniform(spec.context_low[size_t(d)], spec.context_high[size_t(d)]);
  }
}

Regions Regions::Fit(const EnvSpec& spec, int count, uint64_t seed, int samples) {
  if (count < 1 || count > kMaxRegions) {
    throw EnvError(spec.task + ": " + std::to_string(count) + " regions (1 to " +
                   std::to_string(kMaxRegions) + ")");
  }
  if (samples < 10 * count || samples > kMaxSamples) {
    throw EnvError(spec.task + ": " + std::to_string(samples) + " samples for " +
                   std::to_string(count) + " regions (" + std::to_string(10 * count) + " to " +
                   std::to_string(kMaxSamples) + ")");
  }
  if (spec.context_size < 1) throw EnvError(spec.task + ": the task has no context to split");
  Regions r;
  r.count_ = count;
  r.dims_ = spec.context_size;
  r.low_ = spec.context_low;
  r.high_ = spec.context_high;
  const int dims = r.dims_;

  // The samples, normalised to [0, 1) per dimension.
  trainer::Rng rng(seed);
  std::vector<double> x(size_t(samples) * size_t(dims));
  for (double& v : x) v = rng.Uniform();

  // k-means++ seeding: each next centre drawn with probability proportional
  // to the squared distance to the nearest centre so far.
  std::vector<double> centres(size_t(count) * size_t(dims));
  std::vector<double> nearest(size_t(samples), std::numeric_limits<double>::infinity());
  int pick = int(rng.Next() % uint64_t(samples));
  for (int c = 0; c < count; ++c) {
    std::copy_n(x.data() + size_t(pick) * size_t(dims), dims,
                centres.data() + size_t(c) * size_t(dims));
    double total = 0;
    for (int i = 0; i < samples; ++i) {
      nearest[size_t(i)] = std::min(
          nearest[size_t(i)], SquaredDistance(x.data() + size_t(i) * size_t(dims),
                                              centres.data() + size_t(c) * size_t(dims), dims));
      total += nearest[size_t(i)];
    }
    double u = rng.Uniform() * total;
    pick = samples - 1;
    for (int i = 0; i < samples; ++i) {
      u -= nearest[size_t(i)];
      if (u < 0) {
        pick = i;
        break;
      }
    }
  }

  // Lloyd's iterations until no sample changes cluster.
  std::vector<int> label(size_t(samples), -1);
  std::vector<double> sums(centres.size());
  std::vector<int> sizes(static_cast<size_t>(count));
  for (int it = 0; it < kMaxIterations; ++it) {
    bool changed = false;
    for (int i = 0; i < samples; ++i) {
      const int c = Nearest(centres, count, x.data() + size_t(i) * size_t(dims), dims);
      if (c != label[size_t(i)]) {
        label[size_t(i)] = c;
        changed = true;
      }
    }
    if (!changed) break;
    std::fill(sums.begin(), sums.end(), 0.0);
    std::fill(sizes.begin(), sizes.end(), 0);
    for (int i = 0; i < samples; ++i) {
      const int c = label[size_t(i)];
      ++sizes[size_t(c)];
      for (int d = 0; d < dims; ++d) {
        sums[size_t(c) * size_t(dims) + size_t(d)] += x[size_t(i) * size_t(dims) + size_t(d)];
      }
    }
    for (int c = 0; c < count; ++c) {
      if (sizes[size_t(c)] == 0) {
        // An empty cluster takes the sample farthest from its centre.
        int far = 0;
        double far_d = -1;
        for (int i = 0; i < samples; ++i) {
          const double d =
              SquaredDistance(x.data() + size_t(i) * size_t(dims),
                              centres.data() + size_t(label[size_t(i)]) * size_t(dims), dims);
          if (d > far_d) {
            far_d = d;
            far = i;
          }
        }
        std::copy_n(x.data() + size_t(far) * size_t(dims), dims,
                    centres.data() + size_t(c) * size_t(dims));
        continue;
      }
      for (int d = 0; d < dims; ++d) {
        centres[size_t(c) * size_t(dims) + size_t(d)] =
            sums[size_t(c) * size_t(dims) + size_t(d)] / sizes[size_t(c)];
      }
    }
  }

  // Number the regions by their centres, lexicographically.
  std::vector<int> order(static_cast<size_t>(count));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::lexicographical_compare(
        centres.begin() + a * dims, centres.begin() + (a + 1) * dims, centres.begin() + b * dims,
        centres.begin() + (b + 1) * dims);
  });
  r.centres_.resize(centres.size());
  for (int c = 0; c < count; ++c) {
    std::copy_n(centres.data() + size_t(order[size_t(c)]) * size_t(dims), dims,
                r.centres_.data() + size_t(c) * size_t(dims));
  }
  r.share_.assign(size_t(count), 0.0);
  for (int i = 0; i < samples; ++i) {
    r.share_[size_t(Nearest(r.centres_, count, x.data() + size_t(i) * size_t(dims), dims))] +=
        1.0 / samples;
  }
  return r;
}

double Regions::Normalised(std::span<const double> context, int dim) const {
  return (context[size_t(dim)] - low_[size_t(dim)]) / (high_[size_t(dim)] - low_[size_t(dim)]);
}

int Regions::Assign(std::span<const double> context) const {
  if (int(context.size()) != dims_) {
    throw EnvError("regions: context has " + std::to_string(context.size()) + " values, not " +
                   std::to_string(dims_));
  }
  double x[16];
  std::vector<double> wide;
  double* p = x;
  if (dims_ > 16) {
    wide.resize(size_t(dims_));
    p = wide.data();
  }
  for (int d = 0; d < dims_; ++d) p[d] = Normalised(context, d);
  return Nearest(centres_, count_, p, dims_);
}

void Regions::Sample(int region, trainer::Rng& rng, std::span<double> context) const {
  if (region < 0 || region >= count_) {
    throw EnvError("regions: region " + std::to_string(region) + " of " + std::to_string(count_));
  }
  if (int(context.size()) != dims_) {
    throw EnvError("regions: context buffer has " + std::to_string(context.size()) +
                   " values, not " + std::to_string(dims_));
  }
  for (int t = 0; t < kMaxTries; ++t) {
    for (int d = 0; d < dims_; ++d) {
      context[size_t(d)] = rng.Uniform(low_[size_t(d)], high_[size_t(d)]);
    }
    if (Assign(context) == region) return;
  }
  throw std::logic_error("regions: no context found in region " + std::to_string(region));
}

std::vector<double> Regions::Centre(int region) const {
  std::vector<double> c(static_cast<size_t>(dims_));
  for (int d = 0; d < dims_; ++d) {
    c[size_t(d)] = low_[size_t(d)] + (high_[size_t(d)] - low_[size_t(d)]) *
                                         centres_[size_t(region) * size_t(dims_) + size_t(d)];
  }
  return c;
}

}  // namespace hndp::rl
