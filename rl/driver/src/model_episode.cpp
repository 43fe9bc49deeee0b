#include "hndp/rl/model_episode.h"

#include <cstdio>

namespace hndp::rl {

namespace {

std::string Mismatch(const char* field, int model, int env, const std::string& task) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "model %s is %d, the %s task's is %d", field, model, task.c_str(),
                env);
  return buf;
}

}  // namespace

ModelController::ModelController(std::shared_ptr<const Model> model, const EnvSpec& spec)
    : spec_(spec) {
  if (model->input_kind() != InputKind::kState)
    throw ModelEnvError("model is an image model; RL policies are state-input models");
  const StateInputInfo& in = model->state_input();
  if (in.size != spec.observation_size)
    throw ModelEnvError(Mismatch("observation size", in.size, spec.observation_size, spec.task));
  if (model->dof() != spec.action_size)
    throw ModelEnvError(Mismatch("dof", model->dof(), spec.action_size, spec.task));
  if (in.joint_position_offset != spec.joint_position_offset)
    throw ModelEnvError(Mismatch("joint_position_offset", in.joint_position_offset,
                                 spec.joint_position_offset, spec.task));
  if (in.joint_velocity_offset != spec.joint_velocity_offset)
    throw ModelEnvError(Mismatch("joint_velocity_offset", in.joint_velocity_offset,
                                 spec.joint_velocity_offset, spec.task));
  points_ = model->head().points;
  const Status s = Policy::Create(std::move(model), &policy_);
  if (!s.ok()) throw ModelEnvError(std::string("policy: ") + s.message());
  actions_.resize(size_t(points_) * spec.action_size);
}

ModelController::~ModelController() = default;

void ModelController::Act(std::span<const double> observation, std::span<double> action) {
  const int dof = spec_.action_size;
  if (step_ % points_ == 0) {
    TrajectoryView plan;
    const Status s =
        policy_->InferState(StateView{observation.data(), int(observation.size())}, &plan);
    if (s.code() == StatusCode::kUnsafeTrajectory) {
      ++unsafe_plans_;
    } else if (!s.ok()) {
      throw ModelEnvError(std::string("InferState: ") + s.message());
    }
    ++plans_;
    // The trainer's decision (policy_net.cpp): float increments of the plan.
    const float inv_scale = float(1 / spec_.action_scale);
    for (int k = 0; k < points_; ++k) {
      for (int d = 0; d < dof; ++d) {
        const float prev =
            k == 0 ? float(observation[size_t(spec_.joint_position_offset + d)]) : plan.q(k - 1, d);
        actions_[size_t(k) * dof + d] = (plan.q(k, d) - prev) * inv_scale;
      }
    }
  }
  const float* a = actions_.data() + size_t(step_ % points_) * dof;
  for (int d = 0; d < dof; ++d) action[size_t(d)] = a[d];
  ++step_;
}

EpisodeStats RunModelEpisode(ModelController& controller, Env& env,
                             std::span<const double> context) {
  const EnvSpec& spec = env.spec();
  std::vector<double> obs(size_t(spec.observation_size)), action(size_t(spec.action_size));
  EpisodeStats ep;
  ep.context.assign(context.begin(), context.end());
  env.Reset(context, obs);
  controller.Restart();
  for (bool done = false; !done && ep.length < spec.episode_steps;) {
    controller.Act(obs, action);
    const StepResult r = env.Step(action, obs);
    ep.return_sum += r.reward;
    ep.success = r.success;
    done = r.done;
    ++ep.length;
  }
  return ep;
}

}  // namespace hndp::rl
