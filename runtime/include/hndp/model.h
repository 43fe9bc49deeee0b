// A verified, read-only view of one .hndp model file (schemas/hndp_model.fbs).
//
//   hndp::Model model;
//   hndp::Status s = hndp::Model::Load("scoop.hndp", &model);
//   if (!s.ok()) { std::fprintf(stderr, "%s\n", s.message()); ... }
//
// Load() is where all checking and all allocation happens: the FlatBuffers
// Verifier (default limits, never skipped), the schema version, the content
// hash, then semantic checks (shapes chain, weight counts, finite values,
// 64-byte alignment, sane image sizes and robot limits, head and DMP settings;
// for a state-input model its observation normaliser and joint offsets).
// Every failure is a specific StatusCode and a message naming the field or
// layer. Load also plans the one arena a Policy needs (arena_bytes()), packs
// the conv weights for the fast kernels and precomputes the DMP response map.
// A loaded Model is immutable and may be shared by several Policy objects
// (e.g. one per thread). C++17.
#ifndef HNDP_MODEL_H_
#define HNDP_MODEL_H_

#include <cstddef>
#include <cstdint>
#include <memory>

#include "hndp/robot.h"
#include "hndp/status.h"

namespace hndp {

// The newest schema version this runtime reads and writes (a model is written
// with the oldest version that expresses it: RequiredSchemaVersion). Bump it
// (schemas/README.md) whenever a reader must understand a new field.
// v2: state-input models (StateInput) and the Tanh layer.
// v3: state-input models with a vanilla head (per-step actions: PPO, DnC).
inline constexpr uint32_t kSchemaVersion = 3;
// Oldest version still read (kept loading by tests/data/model/).
inline constexpr uint32_t kMinSchemaVersion = 1;

inline constexpr int kMaxLayers = 64;
// Largest image side (network input or camera input) a model may declare.
inline constexpr int kMaxImageSide = 8192;
// Alignment of weight arrays in the file and of every arena region.
inline constexpr size_t kWeightAlignment = 64;
// Largest observation vector a state-input model may declare.
inline constexpr int kMaxStateSize = 1 << 16;

struct LoadOptions {
  size_t max_file_bytes = size_t(1) << 30;   // refuse files over 1 GiB
  size_t max_arena_bytes = size_t(1) << 28;  // refuse models needing > 256 MiB of arena
  // Float arrays not 64-byte aligned in the file (writers without force_align
  // support, e.g. FlatBuffers' Python API) are refused with kMisalignedWeights;
  // with this set they are copied into aligned memory at load instead.
  bool allow_misaligned_weights = false;
};

enum class PixelFormat : uint8_t { kGray8 = 0, kRgb8 = 1 };
enum class LayerKind : uint8_t {
  kConv2D,
  kRelu,
  kSpatialSoftmax,
  kRobotStateConcat,
  kDense,
  kTanh,
};
enum class HeadKind : uint8_t { kNdp, kVanilla };
// What a model takes: a camera image + the joint state (Policy::Infer), or one
// observation vector (Policy::InferState; the RL policies, docs/MODEL.md).
enum class InputKind : uint8_t { kImage, kState };

const char* LayerKindName(LayerKind kind) noexcept;  // "conv2d", "relu", ..., "tanh"
const char* InputKindName(InputKind kind) noexcept;  // "image", "state"

// An activation: spatial HxWxC (HWC) or a vector of c features (h = w = 1).
struct Shape {
  int h = 0, w = 0, c = 0;
  bool spatial = false;
  size_t size() const { return size_t(h) * size_t(w) * size_t(c); }
};

struct ImageSpec {
  int width = 0, height = 0, channels = 0;  // network input
  PixelFormat format = PixelFormat::kGray8;
  float mean[3] = {0, 0, 0};  // per channel: x = (p/255 - mean[c]) / std[c]
  float std[3] = {1, 1, 1};
  int max_input_width = 0, max_input_height = 0;  // largest camera image accepted
};

// A state-input model's input as loaded (docs/MODEL.md, "State-input models"):
//   x_i = clamp((s_i - mean_i) / sqrt(variance_i + epsilon), -clip, clip);
// the DMP starts at y0_d = s[joint_position_offset + d], dy0_d = s[joint_velocity_offset + d].
struct StateInputInfo {
  int size = 0;
  const double* mean = nullptr;      // [size]
  const double* variance = nullptr;  // [size]
  double epsilon = 0, clip = 0;
  int joint_position_offset = 0, joint_velocity_offset = 0;
};

// One layer as loaded. Pointers point into the model's (aligned) buffer.
struct LayerInfo {
  LayerKind kind = LayerKind::kRelu;
  const char* name = "";
  Shape input, output;
  // conv2d
  int kernel_h = 0, kernel_w = 0, stride = 1, padding = 0;
  // spatial softmax
  float temperature = 1;
  // robot state concat
  bool joint_positions = false, tool_position = false;
  // conv2d (OHWI) and dense ([out][in]); null otherwise
  const float* weights = nullptr;
  size_t weight_count = 0;
  const float* bias = nullptr;
  double macs = 0;  // multiply-accumulates per infer
};

struct HeadInfo {
  HeadKind kind = HeadKind::kNdp;
  int dof = 0;
  int points = 0;             // T
  double control_period = 0;  // [s]
  int outputs = 0;            // values the last layer must produce
  // NDP head: DMP settings (docs/DMP.md, "Conventions") and output scales
  int n_basis = 0;
  double a_x = 1, a_z = 25, tau = 1;
  int substeps = 1;
  bool forcing_scaled = true;           // false: forcing mode "unscaled"
  const float* goal_scale = nullptr;    // [dof]
  const float* weight_scale = nullptr;  // [dof]
  // vanilla head
  int basis_size = 0;                 // K
  const float* basis = nullptr;       // [T][K]
  const float* traj_scale = nullptr;  // [dof]
};

struct Provenance {
  const char* trainer_version = "";
  const char* dataset_id = "";
  const char* task = "";
  uint64_t seed = 0;
  const char* created_utc = "";
};

class Model {
 public:
  Model() noexcept;
  ~Model();
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  // Reads and verifies a model file. On failure *out is left empty.
  static Status Load(const char* path, Model* out, const LoadOptions& options = {});
  // Same from memory; the bytes are copied into an aligned buffer owned by the Model.
  static Status LoadBytes(const void* data, size_t size, Model* out,
                          const LoadOptions& options = {});

  bool loaded() const noexcept { return impl_ != nullptr; }

  const char* name() const noexcept;
  uint32_t schema_version() const noexcept;
  uint64_t content_hash() const noexcept;
  size_t file_bytes() const noexcept;
  const uint8_t* file_data() const noexcept;  // the verified bytes

  InputKind input_kind() const noexcept;
  const ImageSpec& image() const noexcept;             // sizes 0 for a state-input model
  const StateInputInfo& state_input() const noexcept;  // size 0 for an image model
  int layer_count() const noexcept;
  const LayerInfo& layer(int i) const noexcept;
  const HeadInfo& head() const noexcept;
  const RobotModel& robot() const noexcept;
  const char* joint_name(int joint) const noexcept;
  const char* robot_name() const noexcept;
  const Provenance& provenance() const noexcept;

  int dof() const noexcept { return head().dof; }
  size_t arena_bytes() const noexcept;  // one Policy's working memory
  double total_macs() const noexcept;   // per infer (FLOP = 2 * MACs)
  size_t parameter_count() const noexcept;

  struct Impl;  // internal (runtime/src/model/model_impl.h)
  const Impl* impl() const noexcept { return impl_.get(); }

 private:
  std::unique_ptr<Impl> impl_;
};

// FNV-1a 64 of `size` bytes with the 8 bytes at `hole` (if < size) taken as
// zero: the model's content hash (the hole is the content_hash field).
uint64_t ModelContentHash(const uint8_t* data, size_t size, size_t hole) noexcept;

}  // namespace hndp

#endif  // HNDP_MODEL_H_
