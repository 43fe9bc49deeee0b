// The one writer of .hndp files (see model_builder.h).
#include "hndp/model_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "hndp/io/atomic_file.h"
#include "hndp/kinematics.h"
#include "hndp/splitmix64.h"
#include "hndp_model_generated.h"

namespace hndp {

LayerSpec LayerSpec::Conv(std::string name, int in_c, int out_c, int k, int stride, int pad) {
  LayerSpec l;
  l.kind = LayerKind::kConv2D;
  l.name = std::move(name);
  l.in_channels = in_c;
  l.out_channels = out_c;
  l.kernel_h = l.kernel_w = k;
  l.stride = stride;
  l.padding = pad;
  l.weights.assign(size_t(out_c) * k * k * in_c, 0.f);
  l.bias.assign(size_t(out_c), 0.f);
  return l;
}

LayerSpec LayerSpec::Relu(std::string name) {
  LayerSpec l;
  l.kind = LayerKind::kRelu;
  l.name = std::move(name);
  return l;
}

LayerSpec LayerSpec::SpatialSoftmax(std::string name, float temperature) {
  LayerSpec l;
  l.kind = LayerKind::kSpatialSoftmax;
  l.name = std::move(name);
  l.temperature = temperature;
  return l;
}

LayerSpec LayerSpec::RobotState(std::string name) {
  LayerSpec l;
  l.kind = LayerKind::kRobotStateConcat;
  l.name = std::move(name);
  return l;
}

LayerSpec LayerSpec::Dense(std::string name, int in, int out) {
  LayerSpec l;
  l.kind = LayerKind::kDense;
  l.name = std::move(name);
  l.in_features = in;
  l.out_features = out;
  l.weights.assign(size_t(out) * in, 0.f);
  l.bias.assign(size_t(out), 0.f);
  return l;
}

LayerSpec LayerSpec::Tanh(std::string name) {
  LayerSpec l;
  l.kind = LayerKind::kTanh;
  l.name = std::move(name);
  return l;
}

bool ParseTask(const std::string& text, Task* task) {
  if (text == "scoop")
    *task = Task::kScoop;
  else if (text == "pour")
    *task = Task::kPour;
  else if (text == "write")
    *task = Task::kWrite;
  else
    return false;
  return true;
}

const char* TaskName(Task task) {
  switch (task) {
    case Task::kScoop:
      return "scoop";
    case Task::kPour:
      return "pour";
    case Task::kWrite:
      return "write";
  }
  return "?";
}

RobotSpec PandaRobotSpec() {
  RobotSpec r;
  r.name = kPandaRobotName;
  r.model = PandaRobot();
  for (int j = 0; j < r.model.dof; ++j) {
    char name[16];
    std::snprintf(name, sizeof name, "j%d", j + 1);
    r.joint_names.emplace_back(name);
  }
  return r;
}

namespace {

void SetHeadDefaults(ModelSpec* spec, int n_basis, int points, float goal_scale) {
  const int dof = spec->robot.model.dof;
  HeadSpec& h = spec->head;
  h.kind = HeadKind::kNdp;
  h.n_basis = n_basis;
  h.points = points;
  h.control_period = 0.02;
  // Bring-up scales (FillRandomWeights keeps raw outputs ~0.1): goals within a
  // few centiradians of the start, gentle shapes, far inside the Panda's limits.
  h.goal_scale.assign(size_t(dof), goal_scale);
  h.weight_scale.assign(size_t(dof), 10.f);
}

}  // namespace

ModelSpec DefaultModelSpec(Task task, const RobotSpec& robot) {
  ModelSpec s;
  s.robot = robot;
  s.task = TaskName(task);
  s.name = std::string(TaskName(task)) + "-ndp";
  const bool write = task == Task::kWrite;
  ImageSpec& im = s.image;
  im.width = im.height = write ? 100 : 224;
  im.channels = write ? 1 : 3;
  im.format = write ? PixelFormat::kGray8 : PixelFormat::kRgb8;
  for (int c = 0; c < 3; ++c) {
    im.mean[c] = 0.5f;
    im.std[c] = 0.5f;
  }
  im.max_input_width = im.max_input_height = 4096;
  const int dof = robot.model.dof;
  const int n_basis = 10;
  s.layers.push_back(LayerSpec::Conv("conv1", im.channels, 64, 7, 2));
  s.layers.push_back(LayerSpec::Relu("relu1"));
  s.layers.push_back(LayerSpec::Conv("conv2", 64, 32, 5, 1));
  s.layers.push_back(LayerSpec::Relu("relu2"));
  s.layers.push_back(LayerSpec::Conv("conv3", 32, 32, 5, 1));
  s.layers.push_back(LayerSpec::Relu("relu3"));
  s.layers.push_back(LayerSpec::SpatialSoftmax("spatial_softmax", 1.f));
  s.layers.push_back(LayerSpec::RobotState("robot_state"));
  s.layers.push_back(LayerSpec::Dense("fc1", 64 + dof + 3, 40));
  s.layers.push_back(LayerSpec::Relu("fc1_relu"));
  s.layers.push_back(LayerSpec::Dense("fc2", 40, 40));
  s.layers.push_back(LayerSpec::Relu("fc2_relu"));
  s.layers.push_back(LayerSpec::Dense("head", 40, dof * (n_basis + 1)));
  SetHeadDefaults(&s, n_basis, 350, 1.f);
  s.trainer_version = "hndp model init";
  s.dataset_id = "random-init";
  return s;
}

ModelSpec SmallModelSpec(const RobotSpec& robot, int channels) {
  ModelSpec s;
  s.robot = robot;
  s.task = "test";
  s.name = "small";
  ImageSpec& im = s.image;
  im.width = im.height = 16;
  im.channels = channels;
  im.format = channels == 1 ? PixelFormat::kGray8 : PixelFormat::kRgb8;
  for (int c = 0; c < 3; ++c) {
    im.mean[c] = 0.5f;
    im.std[c] = 0.25f;
  }
  im.max_input_width = im.max_input_height = 256;
  const int dof = robot.model.dof;
  const int n_basis = 5;
  s.layers.push_back(LayerSpec::Conv("conv1", channels, 8, 3, 1));
  s.layers.push_back(LayerSpec::Relu("relu1"));
  s.layers.push_back(LayerSpec::Conv("conv2", 8, 8, 3, 2, 1));
  s.layers.push_back(LayerSpec::Relu("relu2"));
  s.layers.push_back(LayerSpec::SpatialSoftmax("spatial_softmax", 0.5f));
  s.layers.push_back(LayerSpec::RobotState("robot_state"));
  s.layers.push_back(LayerSpec::Dense("fc1", 16 + dof + 3, 16));
  s.layers.push_back(LayerSpec::Relu("fc1_relu"));
  s.layers.push_back(LayerSpec::Dense("head", 16, dof * (n_basis + 1)));
  // 2 s instead of 7 s: the same goal needs 12x the acceleration, so smaller goals.
  SetHeadDefaults(&s, n_basis, 100, 0.2f);
  s.trainer_version = "test";
  s.dataset_id = "random-init";
  return s;
}

ModelSpec StateModelSpec(const RobotSpec& robot, int state_size, int joint_position_offset,
                         int joint_velocity_offset, const std::vector<int>& hidden) {
  ModelSpec s;
  s.robot = robot;
  s.name = "state-ndp";
  s.input = InputKind::kState;
  StateInputSpec& in = s.state;
  in.size = state_size;
  in.mean.assign(size_t(std::max(state_size, 0)), 0.0);
  in.variance.assign(size_t(std::max(state_size, 0)), 1.0);
  in.joint_position_offset = joint_position_offset;
  in.joint_velocity_offset = joint_velocity_offset;
  const int dof = robot.model.dof;
  const int n_basis = 5;
  int width = state_size;
  for (size_t i = 0; i < hidden.size(); ++i) {
    const std::string n = std::to_string(i + 1);
    s.layers.push_back(LayerSpec::Dense("fc" + n, width, hidden[i]));
    s.layers.push_back(LayerSpec::Tanh("fc" + n + "_tanh"));
    width = hidden[i];
  }
  s.layers.push_back(LayerSpec::Dense("head", width, dof * (n_basis + 1)));
  // Five points at the RL environments' 20 Hz: one 0.25 s plan per decision.
  // Eight Euler sub-steps per point, as the NDP-PPO trainer (docs/RL.md, the
  // public code's l = 35 / T + 1): explicit Euler needs a_z dt well below 2,
  // and dt = tau / (T l) = 0.025 gives a_z dt = 0.625.
  SetHeadDefaults(&s, n_basis, 5, 0.2f);
  s.head.control_period = 0.05;
  s.head.substeps = 8;
  s.trainer_version = "hndp model init";
  s.dataset_id = "random-init";
  return s;
}

namespace {

// SplitMix64 (hndp/splitmix64.h): the same seed gives the same bytes on
// every platform.
struct Rng {
  uint64_t state;
  uint64_t Next() { return SplitMix64(state); }
  // Uniform in [-a, a].
  float Uniform(float a) { return float((double(Next() >> 11) * 0x1.0p-53 * 2 - 1) * a); }
};

}  // namespace

void FillRandomWeights(ModelSpec* spec, uint64_t seed) {
  Rng rng{seed};
  spec->seed = seed;
  for (size_t i = 0; i < spec->layers.size(); ++i) {
    LayerSpec& l = spec->layers[i];
    const bool last = i + 1 == spec->layers.size();
    float fan_in = 0;
    if (l.kind == LayerKind::kConv2D) {
      fan_in = float(l.in_channels) * l.kernel_h * l.kernel_w;
      l.weights.resize(size_t(l.out_channels) * l.kernel_h * l.kernel_w * l.in_channels);
      l.bias.assign(size_t(l.out_channels), 0.f);
    } else if (l.kind == LayerKind::kDense) {
      fan_in = float(l.in_features);
      l.weights.resize(size_t(l.out_features) * l.in_features);
      l.bias.assign(size_t(l.out_features), 0.f);
    } else {
      continue;
    }
    // He uniform for the trunk; the head 10x smaller so raw outputs stay ~0.1.
    const float a = std::sqrt(6.f / fan_in) * (last ? 0.1f : 1.f);
    for (float& w : l.weights) w = rng.Uniform(a);
  }
}

namespace {

namespace fbs = ::hndp::fb;
using flatbuffers::FlatBufferBuilder;
using flatbuffers::Offset;

Offset<flatbuffers::Vector<float>> AlignedFloats(FlatBufferBuilder& fbb,
                                                 const std::vector<float>& v,
                                                 bool misalign = false) {
  // Aligning for one element more puts the data 4 bytes before a boundary.
  fbb.ForceVectorAlignment(v.size() + (misalign ? 1 : 0), sizeof(float), kWeightAlignment);
  return fbb.CreateVector(v);
}

fbs::Pose ToFb(const Pose& p) {
  return fbs::Pose(flatbuffers::span<const double, 9>(p.rotation),
                   flatbuffers::span<const double, 3>(p.position));
}

}  // namespace

uint32_t RequiredSchemaVersion(const ModelSpec& spec) {
  if (spec.input == InputKind::kState) return spec.head.kind == HeadKind::kVanilla ? 3 : 2;
  for (const LayerSpec& l : spec.layers)
    if (l.kind == LayerKind::kTanh) return 2;
  return 1;
}

std::vector<uint8_t> BuildModel(const ModelSpec& spec) {
  FlatBufferBuilder fbb(1 << 16);
  const bool state_model = spec.input == InputKind::kState;
  Offset<fbs::ImageSpec> image;
  Offset<fbs::StateInput> state_input;
  if (state_model) {
    // An empty image table (required since v1): a v1 runtime then refuses the
    // file by its schema version instead of failing verification.
    image = fbs::CreateImageSpec(fbb);
    const StateInputSpec& st = spec.state;
    state_input = fbs::CreateStateInput(fbb, uint32_t(st.size), fbb.CreateVector(st.mean),
                                        fbb.CreateVector(st.variance), st.epsilon, st.clip,
                                        uint32_t(st.joint_position_offset),
                                        uint32_t(st.joint_velocity_offset));
  } else {
    const ImageSpec& im = spec.image;
    const int c = im.channels >= 0 && im.channels <= 3 ? im.channels : 3;
    auto mean = fbb.CreateVector(im.mean, size_t(c));
    auto std_dev = fbb.CreateVector(im.std, size_t(c));
    image = fbs::CreateImageSpec(
        fbb, uint32_t(im.width), uint32_t(im.height), uint32_t(im.channels),
        im.format == PixelFormat::kGray8 ? fbs::PixelFormat::Gray8 : fbs::PixelFormat::Rgb8, mean,
        std_dev, fbs::ResizePolicy::BilinearStretch, uint32_t(im.max_input_width),
        uint32_t(im.max_input_height));
  }

  std::vector<Offset<fbs::Layer>> layers;
  for (const LayerSpec& l : spec.layers) {
    auto name = fbb.CreateString(l.name);
    fbs::LayerOp type = fbs::LayerOp::NONE;
    Offset<void> op;
    switch (l.kind) {
      case LayerKind::kConv2D: {
        auto w = AlignedFloats(fbb, l.weights, spec.misalign_weights_for_tests);
        auto b = AlignedFloats(fbb, l.bias);
        op = fbs::CreateConv2D(fbb, uint32_t(l.in_channels), uint32_t(l.out_channels),
                               uint32_t(l.kernel_h), uint32_t(l.kernel_w), uint32_t(l.stride),
                               uint32_t(l.padding), w, b)
                 .Union();
        type = fbs::LayerOp::Conv2D;
        break;
      }
      case LayerKind::kRelu:
        op = fbs::CreateRelu(fbb).Union();
        type = fbs::LayerOp::Relu;
        break;
      case LayerKind::kSpatialSoftmax:
        op = fbs::CreateSpatialSoftmax(fbb, l.temperature).Union();
        type = fbs::LayerOp::SpatialSoftmax;
        break;
      case LayerKind::kRobotStateConcat:
        op = fbs::CreateRobotStateConcat(fbb, l.joint_positions, l.tool_position).Union();
        type = fbs::LayerOp::RobotStateConcat;
        break;
      case LayerKind::kDense: {
        auto w = AlignedFloats(fbb, l.weights);
        auto b = AlignedFloats(fbb, l.bias);
        op = fbs::CreateDense(fbb, uint32_t(l.in_features), uint32_t(l.out_features), w, b).Union();
        type = fbs::LayerOp::Dense;
        break;
      }
      case LayerKind::kTanh:
        op = fbs::CreateTanh(fbb).Union();
        type = fbs::LayerOp::Tanh;
        break;
    }
    layers.push_back(fbs::CreateLayer(fbb, name, type, op));
  }
  auto layer_vec = fbb.CreateVector(layers);

  const HeadSpec& h = spec.head;
  fbs::Head head_type;
  Offset<void> head;
  if (h.kind == HeadKind::kNdp) {
    auto dmp = fbs::CreateDmpSettings(
        fbb, h.forcing_scaled ? fbs::ForcingMode::Scaled : fbs::ForcingMode::Unscaled,
        uint32_t(h.n_basis), h.a_x, h.a_z, h.tau, uint32_t(h.points), uint32_t(h.substeps),
        h.control_period);
    auto gs = fbb.CreateVector(h.goal_scale);
    auto ws = fbb.CreateVector(h.weight_scale);
    head = fbs::CreateNdpHead(fbb, dmp, gs, ws).Union();
    head_type = fbs::Head::NdpHead;
  } else {
    auto basis = AlignedFloats(fbb, h.basis);
    auto ts = fbb.CreateVector(h.traj_scale);
    head = fbs::CreateVanillaHead(fbb, uint32_t(h.points), uint32_t(h.basis_size), basis, ts,
                                  h.control_period)
               .Union();
    head_type = fbs::Head::VanillaHead;
  }

  const RobotModel& rm = spec.robot.model;
  const int dof = rm.dof >= 0 && rm.dof <= kMaxJoints ? rm.dof : 0;
  std::vector<fbs::DhLink> links;
  std::vector<fbs::JointLimits> limits;
  for (int j = 0; j < dof; ++j) {
    const DhLink& l = rm.links[j];
    links.emplace_back(l.a, l.d, l.alpha, l.theta_offset);
    const JointLimits& q = rm.limits[j];
    limits.emplace_back(q.q_min, q.q_max, q.v_max, q.a_max, q.j_max);
  }
  auto robot_name = fbb.CreateString(spec.robot.name);
  auto joint_names = fbb.CreateVectorOfStrings(spec.robot.joint_names);
  auto link_vec = fbb.CreateVectorOfStructs(links);
  auto limit_vec = fbb.CreateVectorOfStructs(limits);
  const fbs::Pose flange = ToFb(rm.flange), tool = ToFb(rm.tool);
  auto robot = fbs::CreateRobot(fbb, robot_name, joint_names, link_vec, limit_vec, &flange, &tool);

  auto provenance = fbs::CreateProvenance(
      fbb, fbb.CreateString(spec.trainer_version), fbb.CreateString(spec.dataset_id),
      fbb.CreateString(spec.task), spec.seed, fbb.CreateString(spec.created_utc));
  auto name = fbb.CreateString(spec.name);
  // A non-zero placeholder so the hash field is stored; replaced below.
  auto root = fbs::CreateModel(fbb, spec.schema_version.value_or(RequiredSchemaVersion(spec)),
                               /*content_hash=*/1, name, image, layer_vec, head_type, head, robot,
                               provenance, state_input);
  fbs::FinishModelBuffer(fbb, root);

  std::vector<uint8_t> bytes(fbb.GetBufferPointer(), fbb.GetBufferPointer() + fbb.GetSize());
  auto* table = reinterpret_cast<flatbuffers::Table*>(fbs::GetMutableModel(bytes.data()));
  uint8_t* field = table->GetAddressOf(fbs::Model::VT_CONTENT_HASH);
  const uint64_t hash = ModelContentHash(bytes.data(), bytes.size(), size_t(field - bytes.data()));
  flatbuffers::WriteScalar<uint64_t>(field, hash);
  return bytes;
}

Status WriteModelFile(const ModelSpec& spec, const std::string& path) {
  const std::vector<uint8_t> bytes = BuildModel(spec);
  Model check;
  Status s = Model::LoadBytes(bytes.data(), bytes.size(), &check);
  if (!s.ok())
    return Status::Error(s.code(), "refusing to write %s: %s", path.c_str(), s.message());
  const std::string error = io::TryWriteFileAtomic(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  if (!error.empty()) return Status::Error(StatusCode::kIoError, "%s", error.c_str());
  return Status::Ok();
}

}  // namespace hndp
