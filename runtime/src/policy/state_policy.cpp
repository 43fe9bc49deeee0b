// Policy::InferState: observation -> normalised input -> dense/tanh layers ->
// plan (NDP or vanilla head) from the joint state inside the observation ->
// plan-chunk check.
// The same arena, kernels and DMP response map as Policy::Infer.
#include <cmath>
#include <cstring>

#include "hndp/policy.h"
#include "model/model_impl.h"
#include "policy/policy_state.h"

namespace hndp {

Status Policy::InferState(const StateView& state, TrajectoryView* plan) noexcept {
  report_ = SafetyReport{};
  if (plan == nullptr)
    return Status::Error(StatusCode::kInvalidArgument, "infer_state: plan is null");
  *plan = TrajectoryView{};
  const Model::Impl& m = *model_->impl();
  const StateInputInfo& in = m.state;
  const HeadInfo& head = m.head;

  // ---- arguments
  if (m.input_kind != InputKind::kState)
    return Status::Error(StatusCode::kInputKindMismatch,
                         "infer_state: model '%s' takes a %dx%dx%d image, not a state vector "
                         "(use Infer)",
                         m.name, m.image.width, m.image.height, m.image.channels);
  if (state.values == nullptr || state.size != in.size)
    return Status::Error(StatusCode::kInvalidArgument,
                         "infer_state: the state has %d values, the model takes %d",
                         state.values ? state.size : 0, in.size);
  for (int i = 0; i < in.size; ++i) {
    if (!std::isfinite(state.values[i]))
      return Status::Error(StatusCode::kNonFiniteInput, "infer_state: state value %d is %s", i,
                           std::isnan(state.values[i]) ? "NaN" : "Inf");
  }

  // ---- normalise (in double, as the trainer's normaliser), clip, into the arena
  State& st = *state_;
  float* input = st.Region(m.plan.input);
  const double* inv_std = m.state_inv_std.data();
  for (int i = 0; i < in.size; ++i) {
    const double x = (state.values[i] - in.mean[i]) * inv_std[i];
    input[i] = float(x < -in.clip ? -in.clip : x > in.clip ? in.clip : x);
  }

  // ---- layers (the loader allows only dense, relu and tanh here)
  const bool ref = options_.reference_kernels;
  float* ping = st.Region(m.plan.ping);
  float* pong = st.Region(m.plan.pong);
  float* cur = input;
  for (const Step& step : m.steps) {
    if (step.skip) continue;
    cur = st.VectorStep(step, m.layers[size_t(step.layer)], ref, cur, ping, pong);
  }
  float* o = st.Region(m.plan.head_output);
  std::memcpy(o, cur, size_t(head.outputs) * sizeof(float));
  if (!State::AllFinite(o, size_t(head.outputs)))
    return Status::Error(StatusCode::kNonFiniteOutput,
                         "infer_state: the network output is not finite");

  // ---- head from the joint state inside the observation
  const double* q = state.values + in.joint_position_offset;
  const double* dq = state.values + in.joint_velocity_offset;
  plan->points = head.points;
  plan->dof = head.dof;
  plan->period = head.control_period;
  float* y = st.Region(m.plan.position);
  plan->position = y;
  if (head.kind == HeadKind::kNdp)
    st.NdpRollout(m, o, q, dq, plan);
  else
    State::VanillaPlan(m, o, q, y);  // positions only (velocity, acceleration null)

  // ---- safety: one chunk of a continuing motion
  if (options_.check_safety &&
      !CheckTrajectory(m.robot, *plan, q, dq, options_.plan_safety, &report_)) {
    char first[160] = "";
    if (report_.reported > 0) {
      const Violation& v = report_.violations[0];
      FormatViolation(v, model_->joint_name(v.joint), first, sizeof first);
    }
    return Status::Error(StatusCode::kUnsafeTrajectory,
                         "unsafe plan: %d limit violation(s); first: %s", report_.violation_count,
                         first);
  }
  return Status::Ok();
}

}  // namespace hndp
