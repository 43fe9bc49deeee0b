// What a training run is at any moment (hndp_driver.h): the local experts,
// the observations the global policy learns from, the per-round summaries
// and where the state machine stands; saved as JSON in every checkpoint.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hndp/trainer/driver/train_config.h"

namespace hndp::trainer::driver {

// A local policy: one training region and one demonstration of it.
struct Expert {
  int region = 0;
  std::vector<double> y0;       // [dof] start state of the demo
  std::vector<double> demo;     // [T][dof] the demonstration, resampled to T points
  std::vector<double> w, goal;  // DMP parameters (ndp head)
  std::vector<double> rollout;  // [T][dof] what the local expert does
  double rmse = 0;              // rollout vs demo [rad], RMS over points and joints
  double a = 0;                 // a_i of the last judged round (1 = global succeeded)
};

// One observation the global policy learns from.
struct Observation {
  int expert = 0;  // whose trajectory it learns (index into TrainingState::experts)
  int round = 0;
  std::string image;  // image file; empty = the simulated scene (region, round, seed)
  int region = 0;
  uint64_t seed = 0;
  std::vector<double> q;  // joint state when the image was taken [rad]
  bool has_object = false;
  double object[3] = {0, 0, 0};  // [m] for pretraining
  int label = -1;                // writing: the digit shown
};

struct RoundSummary {
  int round = 0;
  double local_rmse = 0;               // mean over experts [rad]
  double loss = 0, l_bc = 0, l_g = 0;  // last distillation epoch
  int judged = 0, successes = -1;      // model `round` in the training regions (-1 = not judged)
  double local_global_rms = -1;        // RMS of executed (global) - local rollout [rad]
  int observations = 0;
  double seconds = 0;
};

// Where Algorithm 1 stands: the trunk's pretraining, a round's
// distillation, its model waiting to be run and judged, or finished.
enum class TrainingPhase { kPretrain, kDistill, kJudge, kDone };
// "pretrain" | "distill" | "judge" | "done": the checkpoint's and the CLI's word.
const char* PhaseName(TrainingPhase phase);
// The inverse; throws std::runtime_error naming `text` for any other word.
TrainingPhase ParsePhase(const std::string& text);

// Everything needed to continue a run (saved in the checkpoint's metadata).
struct TrainingState {
  TrainConfig config;
  uint64_t seed = 1;
  std::string task;                       // "scoop", ... or the dataset's task name
  std::vector<std::string> region_names;  // training regions
  std::vector<std::string> joint_names;
  int points = 0;
  std::vector<Expert> experts;
  std::vector<Observation> observations;
  std::vector<RoundSummary> history;
  TrainingPhase phase = TrainingPhase::kPretrain;
  int round = 0;  // the model being trained / judged
  int epoch = 0;  // next epoch of the phase
  double alpha = 0.5;
};
nlohmann::json StateToJson(const TrainingState& s);
TrainingState StateFromJson(const nlohmann::json& j);

// Writing: the observations carry digit labels (a built-in task's regions or
// a dataset's observations), whatever the task is called. It decides what
// pretraining learns (digit class, else object position) and the writing
// presets (ConfigForTask).
bool WritesDigits(const TrainingState& s);

}  // namespace hndp::trainer::driver
