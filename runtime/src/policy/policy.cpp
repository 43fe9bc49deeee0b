// Policy::Infer: image + joint state -> checked trajectory, inside one arena.
#include "hndp/policy.h"

#include <cmath>
#include <cstring>
#include <new>

#include "hndp/dmp.h"
#include "hndp/kinematics.h"
#include "kernels/kernels.h"
#include "model/model_impl.h"
#include "policy/policy_state.h"

namespace hndp {

Policy::Policy() = default;
Policy::~Policy() = default;

Status Policy::Create(std::shared_ptr<const Model> model, std::unique_ptr<Policy>* out,
                      const PolicyOptions& options) {
  if (out == nullptr)
    return Status::Error(StatusCode::kInvalidArgument, "Policy::Create: out is null");
  out->reset();
  if (!model || !model->loaded())
    return Status::Error(StatusCode::kNotLoaded, "Policy::Create: the model is not loaded");
  try {
    std::unique_ptr<Policy> p(new Policy());
    p->model_ = std::move(model);
    p->options_ = options;
    p->state_ = std::make_unique<State>();
    const Model::Impl& m = *p->model_->impl();
    p->state_->arena = AllocateAligned(m.plan.total_bytes);
    if (!p->state_->arena)
      return Status::Error(StatusCode::kInternal, "Policy::Create: cannot allocate %zu bytes",
                           m.plan.total_bytes);
    // Touch every page now so the first Infer takes no page faults.
    std::memset(p->state_->arena.get(), 0, m.plan.total_bytes);
    p->state_->kernels = &kernels::BestKernels();
    if (m.head.kind == HeadKind::kNdp) p->state_->response_map = m.response_map;
    p->feature_count_ = m.feature_count;
    p->features_ = p->state_->Region(m.plan.features);
    p->head_output_ = p->state_->Region(m.plan.head_output);
    p->dmp_goal_ = p->state_->Region(m.plan.goal);
    p->dmp_weights_ = p->state_->Region(m.plan.weights);
    *out = std::move(p);
    return Status::Ok();
  } catch (const std::bad_alloc&) {
    return Status::Error(StatusCode::kInternal, "Policy::Create: out of memory");
  }
}

const char* Policy::kernel_name() const noexcept {
  return options_.reference_kernels ? "reference" : kernels::IsaName(state_->kernels->isa);
}

bool Policy::State::AllFinite(const float* x, size_t n) noexcept {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

void Policy::State::NdpRollout(const Model::Impl& m, const float* o, const double* q,
                               const double* dq, TrajectoryView* out) noexcept {
  const HeadInfo& head = m.head;
  const int dof = head.dof, N = head.n_basis;
  float* goal = Region(m.plan.goal);
  float* w = Region(m.plan.weights);
  float* y0 = Region(m.plan.y0);
  float* dy0 = Region(m.plan.dy0);
  float* y = Region(m.plan.position);
  float* dy = Region(m.plan.velocity);
  float* ddy = Region(m.plan.acceleration);
  // DMP time runs over tau for the T points; the robot's over T * period.
  const double k = DmpTimeScale(m.dmp, head.control_period);
  for (int d = 0; d < dof; ++d) {
    const float* od = o + size_t(d) * size_t(N + 1);
    y0[d] = float(q[d]);
    dy0[d] = dq ? float(dq[d] / k) : 0.f;
    goal[d] = float(q[d] + double(head.goal_scale[d]) * od[0]);
    for (int i = 0; i < N; ++i) w[d * N + i] = head.weight_scale[d] * od[1 + i];
  }
  response_map.Rollout(w, goal, y0, dy0, y, dy, ddy);
  const size_t n = size_t(head.points) * size_t(dof);
  const float kv = float(k), ka = float(k * k);
  for (size_t i = 0; i < n; ++i) {
    dy[i] *= kv;
    ddy[i] *= ka;
  }
  out->velocity = dy;
  out->acceleration = ddy;
}

Status Policy::Infer(const ImageView& image, const JointState& state,
                     TrajectoryView* trajectory) noexcept {
  report_ = SafetyReport{};
  if (trajectory == nullptr)
    return Status::Error(StatusCode::kInvalidArgument, "infer: trajectory is null");
  *trajectory = TrajectoryView{};
  const Model::Impl& m = *model_->impl();
  const ImageSpec& spec = m.image;
  const HeadInfo& head = m.head;
  const int dof = head.dof;

  // ---- arguments
  if (m.input_kind != InputKind::kImage)
    return Status::Error(StatusCode::kInputKindMismatch,
                         "infer: model '%s' takes a state vector of %d values, not an image "
                         "(use InferState)",
                         m.name, m.state.size);
  if (image.data == nullptr || image.width <= 0 || image.height <= 0)
    return Status::Error(StatusCode::kInvalidArgument, "infer: image is empty (%dx%d)", image.width,
                         image.height);
  if (image.channels != spec.channels)
    return Status::Error(StatusCode::kImageChannelMismatch,
                         "infer: image has %d channels, the model expects %d (%s)", image.channels,
                         spec.channels, spec.format == PixelFormat::kGray8 ? "gray8" : "rgb8");
  if (image.width > spec.max_input_width || image.height > spec.max_input_height)
    return Status::Error(StatusCode::kImageTooLarge,
                         "infer: image is %dx%d, the model accepts at most %dx%d", image.width,
                         image.height, spec.max_input_width, spec.max_input_height);
  const size_t packed_row = size_t(image.width) * size_t(image.channels);
  const size_t row_bytes = image.row_bytes == 0 ? packed_row : image.row_bytes;
  if (row_bytes < packed_row)
    return Status::Error(StatusCode::kInvalidArgument,
                         "infer: image row_bytes %zu < width x channels %zu", row_bytes,
                         packed_row);
  if (state.position == nullptr || state.dof != dof)
    return Status::Error(StatusCode::kInvalidArgument,
                         "infer: joint state has %d joints, the model's robot has %d", state.dof,
                         dof);
  for (int d = 0; d < dof; ++d) {
    if (!std::isfinite(state.position[d]) ||
        (state.velocity != nullptr && !std::isfinite(state.velocity[d])))
      return Status::Error(StatusCode::kNonFiniteInput, "infer: joint %d (%s) state is not finite",
                           d, model_->joint_name(d));
  }

  const State& st = *state_;
  const kernels::KernelSet& ks = *st.kernels;
  const bool ref = options_.reference_kernels;
  float* ping = st.Region(m.plan.ping);
  float* pong = st.Region(m.plan.pong);
  float* input = st.Region(m.plan.input);
  float* features = st.Region(m.plan.features);

  // ---- image -> normalised network input
  const kernels::ImageU8 src{image.data, image.width, image.height, image.channels, row_bytes};
  if (ref)
    kernels::ref::ResizeNormalize(src, spec.width, spec.height, spec.mean, spec.std, input);
  else
    ks.resize_normalize(src, spec.width, spec.height, spec.mean, spec.std, input);

  // ---- layers
  float* cur = input;
  auto next = [&]() { return cur == ping ? pong : ping; };
  for (const Step& step : m.steps) {
    if (step.skip) continue;
    const LayerInfo& L = m.layers[size_t(step.layer)];
    switch (L.kind) {
      case LayerKind::kConv2D: {
        float* out = next();
        if (ref)
          kernels::ref::Conv2d(step.conv, cur, L.weights, L.bias, step.relu, out);
        else
          ks.conv2d(step.conv, cur, step.packed_weights, L.bias, step.relu,
                    st.Region(m.plan.conv_scratch), out);
        cur = out;
        break;
      }
      case LayerKind::kRelu:
      case LayerKind::kTanh:
      case LayerKind::kDense:
        cur = st.VectorStep(step, L, ref, cur, ping, pong);
        break;
      case LayerKind::kSpatialSoftmax: {
        float* out = next();
        if (ref)
          kernels::ref::SpatialSoftmax(L.input.h, L.input.w, L.input.c, L.temperature, cur, out);
        else
          ks.spatial_softmax(L.input.h, L.input.w, L.input.c, L.temperature, cur, out);
        cur = out;
        break;
      }
      case LayerKind::kRobotStateConcat: {
        int n = L.input.c;
        std::memmove(features, cur, size_t(n) * sizeof(float));
        if (L.joint_positions)
          for (int d = 0; d < dof; ++d) features[n++] = float(state.position[d]);
        if (L.tool_position) {
          Pose tool;
          if (!ForwardKinematics(m.robot, state.position, &tool))
            return Status::Error(StatusCode::kInvalidArgument, "infer: forward kinematics failed");
          for (int k = 0; k < 3; ++k) features[n++] = float(tool.position[k]);
        }
        cur = features;
        break;
      }
    }
  }
  float* o = st.Region(m.plan.head_output);
  std::memcpy(o, cur, size_t(head.outputs) * sizeof(float));
  if (!State::AllFinite(o, size_t(head.outputs)))
    return Status::Error(StatusCode::kNonFiniteOutput, "infer: the network output is not finite");

  // ---- head -> trajectory
  float* y = st.Region(m.plan.position);
  const int T = head.points;
  trajectory->points = T;
  trajectory->dof = dof;
  trajectory->period = head.control_period;
  trajectory->position = y;
  if (head.kind == HeadKind::kNdp) {
    state_->NdpRollout(m, o, state.position, state.velocity, trajectory);
  } else {
    State::VanillaPlan(m, o, state.position, y);
  }

  // ---- safety
  if (options_.check_safety && !CheckTrajectory(m.robot, *trajectory, state.position,
                                                state.velocity, options_.safety, &report_)) {
    char first[160] = "";
    if (report_.reported > 0) {
      const Violation& v = report_.violations[0];
      FormatViolation(v, model_->joint_name(v.joint), first, sizeof first);
    }
    return Status::Error(StatusCode::kUnsafeTrajectory,
                         "unsafe trajectory: %d limit violation(s); first: %s",
                         report_.violation_count, first);
  }
  return Status::Ok();
}

}  // namespace hndp
