// Running an exported model the way the robot does (runtime Model + Policy)
// on simulated scenes, and the numbers Table I reports: success rate with a
// 95% Wilson interval and the RMS jerk of the executed trajectories.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hndp/model.h"
#include "hndp/policy.h"
#include "hndp/trainer/task.h"

namespace hndp::trainer::driver {

// A loaded model + one Policy (runtime inference, safety check off: the task's
// judge rules on limit violations like the robot's safety layer would).
class RuntimePolicy {
 public:
  // Throws std::runtime_error with the runtime's message.
  explicit RuntimePolicy(const std::vector<uint8_t>& model_bytes);
  // image: CV_8UC3 RGB or CV_8UC1; q: the model's dof.
  JointTrajectory Run(const cv::Mat& image, const double* q);
  const Model& model() const { return *model_; }

 private:
  std::shared_ptr<Model> model_;
  std::unique_ptr<Policy> policy_;
};

// RMS over points and joints of the third finite difference of positions
// (start state prepended) divided by period^3 [rad/s^3].
double RmsJerk(const JointTrajectory& trajectory, const double* start_q);

// 95% Wilson score interval of k successes in n trials.
void WilsonInterval(int k, int n, double* lo, double* hi);

struct EvalTrial {
  Scene scene;
  JointTrajectory executed;
  Verdict verdict;
  double rms_jerk = 0;
};

struct EvalResult {
  int trials = 0, successes = 0;
  double rms_jerk = 0;  // mean over trials
  // Trials whose trajectory exceeds a velocity, acceleration or jerk limit
  // (verdict metric rate_limits_ok 0), and how many of them succeeded (only
  // with the task's rate-limit check off, Task::SetRateLimitCheck).
  int over_rate_limits = 0, over_rate_limits_succeeded = 0;
  std::vector<EvalTrial> details;
  double rate() const { return trials ? double(successes) / trials : 0.0; }
};

// Scene seed of the evaluation during training: one fixed set of held-out
// scenes for every training seed, so `hndp train --eval-trials N`, `hndp bench
// table1 --trials N` and `hndp eval` judge the same first N scenes and their
// verdicts compare. With seed 0 scene t has seed t, so up to 100 scenes these
// are the protocol's validation set (scene_seeds.h), never the reported test set.
inline constexpr uint64_t kHeldOutSeed = 0;

// The scene seed of trial `trial` in region `region` of `regions`: the one
// numbering of held-out scenes. `hndp eval --model` runs the model on these
// scenes, and `--trajectories` judges DIR/test-<region>-<trial>.csv on them.
inline uint64_t EvalSceneSeed(uint64_t seed, int region, int trial, int regions) {
  return seed * 7919u + uint64_t(trial) * uint64_t(regions) + uint64_t(region);
}

// `trials` scenes of `split`, cycling over its regions (scene t: region t %
// count, trial t / count, EvalSceneSeed, round `round`). Deterministic.
EvalResult EvaluateModel(const Task& task, const std::vector<uint8_t>& model_bytes, Split split,
                         int trials, uint64_t seed, int round = 0, int regions = 0);
// One scene per seed of `seeds` (driver/scene_seeds.h: the protocol's
// validation and test sets), scene s at location s % RegionCount(split).
EvalResult EvaluateSceneSeeds(const Task& task, const std::vector<uint8_t>& model_bytes,
                              Split split, const std::vector<uint64_t>& seeds);
// Judges each trial's `executed` on its `scene` (verdict, RMS jerk) and
// tallies them: what every evaluation reports, of a model or of recordings.
EvalResult JudgeTrials(const Task& task, std::vector<EvalTrial> trials);
// The model on the given scenes (e.g. Task::SceneFromImage of a user's photos).
EvalResult EvaluateScenes(const Task& task, const std::vector<uint8_t>& model_bytes,
                          const std::vector<Scene>& scenes);

}  // namespace hndp::trainer::driver
