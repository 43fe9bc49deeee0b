// Running observation and return normalisation as the public PPO's
// VecNormalize wrapper (OpenAI baselines) does it (docs/RL.md, "Learning").
//
// RunningMeanStd: mean 0, var 1, count 1e-4 at the start; each update merges a
// batch's mean and population variance (Chan et al.'s parallel formula).
// Observations: o' = clip((o - mean) / sqrt(var + 1e-8), -10, 10), the
// statistics updated with every env step's batch of observations (all envs).
// Rewards: per env a discounted return ret = gamma ret + r; the return
// statistics are updated with the batch of rets, the reward is scaled to
// clip(r / sqrt(var_ret + 1e-8), -10, 10) (not centred), and ret restarts at
// 0 when an episode ends.
#ifndef HNDP_RL_NORMALIZER_H_
#define HNDP_RL_NORMALIZER_H_

#include <vector>

namespace hndp::rl {

struct RunningMeanStd {
  explicit RunningMeanStd(int dim = 0) : mean(dim, 0.0), var(dim, 1.0) {}
  std::vector<double> mean, var;
  double count = 1e-4;
  // x is [batch][dim], row-major.
  void Update(const double* x, int batch);
};

class ObservationNormalizer {
 public:
  ObservationNormalizer(int dim, double clip = 10, double epsilon = 1e-8);
  int dim() const { return int(stats_.mean.size()); }
  // Updates the statistics with the batch x [batch][dim] (one env step of all
  // envs), then normalises it into out.
  template <typename S>
  void UpdateAndNormalize(const double* x, int batch, S* out);
  // Normalises with the current statistics only (S = float or double).
  template <typename S>
  void Normalize(const double* x, int batch, S* out) const;

  const RunningMeanStd& stats() const { return stats_; }
  RunningMeanStd& stats() { return stats_; }
  double clip() const { return clip_; }
  double epsilon() const { return epsilon_; }

 private:
  RunningMeanStd stats_;
  double clip_, epsilon_;
};

class ReturnNormalizer {
 public:
  ReturnNormalizer(int envs, double gamma, double clip = 10, double epsilon = 1e-8);
  // One env step of all envs: rewards [envs] in, scaled rewards out; episode
  // ends (done[e] != 0) restart that env's return.
  void Scale(const double* reward, const unsigned char* done, double* scaled);

  const RunningMeanStd& stats() const { return stats_; }
  RunningMeanStd& stats() { return stats_; }
  std::vector<double>& returns() { return ret_; }
  const std::vector<double>& returns() const { return ret_; }

 private:
  RunningMeanStd stats_;
  std::vector<double> ret_;
  double gamma_, clip_, epsilon_;
};

}  // namespace hndp::rl

#endif  // HNDP_RL_NORMALIZER_H_
