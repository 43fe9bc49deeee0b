// Model::Load: verify, check, plan. Every refusal names the field or layer.
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>

#include "hndp/fnv1a.h"
#include "hndp/model.h"
#include "hndp_model_generated.h"
#include "model/model_impl.h"
#include "model/state_input.h"

namespace hndp {

void AlignedFree::operator()(void* p) const noexcept { std::free(p); }

AlignedBytes AllocateAligned(size_t bytes) {
  const size_t rounded = (bytes + kWeightAlignment - 1) / kWeightAlignment * kWeightAlignment;
  void* p = std::aligned_alloc(kWeightAlignment, rounded == 0 ? kWeightAlignment : rounded);
  return AlignedBytes(static_cast<uint8_t*>(p));
}

uint64_t ModelContentHash(const uint8_t* data, size_t size, size_t hole) noexcept {
  uint64_t h = kFnv1a64OffsetBasis;
  for (size_t i = 0; i < size; ++i) {
    const uint8_t byte = (i >= hole && i < hole + 8) ? 0 : data[i];
    h = Fnv1a64(&byte, 1, h);
  }
  return h;
}

const char* LayerKindName(LayerKind kind) noexcept {
  switch (kind) {
    case LayerKind::kConv2D:
      return "conv2d";
    case LayerKind::kRelu:
      return "relu";
    case LayerKind::kSpatialSoftmax:
      return "spatial_softmax";
    case LayerKind::kRobotStateConcat:
      return "robot_state";
    case LayerKind::kDense:
      return "dense";
    case LayerKind::kTanh:
      return "tanh";
  }
  return "?";
}

const char* InputKindName(InputKind kind) noexcept {
  return kind == InputKind::kState ? "state" : "image";
}

Model::Model() noexcept = default;
Model::~Model() = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;

namespace {

using flatbuffers::Vector;

// Sane bounds: anything beyond these is a corrupt or hostile file, not a model.
constexpr uint32_t kMaxChannels = 65536;
constexpr uint32_t kMaxKernel = 255;
constexpr uint32_t kMaxFeatures = 1u << 20;
constexpr uint32_t kMaxPoints = 1u << 20;
constexpr uint32_t kMaxBasis = 4096;
constexpr uint32_t kMaxSubsteps = 1000;

bool Finite(double x) { return std::isfinite(x); }

// Checks a float array: present, `expected` long, finite, 64-byte aligned.
// `what` is e.g. "layer 2 'conv2' weights".
Status CheckFloats(const Vector<float>* v, size_t expected, bool need_alignment, const char* what,
                   const char* expected_note = "") {
  if (v == nullptr) return Status::Error(StatusCode::kMissingField, "%s: missing", what);
  if (v->size() != expected)
    return Status::Error(StatusCode::kWeightCountMismatch, "%s: has %u values, expected %zu%s",
                         what, v->size(), expected, expected_note);
  const float* data = v->data();
  for (size_t i = 0; i < expected; ++i) {
    if (!std::isfinite(data[i]))
      return Status::Error(StatusCode::kNonFiniteWeight, "%s: value %zu is %s", what, i,
                           std::isnan(data[i]) ? "NaN" : "Inf");
  }
  if (need_alignment && reinterpret_cast<uintptr_t>(data) % kWeightAlignment != 0)
    return Status::Error(StatusCode::kMisalignedWeights,
                         "%s: not %zu-byte aligned in the file (write float arrays with "
                         "force_align, e.g. hndp::BuildModel, or load with "
                         "LoadOptions::allow_misaligned_weights)",
                         what, kWeightAlignment);
  return Status::Ok();
}

const char* Str(const flatbuffers::String* s) { return s ? s->c_str() : ""; }

// The array itself if 64-byte aligned, else an aligned copy owned by the model
// (only reached with LoadOptions::allow_misaligned_weights).
const float* Place(Model::Impl* m, const Vector<float>* v) {
  const float* data = v->data();
  if (reinterpret_cast<uintptr_t>(data) % kWeightAlignment == 0) return data;
  AlignedBytes copy = AllocateAligned(v->size() * sizeof(float));
  if (!copy) throw std::bad_alloc();
  std::memcpy(copy.get(), data, v->size() * sizeof(float));
  m->realigned.push_back(std::move(copy));
  return reinterpret_cast<const float*>(m->realigned.back().get());
}

Status CheckImage(const fb::ImageSpec& in, ImageSpec* out) {
  struct Side {
    const char* name;
    uint32_t value;
  } sides[] = {{"image.width", in.width()},
               {"image.height", in.height()},
               {"image.max_input_width", in.max_input_width()},
               {"image.max_input_height", in.max_input_height()}};
  for (const Side& s : sides) {
    if (s.value == 0) return Status::Error(StatusCode::kImageSizeZero, "%s is 0", s.name);
    if (s.value > uint32_t(kMaxImageSide))
      return Status::Error(StatusCode::kImageSizeAbsurd, "%s is %u (limit %d)", s.name, s.value,
                           kMaxImageSide);
  }
  const uint32_t c = in.channels();
  const bool gray = in.format() == fb::PixelFormat::Gray8;
  const bool rgb = in.format() == fb::PixelFormat::Rgb8;
  if (!gray && !rgb)
    return Status::Error(StatusCode::kBadImageSpec, "image.format %d is unknown",
                         static_cast<int>(in.format()));
  if ((gray && c != 1) || (rgb && c != 3))
    return Status::Error(StatusCode::kBadImageSpec, "image.channels is %u but format %s needs %d",
                         c, gray ? "gray8" : "rgb8", gray ? 1 : 3);
  if (in.resize() != fb::ResizePolicy::BilinearStretch)
    return Status::Error(StatusCode::kBadImageSpec, "image.resize policy %d is unknown",
                         static_cast<int>(in.resize()));
  if (!in.mean() || in.mean()->size() != c || !in.std() || in.std()->size() != c)
    return Status::Error(StatusCode::kBadImageSpec,
                         "image.mean and image.std need %u values each (have %u, %u)", c,
                         in.mean() ? in.mean()->size() : 0, in.std() ? in.std()->size() : 0);
  for (uint32_t i = 0; i < c; ++i) {
    const float m = in.mean()->Get(i), sd = in.std()->Get(i);
    if (!std::isfinite(m) || !std::isfinite(sd) || !(sd > 0))
      return Status::Error(StatusCode::kBadImageSpec,
                           "image.mean[%u] = %g, image.std[%u] = %g: need finite, std > 0", i, m, i,
                           sd);
    out->mean[i] = m;
    out->std[i] = sd;
  }
  out->width = int(in.width());
  out->height = int(in.height());
  out->channels = int(c);
  out->format = gray ? PixelFormat::kGray8 : PixelFormat::kRgb8;
  out->max_input_width = int(in.max_input_width());
  out->max_input_height = int(in.max_input_height());
  return Status::Ok();
}

bool FinitePose(const fb::Pose& p) {
  for (int i = 0; i < 9; ++i)
    if (!Finite(p.rotation()->Get(i))) return false;
  for (int i = 0; i < 3; ++i)
    if (!Finite(p.position()->Get(i))) return false;
  return true;
}

void CopyPose(const fb::Pose* in, Pose* out) {
  if (!in) return;  // identity
  for (int i = 0; i < 9; ++i) out->rotation[i] = in->rotation()->Get(i);
  for (int i = 0; i < 3; ++i) out->position[i] = in->position()->Get(i);
}

Status CheckRobot(const fb::Robot& in, Model::Impl* m) {
  const uint32_t dof = in.links() ? in.links()->size() : 0;
  if (dof < 1 || dof > uint32_t(kMaxJoints))
    return Status::Error(StatusCode::kBadRobot, "robot.links has %u joints (need 1..%d)", dof,
                         kMaxJoints);
  if (!in.limits() || in.limits()->size() != dof)
    return Status::Error(StatusCode::kBadRobot, "robot.limits has %u entries, robot.links %u",
                         in.limits() ? in.limits()->size() : 0, dof);
  if (!in.joint_names() || in.joint_names()->size() != dof)
    return Status::Error(StatusCode::kBadRobot, "robot.joint_names has %u entries, robot.links %u",
                         in.joint_names() ? in.joint_names()->size() : 0, dof);
  RobotModel& r = m->robot;
  r = RobotModel{};
  r.dof = int(dof);
  m->joint_names.resize(dof);
  for (uint32_t j = 0; j < dof; ++j) {
    const fb::DhLink* l = in.links()->Get(j);
    const fb::JointLimits* lim = in.limits()->Get(j);
    m->joint_names[j] = in.joint_names()->Get(j)->c_str();
    const char* name = m->joint_names[j];
    if (!Finite(l->a()) || !Finite(l->d()) || !Finite(l->alpha()) || !Finite(l->theta_offset()))
      return Status::Error(StatusCode::kBadRobot, "robot.links[%u] (%s): non-finite DH parameter",
                           j, name);
    const double vals[] = {lim->q_min(), lim->q_max(), lim->v_max(), lim->a_max(), lim->j_max()};
    for (double v : vals)
      if (!Finite(v))
        return Status::Error(StatusCode::kBadRobot, "robot.limits[%u] (%s): non-finite limit", j,
                             name);
    if (!(lim->q_min() < lim->q_max()))
      return Status::Error(StatusCode::kBadRobot, "robot.limits[%u] (%s): q_min %g >= q_max %g", j,
                           name, lim->q_min(), lim->q_max());
    if (!(lim->v_max() > 0) || !(lim->a_max() > 0) || !(lim->j_max() > 0))
      return Status::Error(StatusCode::kBadRobot,
                           "robot.limits[%u] (%s): v_max %g, a_max %g, j_max %g must be > 0", j,
                           name, lim->v_max(), lim->a_max(), lim->j_max());
    r.links[j] = DhLink{l->a(), l->d(), l->alpha(), l->theta_offset()};
    r.limits[j] = JointLimits{lim->q_min(), lim->q_max(), lim->v_max(), lim->a_max(), lim->j_max()};
  }
  if ((in.flange() && !FinitePose(*in.flange())) || (in.tool() && !FinitePose(*in.tool())))
    return Status::Error(StatusCode::kBadRobot, "robot.flange/tool: non-finite pose");
  CopyPose(in.flange(), &r.flange);
  CopyPose(in.tool(), &r.tool);
  m->robot_name = Str(in.name());
  return Status::Ok();
}

Status CheckHead(const fb::Model& root, const LoadOptions& options, Model::Impl* m) {
  const bool align = !options.allow_misaligned_weights;
  HeadInfo& h = m->head;
  h = HeadInfo{};
  h.dof = m->robot.dof;
  const int dof = h.dof;
  char what[96];
  if (const fb::NdpHead* ndp = root.head_as_NdpHead()) {
    const fb::DmpSettings& d = *ndp->dmp();
    h.kind = HeadKind::kNdp;
    if (d.n_basis() < 2 || d.n_basis() > kMaxBasis)
      return Status::Error(StatusCode::kBadHead, "head.dmp.n_basis is %u (need 2..%u)", d.n_basis(),
                           kMaxBasis);
    if (d.points() < 1 || d.points() > kMaxPoints)
      return Status::Error(StatusCode::kBadHead, "head.dmp.points is %u (need 1..%u)", d.points(),
                           kMaxPoints);
    if (d.substeps() < 1 || d.substeps() > kMaxSubsteps)
      return Status::Error(StatusCode::kBadHead, "head.dmp.substeps is %u (need 1..%u)",
                           d.substeps(), kMaxSubsteps);
    if (!(Finite(d.a_x()) && d.a_x() > 0) || !(Finite(d.a_z()) && d.a_z() > 0) ||
        !(Finite(d.tau()) && d.tau() > 0))
      return Status::Error(StatusCode::kBadHead, "head.dmp: a_x %g, a_z %g, tau %g must be > 0",
                           d.a_x(), d.a_z(), d.tau());
    if (d.forcing() != fb::ForcingMode::Scaled && d.forcing() != fb::ForcingMode::Unscaled)
      return Status::Error(StatusCode::kBadHead, "head.dmp.forcing %d is unknown",
                           static_cast<int>(d.forcing()));
    if (uint64_t(d.points()) * d.substeps() > (1u << 24))
      return Status::Error(StatusCode::kBadHead, "head.dmp: points x substeps = %llu is absurd",
                           static_cast<unsigned long long>(uint64_t(d.points()) * d.substeps()));
    h.n_basis = int(d.n_basis());
    h.points = int(d.points());
    h.substeps = int(d.substeps());
    h.a_x = d.a_x();
    h.a_z = d.a_z();
    h.tau = d.tau();
    h.forcing_scaled = d.forcing() == fb::ForcingMode::Scaled;
    h.control_period = d.control_period();
    h.outputs = dof * (h.n_basis + 1);
    Status s = CheckFloats(ndp->goal_scale(), dof, false, "head.goal_scale", " (one per joint)");
    if (!s.ok()) return s;
    s = CheckFloats(ndp->weight_scale(), dof, false, "head.weight_scale", " (one per joint)");
    if (!s.ok()) return s;
    h.goal_scale = ndp->goal_scale()->data();
    h.weight_scale = ndp->weight_scale()->data();
  } else if (const fb::VanillaHead* van = root.head_as_VanillaHead()) {
    h.kind = HeadKind::kVanilla;
    if (van->points() < 1 || van->points() > kMaxPoints)
      return Status::Error(StatusCode::kBadHead, "head.points is %u (need 1..%u)", van->points(),
                           kMaxPoints);
    if (van->basis_size() < 1 || van->basis_size() > van->points())
      return Status::Error(StatusCode::kBadHead, "head.basis_size is %u (need 1..points = %u)",
                           van->basis_size(), van->points());
    h.points = int(van->points());
    h.basis_size = int(van->basis_size());
    h.control_period = van->control_period();
    h.outputs = dof * h.basis_size;
    std::snprintf(what, sizeof what, "head.basis");
    Status s = CheckFloats(van->basis(), size_t(h.points) * size_t(h.basis_size), align, what,
                           " (points x basis_size)");
    if (!s.ok()) return s;
    s = CheckFloats(van->traj_scale(), dof, false, "head.traj_scale", " (one per joint)");
    if (!s.ok()) return s;
    h.basis = Place(m, van->basis());
    h.traj_scale = van->traj_scale()->data();
  } else {
    return Status::Error(StatusCode::kMissingField, "head: missing or of unknown type %d",
                         static_cast<int>(root.head_type()));
  }
  if (!(Finite(h.control_period) && h.control_period > 0 && h.control_period <= 10))
    return Status::Error(StatusCode::kBadHead, "head control_period is %g s (need 0 < P <= 10)",
                         h.control_period);
  return Status::Ok();
}

Status CheckLayers(const fb::Model& root, const LoadOptions& options, Model::Impl* m) {
  const bool align = !options.allow_misaligned_weights;
  const auto* layers = root.layers();
  const uint32_t n = layers->size();
  if (n == 0) return Status::Error(StatusCode::kBadLayer, "layers: empty");
  if (n > uint32_t(kMaxLayers))
    return Status::Error(StatusCode::kTooManyLayers, "layers: %u (limit %d)", n, kMaxLayers);
  const bool state_model = m->input_kind == InputKind::kState;
  Shape cur = state_model ? Shape{1, 1, m->state.size, false}
                          : Shape{m->image.height, m->image.width, m->image.channels, true};
  m->layers.resize(n);
  char what[160];
  for (uint32_t i = 0; i < n; ++i) {
    const fb::Layer* fl = layers->Get(i);
    LayerInfo& L = m->layers[i];
    L.name = Str(fl->name());
    L.input = cur;
    auto where = [&](const char* field) {
      std::snprintf(what, sizeof what, "layer %u '%s' (%s)%s%s", i, L.name, LayerKindName(L.kind),
                    field[0] ? " " : "", field);
      return what;
    };
    const fb::LayerOp op = fl->op_type();
    if (state_model && (op == fb::LayerOp::Conv2D || op == fb::LayerOp::SpatialSoftmax ||
                        op == fb::LayerOp::RobotStateConcat))
      return Status::Error(
          StatusCode::kBadLayer,
          "layer %u '%s': %s is not allowed in a state-input model (its layers "
          "are dense, relu and tanh)",
          i, L.name,
          LayerKindName(op == fb::LayerOp::Conv2D           ? LayerKind::kConv2D
                        : op == fb::LayerOp::SpatialSoftmax ? LayerKind::kSpatialSoftmax
                                                            : LayerKind::kRobotStateConcat));
    switch (op) {
      case fb::LayerOp::Conv2D: {
        const fb::Conv2D& c = *fl->op_as_Conv2D();
        L.kind = LayerKind::kConv2D;
        if (!cur.spatial)
          return Status::Error(StatusCode::kShapeMismatch,
                               "%s: needs an image-shaped input, got "
                               "a vector of %d",
                               where(""), cur.c);
        if (c.in_channels() != uint32_t(cur.c))
          return Status::Error(StatusCode::kShapeMismatch,
                               "%s: in_channels %u, but its input is %dx%dx%d", where(""),
                               c.in_channels(), cur.h, cur.w, cur.c);
        if (c.out_channels() < 1 || c.out_channels() > kMaxChannels || c.kernel_h() < 1 ||
            c.kernel_h() > kMaxKernel || c.kernel_w() < 1 || c.kernel_w() > kMaxKernel ||
            c.stride() < 1 || c.stride() > kMaxKernel || c.padding() >= c.kernel_h() ||
            c.padding() >= c.kernel_w())
          return Status::Error(StatusCode::kBadLayer,
                               "%s: out_channels %u, kernel %ux%u, stride %u, padding %u invalid",
                               where(""), c.out_channels(), c.kernel_h(), c.kernel_w(), c.stride(),
                               c.padding());
        const int kh = int(c.kernel_h()), kw = int(c.kernel_w()), s = int(c.stride()),
                  p = int(c.padding());
        if (cur.h + 2 * p < kh || cur.w + 2 * p < kw)
          return Status::Error(StatusCode::kShapeMismatch,
                               "%s: kernel %dx%d larger than its padded input %dx%d", where(""), kh,
                               kw, cur.h + 2 * p, cur.w + 2 * p);
        L.kernel_h = kh;
        L.kernel_w = kw;
        L.stride = s;
        L.padding = p;
        const size_t count = size_t(c.out_channels()) * kh * kw * size_t(cur.c);
        char note[96];
        std::snprintf(note, sizeof note, " (OHWI %u x %d x %d x %d)", c.out_channels(), kh, kw,
                      cur.c);
        Status st = CheckFloats(c.weights(), count, align, where("weights"), note);
        if (!st.ok()) return st;
        st = CheckFloats(c.bias(), c.out_channels(), align, where("bias"), " (out_channels)");
        if (!st.ok()) return st;
        L.weights = Place(m, c.weights());
        L.weight_count = count;
        L.bias = Place(m, c.bias());
        cur = Shape{(cur.h + 2 * p - kh) / s + 1, (cur.w + 2 * p - kw) / s + 1,
                    int(c.out_channels()), true};
        L.macs = double(cur.size()) * kh * kw * L.input.c;
        m->parameter_count += count + c.out_channels();
        break;
      }
      case fb::LayerOp::Relu:
        L.kind = LayerKind::kRelu;
        break;
      case fb::LayerOp::Tanh:
        L.kind = LayerKind::kTanh;
        break;
      case fb::LayerOp::SpatialSoftmax: {
        L.kind = LayerKind::kSpatialSoftmax;
        const float t = fl->op_as_SpatialSoftmax()->temperature();
        if (!cur.spatial)
          return Status::Error(StatusCode::kShapeMismatch, "%s: needs an image-shaped input",
                               where(""));
        if (!std::isfinite(t))
          return Status::Error(StatusCode::kNonFiniteWeight, "%s temperature is %s", where(""),
                               std::isnan(t) ? "NaN" : "Inf");
        if (!(t > 0))
          return Status::Error(StatusCode::kBadLayer, "%s temperature %g must be > 0", where(""),
                               t);
        L.temperature = t;
        cur = Shape{1, 1, 2 * cur.c, false};
        m->parameter_count += 1;
        break;
      }
      case fb::LayerOp::RobotStateConcat: {
        L.kind = LayerKind::kRobotStateConcat;
        const fb::RobotStateConcat& r = *fl->op_as_RobotStateConcat();
        if (cur.spatial)
          return Status::Error(StatusCode::kShapeMismatch,
                               "%s: needs a feature vector (put a spatial_softmax before it)",
                               where(""));
        if (m->feature_count != 0)
          return Status::Error(StatusCode::kBadLayer, "%s: only one robot_state layer allowed",
                               where(""));
        L.joint_positions = r.joint_positions();
        L.tool_position = r.tool_position();
        cur.c += (L.joint_positions ? m->robot.dof : 0) + (L.tool_position ? 3 : 0);
        m->feature_count = cur.c;
        break;
      }
      case fb::LayerOp::Dense: {
        L.kind = LayerKind::kDense;
        const fb::Dense& d = *fl->op_as_Dense();
        if (cur.spatial)
          return Status::Error(StatusCode::kShapeMismatch,
                               "%s: needs a feature vector, got %dx%dx%d", where(""), cur.h, cur.w,
                               cur.c);
        if (d.in_features() != uint32_t(cur.c))
          return Status::Error(StatusCode::kShapeMismatch,
                               "%s: in_features %u, but its input has %d features", where(""),
                               d.in_features(), cur.c);
        if (d.out_features() < 1 || d.out_features() > kMaxFeatures)
          return Status::Error(StatusCode::kBadLayer, "%s: out_features %u (need 1..%u)", where(""),
                               d.out_features(), kMaxFeatures);
        const size_t count = size_t(d.out_features()) * d.in_features();
        char note[64];
        std::snprintf(note, sizeof note, " (out %u x in %u)", d.out_features(), d.in_features());
        Status st = CheckFloats(d.weights(), count, align, where("weights"), note);
        if (!st.ok()) return st;
        st = CheckFloats(d.bias(), d.out_features(), align, where("bias"), " (out_features)");
        if (!st.ok()) return st;
        L.weights = Place(m, d.weights());
        L.weight_count = count;
        L.bias = Place(m, d.bias());
        cur = Shape{1, 1, int(d.out_features()), false};
        L.macs = double(count);
        m->parameter_count += count + d.out_features();
        break;
      }
      default:
        return Status::Error(StatusCode::kMissingField, "layer %u '%s': missing or unknown op %d",
                             i, L.name, static_cast<int>(fl->op_type()));
    }
    L.output = cur;
    m->total_macs += L.macs;
  }
  if (cur.spatial || cur.c != m->head.outputs)
    return Status::Error(
        StatusCode::kBadHead, "last layer '%s' outputs %s%d values, the %s head needs %d (%s)",
        m->layers.back().name, cur.spatial ? "an image of " : "", int(cur.size()),
        m->head.kind == HeadKind::kNdp ? "NDP" : "vanilla", m->head.outputs,
        m->head.kind == HeadKind::kNdp ? "dof x (n_basis + 1)" : "dof x basis_size");
  return Status::Ok();
}

// Fuses ReLUs, packs conv weights, lays out the arena.
Status Plan(const LoadOptions& options, Model::Impl* m) {
  const int n = int(m->layers.size());
  m->steps.assign(n, Step{});
  size_t packed_floats = 0;
  size_t max_act = 0, max_scratch = 0;
  for (int i = 0; i < n; ++i) {
    Step& st = m->steps[i];
    const LayerInfo& L = m->layers[i];
    st.layer = i;
    max_act = std::max(max_act, L.output.size());
    if (L.kind == LayerKind::kConv2D || L.kind == LayerKind::kDense) {
      if (i + 1 < n && m->layers[i + 1].kind == LayerKind::kRelu) {
        st.relu = true;
        m->steps[i + 1].skip = true;
      }
    }
    if (L.kind == LayerKind::kConv2D) {
      st.conv = kernels::ConvShape{L.input.h,  L.input.w,  L.input.c, L.output.c,
                                   L.kernel_h, L.kernel_w, L.stride,  L.padding};
      packed_floats += (kernels::PackedConvWeightsFloats(st.conv) + 15) / 16 * 16;
      max_scratch = std::max(max_scratch, kernels::ConvScratchFloats(st.conv));
    }
    // A relu that could not be fused runs in place; i+1 was marked above.
    if (st.skip && L.kind != LayerKind::kRelu) st.skip = false;
  }

  // Arena: 64-byte aligned regions, sizes in floats.
  ArenaPlan& p = m->plan;
  size_t offset = 0;
  auto region = [&](size_t floats) {
    ArenaRegion r{offset, floats};
    offset += (floats * sizeof(float) + kWeightAlignment - 1) / kWeightAlignment * kWeightAlignment;
    return r;
  };
  const HeadInfo& h = m->head;
  const size_t traj = size_t(h.points) * size_t(h.dof);
  const bool state_model = m->input_kind == InputKind::kState;
  p.input = region(state_model ? size_t(m->state.size)
                               : size_t(m->image.width) * m->image.height * m->image.channels);
  p.ping = region(max_act);
  p.pong = region(max_act);
  p.conv_scratch = region(max_scratch);
  p.features = region(size_t(m->feature_count));
  if (state_model) {  // the dense layers start from the normalised observation
    p.features = p.input;
    m->feature_count = m->state.size;
  }
  p.head_output = region(size_t(h.outputs));
  p.goal = region(size_t(h.dof));
  p.weights = region(size_t(h.dof) * size_t(h.n_basis));
  p.y0 = region(size_t(h.dof));
  p.dy0 = region(size_t(h.dof));
  p.position = region(traj);
  p.velocity = region(traj);
  p.acceleration = region(traj);
  p.total_bytes = offset;
  if (p.total_bytes > options.max_arena_bytes)
    return Status::Error(StatusCode::kArenaOverCap,
                         "arena: this model needs %zu bytes of working memory, over the cap of "
                         "%zu (LoadOptions::max_arena_bytes)",
                         p.total_bytes, options.max_arena_bytes);

  m->packed_conv = AllocateAligned(packed_floats * sizeof(float));
  if (!m->packed_conv) return Status::Error(StatusCode::kInternal, "out of memory packing weights");
  float* dst = reinterpret_cast<float*>(m->packed_conv.get());
  for (int i = 0; i < n; ++i) {
    if (m->layers[i].kind != LayerKind::kConv2D) continue;
    Step& st = m->steps[i];
    kernels::PackConvWeights(st.conv, m->layers[i].weights, dst);
    st.packed_weights = dst;
    dst += (kernels::PackedConvWeightsFloats(st.conv) + 15) / 16 * 16;
  }

  if (h.kind == HeadKind::kNdp) {
    DmpSettings& d = m->dmp;
    d.dof = h.dof;
    d.n_basis = h.n_basis;
    d.points = h.points;
    d.substeps_per_point = h.substeps;
    d.a_x = h.a_x;
    d.a_z = h.a_z;
    d.tau = h.tau;
    d.forcing = h.forcing_scaled ? ForcingMode::kScaled : ForcingMode::kUnscaled;
    if (const char* e = DmpSettingsError(d))
      return Status::Error(StatusCode::kBadHead, "head.dmp: %s", e);
    m->response_map = DmpResponseMap<float>(d);
  }
  return Status::Ok();
}

Status LoadOwned(AlignedBytes buffer, size_t size, const LoadOptions& options,
                 std::unique_ptr<Model::Impl>* out) {
  const uint8_t* buf = buffer.get();
  if (size < 8)
    return Status::Error(StatusCode::kTooSmall, "file is %zu bytes, too small for a model", size);
  if (!flatbuffers::BufferHasIdentifier(buf, fb::ModelIdentifier()))
    return Status::Error(StatusCode::kWrongIdentifier,
                         "not an hndp model: file identifier is '%c%c%c%c', expected 'HNDP'",
                         std::isprint(buf[4]) ? buf[4] : '?', std::isprint(buf[5]) ? buf[5] : '?',
                         std::isprint(buf[6]) ? buf[6] : '?', std::isprint(buf[7]) ? buf[7] : '?');
  flatbuffers::Verifier verifier(buf, size);  // defaults: depth 64, 1e6 tables, alignment
  if (!fb::VerifyModelBuffer(verifier))
    return Status::Error(StatusCode::kVerifierFailed,
                         "FlatBuffers verification failed (truncated or corrupt file, %zu bytes)",
                         size);
  const fb::Model& root = *fb::GetModel(buf);
  const uint32_t version = root.schema_version();
  if (version > kSchemaVersion)
    return Status::Error(StatusCode::kFutureSchemaVersion,
                         "schema_version %u is newer than this runtime reads (%u): upgrade hndp",
                         version, kSchemaVersion);
  if (version < kMinSchemaVersion)
    return Status::Error(StatusCode::kOldSchemaVersion,
                         "schema_version %u is older than the oldest supported (%u)", version,
                         kMinSchemaVersion);
  const uint8_t* hash_field =
      reinterpret_cast<const flatbuffers::Table*>(&root)->GetAddressOf(fb::Model::VT_CONTENT_HASH);
  if (hash_field == nullptr)
    return Status::Error(StatusCode::kMissingHash, "content_hash is missing");
  const uint64_t stored = root.content_hash();
  const uint64_t actual = ModelContentHash(buf, size, size_t(hash_field - buf));
  if (stored != actual)
    return Status::Error(StatusCode::kHashMismatch,
                         "content_hash is %016llx but the bytes hash to %016llx (corrupt or "
                         "edited file)",
                         static_cast<unsigned long long>(stored),
                         static_cast<unsigned long long>(actual));

  auto m = std::make_unique<Model::Impl>();
  m->schema_version = version;
  m->content_hash = stored;
  m->name = Str(root.name());
  const fb::StateInput* state = root.state_input();
  Status s = state ? Status::Ok() : CheckImage(*root.image(), &m->image);
  if (!s.ok()) return s;
  s = CheckRobot(*root.robot(), m.get());
  if (!s.ok()) return s;
  if (state) {  // after the robot: the joint offsets need its dof
    s = CheckStateInput(*state, *root.image(), m.get());
    if (!s.ok()) return s;
  }
  s = CheckHead(root, options, m.get());
  if (!s.ok()) return s;
  if (state && m->head.kind == HeadKind::kVanilla && version < 3)
    return Status::Error(StatusCode::kBadHead,
                         "head: a state-input model with a vanilla head needs schema version 3, "
                         "the file says %u",
                         version);
  s = CheckLayers(root, options, m.get());
  if (!s.ok()) return s;
  if (const fb::Provenance* pv = root.provenance()) {
    m->provenance.trainer_version = Str(pv->trainer_version());
    m->provenance.dataset_id = Str(pv->dataset_id());
    m->provenance.task = Str(pv->task());
    m->provenance.seed = pv->seed();
    m->provenance.created_utc = Str(pv->created_utc());
  }
  s = Plan(options, m.get());
  if (!s.ok()) return s;
  // Impl holds pointers into buffer; moving the unique_ptr keeps them valid.
  m->buffer = std::move(buffer);
  m->size = size;
  *out = std::move(m);
  return Status::Ok();
}

}  // namespace

Status Model::LoadBytes(const void* data, size_t size, Model* out, const LoadOptions& options) {
  if (out == nullptr)
    return Status::Error(StatusCode::kInvalidArgument, "Model::LoadBytes: out is null");
  out->impl_.reset();
  if (data == nullptr && size != 0)
    return Status::Error(StatusCode::kInvalidArgument, "Model::LoadBytes: data is null");
  if (size > options.max_file_bytes)
    return Status::Error(StatusCode::kTooLarge, "model is %zu bytes, over the limit of %zu", size,
                         options.max_file_bytes);
  try {
    AlignedBytes buffer = AllocateAligned(size);
    if (!buffer) return Status::Error(StatusCode::kInternal, "out of memory (%zu bytes)", size);
    if (size) std::memcpy(buffer.get(), data, size);
    return LoadOwned(std::move(buffer), size, options, &out->impl_);
  } catch (const std::bad_alloc&) {
    return Status::Error(StatusCode::kInternal, "out of memory loading the model");
  } catch (const std::exception& e) {
    return Status::Error(StatusCode::kInternal, "loading the model: %s", e.what());
  }
}

Status Model::Load(const char* path, Model* out, const LoadOptions& options) {
  if (out == nullptr || path == nullptr)
    return Status::Error(StatusCode::kInvalidArgument, "Model::Load: null argument");
  out->impl_.reset();
  struct stat st {};
  if (::stat(path, &st) == 0 && !S_ISREG(st.st_mode))
    return Status::Error(StatusCode::kIoError, "%s: not a regular file", path);
  std::FILE* f = std::fopen(path, "rb");
  if (!f)
    return Status::Error(StatusCode::kIoError, "%s: cannot open: %s", path, std::strerror(errno));
  Status s;
  try {
    if (std::fseek(f, 0, SEEK_END) != 0) {
      s = Status::Error(StatusCode::kIoError, "%s: cannot seek: %s", path, std::strerror(errno));
    } else {
      const long end = std::ftell(f);
      std::rewind(f);
      if (end < 0) {
        s = Status::Error(StatusCode::kIoError, "%s: not a regular file", path);
      } else if (size_t(end) > options.max_file_bytes) {
        s = Status::Error(StatusCode::kTooLarge, "%s: %ld bytes, over the limit of %zu", path, end,
                          options.max_file_bytes);
      } else {
        const size_t size = size_t(end);
        AlignedBytes buffer = AllocateAligned(size);
        if (!buffer) {
          s = Status::Error(StatusCode::kInternal, "%s: out of memory (%zu bytes)", path, size);
        } else if (size && std::fread(buffer.get(), 1, size, f) != size) {
          s = Status::Error(StatusCode::kIoError, "%s: short read", path);
        } else {
          s = LoadOwned(std::move(buffer), size, options, &out->impl_);
          if (!s.ok()) {
            // Prefix the path so the one-line error names the file.
            Status prefixed = Status::Error(s.code(), "%s: %s", path, s.message());
            s = prefixed;
          }
        }
      }
    }
  } catch (const std::bad_alloc&) {
    s = Status::Error(StatusCode::kInternal, "%s: out of memory loading the model", path);
  } catch (const std::exception& e) {
    s = Status::Error(StatusCode::kInternal, "%s: %s", path, e.what());
  }
  std::fclose(f);
  return s;
}

const char* Model::name() const noexcept { return impl_->name; }
uint32_t Model::schema_version() const noexcept { return impl_->schema_version; }
uint64_t Model::content_hash() const noexcept { return impl_->content_hash; }
size_t Model::file_bytes() const noexcept { return impl_->size; }
const uint8_t* Model::file_data() const noexcept { return impl_->buffer.get(); }
InputKind Model::input_kind() const noexcept { return impl_->input_kind; }
const ImageSpec& Model::image() const noexcept { return impl_->image; }
const StateInputInfo& Model::state_input() const noexcept { return impl_->state; }
int Model::layer_count() const noexcept { return int(impl_->layers.size()); }
const LayerInfo& Model::layer(int i) const noexcept { return impl_->layers[size_t(i)]; }
const HeadInfo& Model::head() const noexcept { return impl_->head; }
const RobotModel& Model::robot() const noexcept { return impl_->robot; }
const char* Model::joint_name(int joint) const noexcept {
  return joint >= 0 && joint < int(impl_->joint_names.size()) ? impl_->joint_names[size_t(joint)]
                                                              : "";
}
const char* Model::robot_name() const noexcept { return impl_->robot_name; }
const Provenance& Model::provenance() const noexcept { return impl_->provenance; }
size_t Model::arena_bytes() const noexcept { return impl_->plan.total_bytes; }
double Model::total_macs() const noexcept { return impl_->total_macs; }
size_t Model::parameter_count() const noexcept { return impl_->parameter_count; }

}  // namespace hndp
