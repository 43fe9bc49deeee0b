// Trained network -> .hndp model file, through the runtime's one writer
// (hndp/model_builder.h). The exported model's Policy::Infer reproduces the
// trainer's forward pass (tests/trainer/export).
#ifndef HNDP_TRAINER_EXPORT_MODEL_EXPORT_H_
#define HNDP_TRAINER_EXPORT_MODEL_EXPORT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "hndp/model_builder.h"
#include "hndp/trainer/nn/network.h"

namespace hndp::trainer {

struct ExportInfo {
  std::string name = "hndp-policy";
  std::string task;
  std::string dataset_id;
  uint64_t seed = 0;
  std::string robot_name = "robot";
  std::vector<std::string> joint_names;                 // empty: j1..jD
  int max_input_width = 4096, max_input_height = 4096;  // largest camera image accepted
  std::string created_utc;                              // empty: now
};

// Throws std::invalid_argument for networks the runtime cannot execute
// (pretraining heads) or bad joint names.
ModelSpec ToModelSpec(const nn::Network<float>& network, const ExportInfo& info);

// ToModelSpec + WriteModelFile (verified by loading, atomic). Throws
// std::runtime_error with the runtime's message on failure.
void ExportModel(const nn::Network<float>& network, const ExportInfo& info,
                 const std::string& path);

}  // namespace hndp::trainer

#endif  // HNDP_TRAINER_EXPORT_MODEL_EXPORT_H_
