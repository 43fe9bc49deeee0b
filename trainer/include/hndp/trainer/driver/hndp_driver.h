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
//
// The parts: training_state.h (what a run is), training_inputs.h (where it
// starts), image_source.h (its images), round_executor.h (who runs and
// judges model k); this header's HndpTrainer is the state machine.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hndp/trainer/comm.h"
#include "hndp/trainer/driver/image_source.h"
#include "hndp/trainer/driver/round_executor.h"
#include "hndp/trainer/driver/train_config.h"
#include "hndp/trainer/driver/training_inputs.h"
#include "hndp/trainer/driver/training_state.h"
#include "hndp/trainer/nn/network.h"

namespace hndp::trainer::driver {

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
  // This rank's bytes exchanged with the others in those steps, per phase
  // (docs/SCALE.md): the network differs (pretraining has its own head).
  struct StepTraffic {
    int64_t steps = 0;
    int parameters = 0;
    Comm::Traffic bytes;
  };
  StepTraffic pretrain_traffic, distill_traffic;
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
