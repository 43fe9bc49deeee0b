// H-NDP, Algorithm 1 of the paper, as one resumable loop with two drivers.
//
//   round 0:  fit a local DMP per training region to its demo (Ceres), pretrain
//             the trunk (object position / digit class), distil the local
//             experts into the global NDP (L_BC + alpha L_g)  -> model 0
//   round k:  model k runs in every training region and is judged (a_i);
//             RefineRound: locals refit with coupling a_i*beta to what model k
//             did, the round's new observations join the dataset, distil
//             again -> model k+1
//
// Who runs model k and judges it is a RoundExecutor: the simulated one
// (SimExecutor: built-in task renders, the runtime Policy infers from the
// exported model bytes, the task's judge decides) or the robot's recordings +
// an operator's labels (RecordingExecutor, `hndp train --round k`). Both go
// through the same RefineRound.
//
// Determinism: every random draw comes from the run seed; minibatch gradients
// are summed in sample order; so the same inputs + seed give the same model
// bytes, and a run stopped after any epoch and resumed from its checkpoint
// gives the bytes of an uninterrupted run.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hndp/trainer/dataset.h"
#include "hndp/trainer/driver/labels.h"
#include "hndp/trainer/driver/train_config.h"
#include "hndp/trainer/nn/network.h"
#include "hndp/trainer/task.h"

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
  std::string phase = "pretrain";  // "pretrain" | "distill" | "judge" | "done"
  int round = 0;                   // the model being trained / judged
  int epoch = 0;                   // next epoch of the phase
  double alpha = 0.5;
};
nlohmann::json StateToJson(const TrainingState& s);
TrainingState StateFromJson(const nlohmann::json& j);

// Writing: the observations carry digit labels (a built-in task's regions or
// a dataset's observations), whatever the task is called. It decides what
// pretraining learns (digit class, else object position) and the writing
// presets (ConfigForTask). The Task overload asks its first training region.
bool WritesDigits(const TrainingState& s);
bool WritesDigits(const Task& task);

// Supplies observation images (renders simulated scenes, reads files).
class ImageSource {
 public:
  virtual ~ImageSource() = default;
  virtual cv::Mat Load(const Observation& o) const = 0;
};

// What happened when model k ran once in a training region.
struct RegionRun {
  int region = 0;
  bool success = false;
  std::vector<double> executed;  // [T][dof] the model's trajectory
  Observation observation;       // the image it saw: joins the dataset
  std::string why;               // judge's reasons or "label L.csv:4"
};

class RoundExecutor {
 public:
  virtual ~RoundExecutor() = default;
  // Runs `model_bytes` (the .hndp of model `round`) in the training regions.
  virtual std::vector<RegionRun> Execute(const TrainingState& state,
                                         const std::vector<uint8_t>& model_bytes, int round) = 0;
};

// Simulated: `obs_per_region` scenes per region of round k; the first is
// executed and judged, all become observations.
class SimExecutor : public RoundExecutor {
 public:
  explicit SimExecutor(const Task& task) : task_(task) {}
  std::vector<RegionRun> Execute(const TrainingState& state, const std::vector<uint8_t>& bytes,
                                 int round) override;

 private:
  const Task& task_;
};

// The robot: round k's recording (runs of model k) + the operator's labels.
// Throws LabelsError / std::runtime_error naming file and line.
class RecordingExecutor : public RoundExecutor {
 public:
  RecordingExecutor(std::string recordings_dir, std::string labels_csv)
      : dir_(std::move(recordings_dir)), labels_(std::move(labels_csv)) {}
  std::vector<RegionRun> Execute(const TrainingState& state, const std::vector<uint8_t>& bytes,
                                 int round) override;

 private:
  std::string dir_, labels_;
};

class SimImageSource : public ImageSource {
 public:
  explicit SimImageSource(const Task& task) : task_(task) {}
  cv::Mat Load(const Observation& o) const override;

 private:
  const Task& task_;
};
// Files (dataset or recording images); simulated scenes through `sim` if given.
class FileImageSource : public ImageSource {
 public:
  explicit FileImageSource(const ImageSource* sim = nullptr) : sim_(sim) {}
  cv::Mat Load(const Observation& o) const override;

 private:
  const ImageSource* sim_;
};

// The starting point of a run: from a built-in task or a dataset folder.
struct TrainingInputs {
  TrainingState state;                      // experts with demos, round-0 observations
  std::vector<Observation> pretrain;        // observations with object pose / label
  std::vector<Observation> pretrain_check;  // same kind, never trained on: pretraining's score
  RobotModel robot;
  std::string robot_name;  // written into the model (hndp inspect, recordings)
  int native_width = 0, native_height = 0, channels = 0;
  std::string dataset_id;  // the dataset folder's name (model provenance); "" for --task
};
TrainingInputs InputsFromTask(const Task& task, const TrainConfig& config, uint64_t seed);
TrainingInputs InputsFromDataset(const Dataset& dataset, const TrainConfig& config, uint64_t seed);

struct RunOptions {
  std::string checkpoint_path;  // "" = no checkpoints
  bool progress = false;        // progress bar on stderr
  int max_epochs = 0;           // stop after this many epochs in this call (0 = no limit)
  std::function<void(const std::string&)> log;  // per-round summary lines (may be empty)
  // Called with every finished model (round, .hndp bytes).
  std::function<void(int, const std::vector<uint8_t>&)> on_model;
  // Called after every checkpoint written (each epoch): a caller's own
  // bookkeeping (Table I's wall time) stays as fresh as the checkpoint.
  std::function<void()> on_checkpoint;
  // Folder of pretrained trunks shared between runs ("" = none): a run whose
  // pretraining inputs match a trunk there starts from it instead of
  // pretraining (the same bytes), one that pretrains leaves its trunk there
  // (pretrain_cache.h). Table I's cells share <out>/pretrained/.
  std::string pretrained_dir;
};

// Wall time per phase of this process's calls (not checkpointed): what
// `hndp train --timings` prints and tools/bench.d/70-mpi.sh compares.
struct PhaseTimes {
  double fit = 0, pretrain = 0, distill = 0, judge = 0;  // [s]; judge includes the refits
  int64_t steps = 0;                                     // optimiser steps (pretrain + distill)
};

class HndpTrainer {
 public:
  // Fresh run.
  HndpTrainer(TrainingInputs inputs, const ImageSource* images);
  // Continue from a checkpoint written by Run (same inputs!).
  static std::unique_ptr<HndpTrainer> Resume(const std::string& checkpoint_path,
                                             TrainingInputs inputs, const ImageSource* images);

  // Runs until done, until a judge step has no executor (robot: stop and wait
  // for the next round's recordings) or max_epochs. `executor(round)` returns
  // who runs model `round`, or null. Returns true when the run is finished.
  bool Run(const std::function<RoundExecutor*(int round)>& executor, const RunOptions& options);

  // The round function (Algorithm 1's inner loop): a_i from the runs, locals
  // refit with coupling a_i*beta, observations added, phase -> distill round+1.
  void RefineRound(const std::vector<RegionRun>& runs);

  const TrainingState& state() const { return inputs_.state; }
  const nn::Network<float>& network() const { return *net_; }
  std::vector<uint8_t> ModelBytes() const;  // .hndp of the current network
  const PhaseTimes& times() const { return times_; }

 private:
  void FitExperts(const std::vector<std::vector<double>>* couple);
  // Trunk pretraining (pretrain.cpp), or the kept trunk; then the policy head.
  struct PretrainSet;
  void Pretrain(const RunOptions& o, int* budget);
  std::string KeptTrunkPath(const std::string& dir, const nn::NetworkSpec& pretrain_spec,
                            const PretrainSet& set) const;
  // False when this call's epochs ran out first.
  bool TrainTrunk(const RunOptions& o, const nn::NetworkSpec& pretrain_spec, const PretrainSet& set,
                  const std::string& kept, int* budget);
  std::string PretrainScore(const nn::NetworkSpec& pretrain_spec, const PretrainSet& set) const;
  // `last` = no round after this one in this call (a robot round): the ETA
  // counts this round only.
  void Distill(const RunOptions& o, int* budget, bool last);
  void Save(const RunOptions& o) const;
  nn::NetworkSpec PolicySpec() const;

  TrainingInputs inputs_;
  const ImageSource* images_;
  PhaseTimes times_;
  std::unique_ptr<nn::Network<float>> net_;
  // Adam state of the running phase.
  int64_t adam_steps_ = 0;
  std::vector<float> adam_m_, adam_v_;
  std::vector<std::vector<float>> prepared_;  // per observation
  std::vector<std::vector<float>> pretrain_prepared_;
};

}  // namespace hndp::trainer::driver
