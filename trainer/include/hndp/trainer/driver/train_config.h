// The H-NDP training configuration (`hndp train --config cfg.json`,
// docs/HNDP.md): a budget preset ("tiny", "small", "paper") and any field
// given in the JSON on top of it. Every method of the paper's Table I is a
// configuration: head (ndp | vanilla), local_to_global, rounds, demos_per_region.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "hndp/io/error.h"
#include "hndp/trainer/nn/network_spec.h"

namespace hndp::trainer::driver {

// One line naming the file and field: "cfg.json: field 'rounds': expected an integer >= 1".
struct ConfigError : hndp::InputError {
  using hndp::InputError::InputError;
};

// Ceilings of the config fields (docs/HNDP.md, "Config JSON"): a typo such as
// "n_basis": 100000 is an error naming the field, not hours of work.
inline constexpr int kMaxRounds = 100;
inline constexpr int kMaxEpochs = 100000;
inline constexpr int kMaxConfigImage = 1024;
inline constexpr int kMaxBasis = 500;
inline constexpr int kMaxConvs = 16;  // also the most dense layers
inline constexpr int kMaxConvChannels = 1024;
inline constexpr int kMaxConvKernel = 31;
inline constexpr int kMaxConvStride = 8;
inline constexpr int kMaxHiddenWidth = 4096;
inline constexpr int kMaxPretrainDigitSources = 16;

struct TrainConfig {
  std::string budget = "small";
  // Algorithm 1
  int rounds = 5;          // K: distillations (round 0 from the demos, then K-1 refinements)
  int epochs = 5;          // distillation epochs per round
  int batch = 16;          // minibatch size
  double lr = 1e-3;        // Adam learning rate (distillation)
  double alpha = -1;       // weight of L_g; < 0: kDefaultAlpha (a task may set its own)
  double beta = 0.1;       // coupling weight of the local fits (a_i * beta)
  int obs_per_region = 2;  // new observations rendered / recorded per region and round
  // Writing: images of each digit in other people's handwriting (the
  // pretraining stream) that learn its region's expert from round 0 (the
  // writing task's defaults set it per budget).
  int writer_obs = 0;
  // Writing: where the pretraining digits and writer_obs come from. Each entry
  // is "mnist" (the real MNIST digits tools/bootstrap caches) or a folder of
  // labelled digit images (the layout of `hndp eval --images`); several are
  // pooled. A share `real_digits` of those images are real, the rest the
  // handwriting generator's (augmentation). docs/WRITING.md.
  std::vector<std::string> pretrain_digits{"mnist"};
  double real_digits = 0.75;
  int regions = 0;           // use the first N training regions (0 = all)
  int demos_per_region = 1;  // 5 = the "5x demos" baselines
  bool local_to_global =
      true;  // false: the global policy learns the demos directly (NDP, vanilla NN)
  // Network
  nn::HeadType head = nn::HeadType::kNdp;  // kNdp | kVanilla ("ndp" | "vanilla" in the JSON)
  int image = 48;                    // network input side in pixels (0 = the task's native size)
  int n_basis = 30;                  // DMP basis functions per joint
  std::string forcing = "unscaled";  // DMP forcing mode of local and global policies
  int vanilla_knots = 35;            // time-basis knots of the vanilla head (0 = raw points)
  std::vector<nn::ConvLayerSpec> convs{{64, 7, 2, 0}, {32, 5, 1, 0}, {32, 5, 1, 0}};
  std::vector<int> hidden{40, 40};
  // Pretraining of the trunk (object position; writing: digit class)
  int pretrain_scenes = 48;
  int pretrain_epochs = 4;
  double pretrain_lr = 1e-3;
  // Optimiser details
  double velocity_weight = 0;          // finite-difference velocity term in both losses
  double rest_weight = 0;              // velocity term over the last 0.5 s: end at rest
  double refine_lr = 1.0;              // rounds >= 1 start at lr * refine_lr (fine-tuning)
  std::string lr_schedule = "cosine";  // per round: "cosine" (to lr/20) | "constant"
  double max_grad_norm = 1.0;          // 0 = no clipping
  int threads = 0;                     // 0 = all cores (results do not depend on it)
  std::string robust_loss = "none";    // local fits: "none" | "huber:0.05" | "cauchy:0.02"

  // The fields the config JSON gave (ParseTrainConfig): a task's own
  // defaults (ConfigForTask) never override them, nor a field set in code to
  // another value than the preset's.
  std::set<std::string> given;
};

// The presets. Throws ConfigError for an unknown name.
TrainConfig BudgetPreset(const std::string& budget);
// A preset (j["budget"], default "small"), then every field given. Unknown
// fields are errors (a typo must not silently train with defaults).
TrainConfig ParseTrainConfig(const nlohmann::json& j, const std::string& source);
// ParseTrainConfig of the file; a pretrain_digits folder in it is relative to
// the file's folder and must stay inside it (returned resolved).
TrainConfig ReadTrainConfig(const std::string& path);
nlohmann::json TrainConfigToJson(const TrainConfig& c);
// The task a config is resolved for: its name (a built-in task's or a
// dataset's) and whether its labels are digits (WritesDigits, training_state.h).
struct TaskKind {
  std::string name;
  bool digits = false;
};
// The config as `task` trains with it: the task's own defaults for the
// budget (TaskTrainingDefaults, task.h; writing's rates, alpha and
// writer_obs) on every field the config JSON did not give. What a run's
// state and model record.
TrainConfig ConfigForTask(const TrainConfig& c, const TaskKind& task);
// Its JSON, what decides whether two runs are the same experiment (the
// writing-only fields are left out for tasks without digits, which never
// read them).
nlohmann::json TrainConfigForTaskJson(const TrainConfig& c, const TaskKind& task);

// Adam's rate in distillation epoch `epoch` of round `round`: cosine from the
// round's peak (lr in round 0, lr * refine_lr after: later rounds fine-tune)
// down to lr/20 at the round's last epoch, or the peak throughout with
// lr_schedule "constant". The late small steps settle the fit that the noisy
// early ones only approach.
double DistillLearningRate(const TrainConfig& c, int round, int epoch);

// Images still to go through distillation from epoch `epoch` of round
// `round` (0-based, which distils `observations`) up to round `end` (not
// included): every later round distils those plus the regions x
// obs_per_region each round adds, so a progress ETA that counted epochs would
// be ~3x short in round 1 of 5.
double DistillImagesLeft(const TrainConfig& c, int round, int epoch, int observations, int regions,
                         int end);

// How many training regions a run uses: `available` (the task's or the
// dataset's, named by `of` in the message), or the first c.regions of them.
// Throws ConfigError naming the field when c.regions asks for more.
int RegionsToTrain(const TrainConfig& c, int available, const std::string& of);

// The weight of L_g when neither the config nor the task gives one.
inline constexpr double kDefaultAlpha = 0.5;
inline double EffectiveAlpha(const TrainConfig& c) {
  return c.alpha >= 0 ? c.alpha : kDefaultAlpha;
}

}  // namespace hndp::trainer::driver
