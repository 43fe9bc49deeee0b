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
#include <optional>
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
  static LayerSpec Tanh(std::string name);
};

// The input of a state-input model (docs/MODEL.md, "State-input models"):
// x_i = clamp((s_i - mean_i) / sqrt(variance_i + epsilon), -clip, clip); the
// NDP plan starts at s[joint_position_offset + d], s[joint_velocity_offset + d].
struct StateInputSpec {
  int size = 0;
  std::vector<double> mean;          // [size]
  std::vector<double> variance;      // [size], > 0
  double epsilon = 1e-8, clip = 10;  // the PPO observation normaliser's
  int joint_position_offset = 0, joint_velocity_offset = 0;
};

struct HeadSpec {
  HeadKind kind = HeadKind::kNdp;
  int points = 350;
  double control_period = 0.02;
  // NDP
  int n_basis = 10;
  double a_x = 1, a_z = 25, tau = 1;
  int substeps = 1;
  bool forcing_scaled = true;       // false: "unscaled" forcing (docs/DMP.md)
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
  InputKind input = InputKind::kImage;
  ImageSpec image;       // image models
  StateInputSpec state;  // state-input models (written as schema v2)
  std::vector<LayerSpec> layers;
  HeadSpec head;
  RobotSpec robot;
  std::string trainer_version;
  std::string dataset_id;
  std::string task;
  uint64_t seed = 0;
  std::string created_utc;
  // Unset: write RequiredSchemaVersion(*this), so a model that uses nothing
  // newer still loads on the runtimes already deployed. Tests set others.
  std::optional<uint32_t> schema_version;
  // Tests only: write the float arrays 4 bytes off their 64-byte alignment.
  bool misalign_weights_for_tests = false;
};

// The oldest schema version that expresses `spec` (the version a reader needs,
// as ZIP's "version needed to extract"): 3 for state-input models with a
// vanilla head, 2 for other state-input models and tanh layers, else 1.
uint32_t RequiredSchemaVersion(const ModelSpec& spec);

enum class Task { kScoop, kPour, kWrite };
// "scoop" | "pour" | "write"; false if unknown.
bool ParseTask(const std::string& text, Task* task);
const char* TaskName(Task task);

// The paper's network (docs/TRAINING.md, "The network") for a task: 224x224 RGB (scoop, pour) or
// 100x100 gray (write), conv 7x7/2 64, conv 5x5 32, conv 5x5 32 (ReLU each),
// spatial softmax, + q + tool position, FC 40 ReLU, FC 40 ReLU, NDP head with
// N = 10, T = 350 at 50 Hz. Weights empty (sized but zero): see FillRandomWeights.
ModelSpec DefaultModelSpec(Task task, const RobotSpec& robot);
// A tiny network of the same structure (16x16 input, few channels) for fast tests.
ModelSpec SmallModelSpec(const RobotSpec& robot, int channels = 3);
// The Panda (kinematics.h) with joint names j1..j7.
RobotSpec PandaRobotSpec();

// The RL policies' network (docs/MODEL.md, "State-input models"): an
// observation of `state_size` values, normalised (identity statistics until
// the trainer's are filled in), Dense + Tanh per `hidden` size (2 x 100 in the
// paper), a linear head, NDP with N = 5, T = 5 points at 20 Hz, l = 8 Euler
// sub-steps per point, a_z 25, tau 1.
// The joint offsets say where the robot's dof positions and velocities sit in
// the observation. Weights sized but zero: see FillRandomWeights.
ModelSpec StateModelSpec(const RobotSpec& robot, int state_size, int joint_position_offset,
                         int joint_velocity_offset, const std::vector<int>& hidden = {100, 100});

// Deterministic (seed) small random weights (He-style scaled uniform), zero
// biases, unit temperatures, and head scales small enough that the
// trajectory from any image stays well within the robot's limits: a bring-up
// model whose output is safe to stream, not a useful policy.
void FillRandomWeights(ModelSpec* spec, uint64_t seed);

// Serialises (content hash filled in). Does not validate.
std::vector<uint8_t> BuildModel(const ModelSpec& spec);
// BuildModel, verify with Model::LoadBytes, then write atomically
// (hndp/io/atomic_file.h: mkstemp + fsync + rename + folder fsync).
Status WriteModelFile(const ModelSpec& spec, const std::string& path);

}  // namespace hndp

#endif  // HNDP_MODEL_BUILDER_H_
