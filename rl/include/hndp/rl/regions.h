// Regions ("contexts") of a task: its randomised element split into M parts,
// one local policy each (docs/RL.md, "Regions"). As in Divide-and-Conquer RL,
// the parts are k-means clusters of sampled initial contexts; here the
// contexts are drawn uniformly from the task's documented range and
// clustered in range-normalised coordinates, so a region is the part of the
// range nearest one centre (a Voronoi cell of the box).
#ifndef HNDP_RL_REGIONS_H_
#define HNDP_RL_REGIONS_H_

#include <cstdint>
#include <span>
#include <vector>

#include "hndp/rl/env.h"
#include "hndp/trainer/rng.h"

namespace hndp::rl {

// A context drawn uniformly from the spec's range.
void SampleContext(const EnvSpec& spec, trainer::Rng& rng, std::span<double> context);

class Regions {
 public:
  static constexpr int kMaxRegions = 64;
  static constexpr int kMaxSamples = 1000000;

  // k-means (k-means++ seeding, then Lloyd's iterations to a fixed point)
  // over `samples` contexts drawn from the spec's range with `seed`. Regions
  // are numbered by their centres in lexicographic order (first context value
  // first), so region 0 of throw is the one at the most negative goal_y. The
  // same spec, count, seed and samples give the same regions, bit for bit.
  // count in [1, kMaxRegions], samples in [10 count, kMaxSamples], else
  // EnvError.
  static Regions Fit(const EnvSpec& spec, int count, uint64_t seed, int samples = 4000);

  int count() const { return count_; }
  int context_size() const { return dims_; }

  // The region a context (context_size values) belongs to: its nearest
  // centre in range-normalised coordinates (ties to the lower index).
  int Assign(std::span<const double> context) const;
  // A context drawn uniformly from region `region` (rejection from the whole
  // range; each region holds about 1/count of it).
  void Sample(int region, trainer::Rng& rng, std::span<double> context) const;
  // The region's centre, in context units.
  std::vector<double> Centre(int region) const;
  // The share of the fitting samples in the region (its share of the range).
  double Share(int region) const { return share_[size_t(region)]; }

 private:
  Regions() = default;
  double Normalised(std::span<const double> context, int dim) const;

  int count_ = 0, dims_ = 0;
  std::vector<double> low_, high_;
  std::vector<double> centres_;  // count x dims, normalised
  std::vector<double> share_;
};

}  // namespace hndp::rl

#endif  // HNDP_RL_REGIONS_H_
