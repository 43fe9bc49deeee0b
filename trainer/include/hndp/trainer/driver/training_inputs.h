// The starting point of a run, from a built-in task (its demos and renders)
// or a dataset folder (`hndp sim dataset`, a robot's demonstrations).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hndp/robot.h"
#include "hndp/trainer/dataset.h"
#include "hndp/trainer/driver/train_config.h"
#include "hndp/trainer/driver/training_state.h"
#include "hndp/trainer/task.h"

namespace hndp::trainer::driver {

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

// A task writes digits when its first training region carries a digit label
// (WritesDigits(TrainingState) in training_state.h).
bool WritesDigits(const Task& task);

}  // namespace hndp::trainer::driver
