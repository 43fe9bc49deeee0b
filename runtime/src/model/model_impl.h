// Internal: what Model::Load produces, shared with the Policy (same library).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hndp/dmp.h"
#include "hndp/model.h"
#include "kernels/kernels.h"

namespace hndp {

// 64-byte aligned float/byte storage owned by the model or a policy.
struct AlignedFree {
  void operator()(void* p) const noexcept;
};
using AlignedBytes = std::unique_ptr<uint8_t, AlignedFree>;
// nullptr on failure (size 0 gives a valid 64-byte block).
AlignedBytes AllocateAligned(size_t bytes);

// One region of the arena: byte offset and length in floats.
struct ArenaRegion {
  size_t offset = 0;
  size_t floats = 0;
};

// What one layer does at infer time (Relu layers following a conv/dense are fused).
struct Step {
  int layer = 0;      // index into layers
  bool relu = false;  // fused ReLU after conv/dense
  bool skip = false;  // a ReLU already fused into the previous step
  kernels::ConvShape conv;
  const float* packed_weights = nullptr;  // conv: PackConvWeights layout
};

struct ArenaPlan {
  ArenaRegion input;       // resized, normalised image (HWC)
  ArenaRegion ping, pong;  // activations
  ArenaRegion conv_scratch;
  ArenaRegion features;                          // copy of the robot-state concat output
  ArenaRegion head_output;                       // copy of the last layer's output
  ArenaRegion goal, weights;                     // DMP parameters [dof], [dof][N]
  ArenaRegion y0, dy0;                           // [dof]
  ArenaRegion position, velocity, acceleration;  // [T][dof]
  size_t total_bytes = 0;
};

struct Model::Impl {
  AlignedBytes buffer;
  size_t size = 0;
  uint32_t schema_version = 0;
  uint64_t content_hash = 0;
  const char* name = "";
  InputKind input_kind = InputKind::kImage;
  ImageSpec image;
  StateInputInfo state;                // state-input models: points into the vectors below
  std::vector<double> state_mean;      // [size], copied (the file's doubles may be unaligned)
  std::vector<double> state_variance;  // [size]
  std::vector<double> state_inv_std;   // [size] 1 / sqrt(variance + epsilon)
  std::vector<LayerInfo> layers;
  HeadInfo head;
  RobotModel robot;
  const char* robot_name = "";
  std::vector<const char*> joint_names;
  Provenance provenance;
  std::vector<Step> steps;
  AlignedBytes packed_conv;             // all packed conv weights
  std::vector<AlignedBytes> realigned;  // copies of misaligned arrays (if allowed)
  ArenaPlan plan;
  // The vector the dense layers start from: the robot-state concat output (0 if
  // none), or for a state-input model the normalised observation.
  int feature_count = 0;
  DmpSettings dmp;                     // NDP head only
  DmpResponseMap<float> response_map;  // NDP head only; copied per Policy
  double total_macs = 0;
  size_t parameter_count = 0;
};

}  // namespace hndp
