// Who runs model k in the training regions and judges it (Algorithm 1's
// a_i): the simulated tasks (SimExecutor) or the robot's recordings and an
// operator's labels (RecordingExecutor, `hndp train --round k`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hndp/trainer/driver/labels.h"
#include "hndp/trainer/driver/training_state.h"
#include "hndp/trainer/task.h"

namespace hndp::trainer::driver {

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

}  // namespace hndp::trainer::driver
