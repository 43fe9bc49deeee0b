// Writing .hndp model files: the trainer's exporter, `hndp model init` and the
// tests all describe a model as a ModelSpec and serialise it here, so there is
// one writer of the format. Allocates freely: this is not the inference path.
//
//   hndp::ModelSpec spec = hndp::DefaultModelSpec(hndp::Task::kScoop, hndp::PandaRobot());
//   hndp::FillRandomWeights(&spec, /*seed=*/1);
//   std::vector<uint8_t> bytes = hndp::BuildModel(spec);        // in memory
//   hndp::Status s = hndp::WriteModelFile(spec, "scoop.hndp");  // atomic (temp + rename)
//
// BuildModel does not validate: Model::LoadBytes is the check (a writer that
// produced a file its own runtime refuses should see that error at once, which
// WriteModelFile does by loading the bytes before renaming).
// C++17.
#ifndef HNDP_MODEL_BUILDER_H_
#define HNDP_MODEL_BUILDER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "hndp/model.h"
#include "hndp/robot.h"
#include "hndp/status.h"

namespace hndp {

struct LayerSpec {
  LayerKind kind = LayerKind::kRelu;
  std::string name;
  // conv2d
  int in_channels = 0, out_channels = 0, kernel_h = 0, kernel_w = 0, stride = 1, padding = 0;
  // dense
  int in_features = 0, out_features = 0;
  // spatial softmax
  float temperature = 1;
  // robot state concat
  bool joint_positions = true, tool_position = true;
  std::vector<float> weights;  // conv OHWI, dense [out][in]
  std::vector<float> bias;

  static LayerSpec Conv(std::string name, int in_c, int out_c, int k, int stride, int pad = 0);
  static LayerSpec Relu(std::string name);
  static LayerSpec SpatialSoftmax(std::string name, float temperature);
  static LayerSpec RobotState(std::string name);
  static LayerSpec Dense(std::string name, int in, int out);
};

struct HeadSpec {
  HeadKind kind = HeadKind::kNdp;
  int points = 350;
  double control_period = 0.02;
  // NDP
  int n_basis = 10;
  double a_x = 1, a_z = 25, tau = 1;
  int substeps = 1;
  bool forcing_scaled = true;       // false: "unscaled" forcing (DESIGN.md §3)
  std::vector<float> goal_scale;    // [dof]
  std::vector<float> weight_scale;  // [dof]
  // vanilla
  int basis_size = 0;
  std::vector<float> basis;       // [points][basis_size]
  std::vector<float> traj_scale;  // [dof]
};

struct RobotSpec {
  std::string name;
  std::vector<std::string> joint_names;  // [dof]
  RobotModel model;                      // chain, flange, tool, limits
};

struct ModelSpec {
  std::string name;
  ImageSpec image;
  std::vector<LayerSpec> layers;
  HeadSpec head;
  RobotSpec robot;
  std::string trainer_version;
  std::string dataset_id;
  std::string task;
  uint64_t seed = 0;
  std::string created_utc;
  // Tests only: write this schema version instead of kSchemaVersion, and
  // write the float arrays 4 bytes off their 64-byte alignment.
  uint32_t schema_version = kSchemaVersion;
  bool misalign_weights_for_tests = false;
};

enum class Task { kScoop, kPour, kWrite };
// "scoop" | "pour" | "write"; false if unknown.
bool ParseTask(const std::string& text, Task* task);
const char* TaskName(Task task);

// The paper's network (DESIGN.md §4) for a task: 224x224 RGB (scoop, pour) or
// 100x100 gray (write), conv 7x7/2 64, conv 5x5 32, conv 5x5 32 (ReLU each),
// spatial softmax, + q + tool position, FC 40 ReLU, FC 40 ReLU, NDP head with
// N = 10, T = 350 at 50 Hz. Weights empty (sized but zero): see FillRandomWeights.
ModelSpec DefaultModelSpec(Task task, const RobotSpec& robot);
// A tiny network of the same structure (16x16 input, few channels) for fast tests.
ModelSpec SmallModelSpec(const RobotSpec& robot, int channels = 3);
// The Panda (kinematics.h) with joint names j1..j7.
RobotSpec PandaRobotSpec();

// Deterministic (seed) small random weights (He-style scaled uniform), zero
// biases, unit temperatures, and head scales small enough that the
// trajectory from any image stays well within the robot's limits: a bring-up
// model whose output is safe to stream, not a useful policy.
void FillRandomWeights(ModelSpec* spec, uint64_t seed);

// Serialises (content hash filled in). Does not validate.
std::vector<uint8_t> BuildModel(const ModelSpec& spec);
// BuildModel, verify with Model::LoadBytes, then write atomically (temp + fsync + rename).
Status WriteModelFile(const ModelSpec& spec, const std::string& path);
// Atomic write of arbitrary bytes (temp file in the same folder + rename).
Status WriteFileAtomic(const std::string& path, const void* data, size_t size);

}  // namespace hndp

#endif  // HNDP_MODEL_BUILDER_H_
