#include "hndp/rl/jaco_env.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hndp/rl/assets.h"
#include "scene_model.h"

namespace hndp::rl {
namespace {

constexpr const char* kArmJointNames[kArmJoints] = {"jaco_joint_1", "jaco_joint_2", "jaco_joint_3",
                                                    "jaco_joint_4", "jaco_joint_5", "jaco_joint_6"};
constexpr const char* kFingerJointNames[kFingers] = {"jaco_finger_1", "jaco_finger_2",
                                                     "jaco_finger_3"};
constexpr const char* kActuatorNames[kArmJoints + kFingers] = {
    "j1", "j2", "j3", "j4", "j5", "j6", "finger_1", "finger_2", "finger_3"};

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

JacoEnv::JacoEnv(EnvSpec spec, const std::string& scene_file,
                 const std::array<double, kCommands>& home, double home_noise, uint64_t seed)
    : spec_(std::move(spec)), rng_(seed), home_(home), home_noise_(home_noise) {
  scene_file_ = SceneFile(scene_file);
  char error[1024] = "";
  model_ = CopySceneModel(scene_file_, error, sizeof error);
  if (!model_) throw EnvError("rl: cannot load " + scene_file_ + ": " + error);
  data_ = mj_makeData(model_);
  if (!data_) {
    mj_deleteModel(model_);
    throw EnvError("rl: cannot allocate the simulation of " + scene_file_);
  }
  try {
    for (int j = 0; j < kArmJoints + kFingers; ++j) {
      const int joint = JointId(j < kArmJoints ? kArmJointNames[j] : kFingerJointNames[j - 6]);
      qpos_adr_[size_t(j)] = model_->jnt_qposadr[joint];
      dof_adr_[size_t(j)] = model_->jnt_dofadr[joint];
      robot_dofs_.push_back(model_->jnt_dofadr[joint]);
      const int actuator = mj_name2id(model_, mjOBJ_ACTUATOR, kActuatorNames[j]);
      if (actuator < 0) {
        throw EnvError("rl: " + scene_file_ + " has no actuator '" + kActuatorNames[j] + "'");
      }
      actuator_[size_t(j)] = actuator;
      if (j <= kArmJoints) {  // the 6 arm servos and the first finger's range
        target_low_[size_t(j)] = model_->actuator_ctrlrange[2 * actuator];
        target_high_[size_t(j)] = model_->actuator_ctrlrange[2 * actuator + 1];
      }
    }
    grip_site_ = mj_name2id(model_, mjOBJ_SITE, "grip_centre");
    if (grip_site_ < 0) throw EnvError("rl: " + scene_file_ + " has no site 'grip_centre'");
    const double substeps = spec_.control_period / model_->opt.timestep;
    if (std::abs(substeps - std::round(substeps)) > 1e-9 || substeps < 1) {
      throw EnvError("rl: " + scene_file_ + ": timestep " + Number(model_->opt.timestep) +
                     " s does not divide the control period " + Number(spec_.control_period));
    }
  } catch (...) {
    mj_deleteData(data_);
    mj_deleteModel(model_);
    throw;
  }
  targets_.assign(size_t(kCommands), 0.0);
}

JacoEnv::~JacoEnv() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

int JacoEnv::BodyId(const char* name) const {
  const int id = mj_name2id(model_, mjOBJ_BODY, name);
  if (id < 0) throw EnvError("rl: " + scene_file_ + " has no body '" + name + "'");
  return id;
}

int JacoEnv::JointId(const char* name) const {
  const int id = mj_name2id(model_, mjOBJ_JOINT, name);
  if (id < 0) throw EnvError("rl: " + scene_file_ + " has no joint '" + name + "'");
  return id;
}

std::array<double, 3> JacoEnv::BodyPosition(int body) const {
  const double* p = data_->xpos + 3 * body;
  return {p[0], p[1], p[2]};
}

std::array<double, 3> JacoEnv::FreeBodyVelocity(int joint) const {
  // A free joint's first three velocities are the body's linear velocity in
  // the world frame.
  const double* v = data_->qvel + model_->jnt_dofadr[joint];
  return {v[0], v[1], v[2]};
}

void JacoEnv::ObserveFreeBody(int joint, int body, std::span<double> out) const {
  const auto p = BodyPosition(body);
  const auto v = FreeBodyVelocity(joint);
  std::copy(p.begin(), p.end(), out.begin());
  std::copy(v.begin(), v.end(), out.begin() + 3);
}

void JacoEnv::SetFreeBody(int joint, const std::array<double, 3>& position,
                          const std::array<double, 3>& velocity) {
  double* q = data_->qpos + model_->jnt_qposadr[joint];
  double* v = data_->qvel + model_->jnt_dofadr[joint];
  for (int i = 0; i < 3; ++i) {
    q[i] = position[size_t(i)];
    v[i] = velocity[size_t(i)];
    v[i + 3] = 0;
  }
  q[3] = 1;
  q[4] = q[5] = q[6] = 0;
}

void JacoEnv::Reset(std::span<const double> context, std::span<double> observation) {
  if (int(context.size()) != spec_.context_size) {
    throw EnvError(spec_.task + ": context has " + std::to_string(context.size()) +
                   " values, the task takes " + std::to_string(spec_.context_size));
  }
  for (int i = 0; i < spec_.context_size; ++i) {
    const double v = context[size_t(i)];
    const double lo = spec_.context_low[size_t(i)], hi = spec_.context_high[size_t(i)];
    if (!std::isfinite(v) || v < lo - 1e-9 || v > hi + 1e-9) {
      throw EnvError(spec_.task + ": context " + spec_.context_names[size_t(i)] + " = " +
                     Number(v) + " is outside [" + Number(lo) + ", " + Number(hi) + "]");
    }
  }
  if (int(observation.size()) != spec_.observation_size) {
    throw EnvError(spec_.task + ": observation buffer has " + std::to_string(observation.size()) +
                   " values, the task writes " + std::to_string(spec_.observation_size));
  }
  context_.assign(context.begin(), context.end());
  mj_resetData(model_, data_);
  for (int j = 0; j < kArmJoints; ++j) {
    const double noise = home_noise_ > 0 ? rng_.Uniform(-home_noise_, home_noise_) : 0.0;
    const double q =
        std::clamp(home_[size_t(j)] + noise, target_low_[size_t(j)], target_high_[size_t(j)]);
    data_->qpos[qpos_adr_[size_t(j)]] = q;
    targets_[size_t(j)] = q;
  }
  for (int f = 0; f < kFingers; ++f) data_->qpos[qpos_adr_[size_t(kArmJoints + f)]] = home_[6];
  targets_[size_t(kArmJoints)] = home_[6];
  for (int j = 0; j < kArmJoints + kFingers; ++j) {
    data_->ctrl[actuator_[size_t(j)]] = targets_[size_t(std::min(j, kArmJoints))];
  }
  PlaceObjects(context);
  mj_forward(model_, data_);
  OnEpisodeStart();
  steps_ = 0;
  started_ = true;
  Observe(observation);
}

StepResult JacoEnv::Step(std::span<const double> action, std::span<double> observation) {
  if (!started_) throw std::logic_error(spec_.task + ": Step before Reset");
  if (steps_ >= spec_.episode_steps) {
    throw std::logic_error(spec_.task + ": Step after the episode's " +
                           std::to_string(spec_.episode_steps) + " steps (Reset first)");
  }
  if (int(action.size()) != spec_.action_size) {
    throw EnvError(spec_.task + ": action has " + std::to_string(action.size()) +
                   " values, the task takes " + std::to_string(spec_.action_size));
  }
  if (int(observation.size()) != spec_.observation_size) {
    throw EnvError(spec_.task + ": observation buffer has " + std::to_string(observation.size()) +
                   " values, the task writes " + std::to_string(spec_.observation_size));
  }
  for (int j = 0; j < kCommands; ++j) {
    const double a = action[size_t(j)];
    if (!std::isfinite(a)) {
      throw EnvError(spec_.task + ": action[" + std::to_string(j) + "] is not finite");
    }
    targets_[size_t(j)] =
        std::clamp(targets_[size_t(j)] + spec_.action_scale * std::clamp(a, -1.0, 1.0),
                   target_low_[size_t(j)], target_high_[size_t(j)]);
  }
  for (int j = 0; j < kArmJoints + kFingers; ++j) {
    data_->ctrl[actuator_[size_t(j)]] = targets_[size_t(std::min(j, kArmJoints))];
  }
  RunPhysics();
  if (data_->warning[mjWARN_BADQACC].number > 0) {
    // MuJoCo has reset the simulation: a bug in a scene, not a state to learn from.
    throw std::runtime_error(spec_.task + ": the simulation diverged at step " +
                             std::to_string(steps_ + 1) + " (MuJoCo reset it)");
  }
  UpdateKinematics();
  ++steps_;
  StepResult result = Evaluate();
  result.done = steps_ >= spec_.episode_steps;
  Observe(observation);
  return result;
}

void JacoEnv::RunPhysics() {
  const int substeps = int(std::lround(spec_.control_period / model_->opt.timestep));
  for (int s = 0; s < substeps; ++s) {
    // Gravity compensation: step1 computes the bias forces (gravity,
    // Coriolis) of this state, the robot's joints get them applied, step2
    // integrates.
    mj_step1(model_, data_);
    for (int dof : robot_dofs_) data_->qfrc_applied[dof] = data_->qfrc_bias[dof];
    mj_step2(model_, data_);
  }
}

void JacoEnv::UpdateKinematics() {
  // mj_step2 leaves positions of the state before its integration; rewards
  // and observations are of the state after it.
  mj_kinematics(model_, data_);
}

StepResult JacoEnv::Score() {
  if (!started_) throw std::logic_error(spec_.task + ": Score before Reset");
  mj_forward(model_, data_);
  StepResult result = Evaluate();
  result.done = steps_ >= spec_.episode_steps;
  return result;
}

std::array<double, kCommands> JacoEnv::Commanded(
    const double* values, const std::array<int, kArmJoints + kFingers>& address) const {
  std::array<double, kCommands> out{};
  for (int j = 0; j < kArmJoints; ++j) out[size_t(j)] = values[address[size_t(j)]];
  double fingers = 0;
  for (int f = 0; f < kFingers; ++f) fingers += values[address[size_t(kArmJoints + f)]];
  out[kArmJoints] = fingers / kFingers;
  return out;
}

std::array<double, kCommands> JacoEnv::JointPositions() const {
  return Commanded(data_->qpos, qpos_adr_);
}

std::array<double, kCommands> JacoEnv::JointVelocities() const {
  return Commanded(data_->qvel, dof_adr_);
}

std::array<double, 3> JacoEnv::FingerCentre() const {
  const double* p = data_->site_xpos + 3 * grip_site_;
  return {p[0], p[1], p[2]};
}

void JacoEnv::Observe(std::span<double> observation) const {
  if (int(observation.size()) != spec_.observation_size) {
    throw EnvError(spec_.task + ": observation buffer has " + std::to_string(observation.size()) +
                   " values, the task writes " + std::to_string(spec_.observation_size));
  }
  const auto q = JointPositions();
  const auto v = JointVelocities();
  const auto c = FingerCentre();
  std::copy(q.begin(), q.end(), observation.begin() + kJointPositionOffset);
  std::copy(v.begin(), v.end(), observation.begin() + kJointVelocityOffset);
  std::copy(c.begin(), c.end(), observation.begin() + kFingerCentreOffset);
  ObserveTask(observation.subspan(kTaskObservationOffset));
}

}  // namespace hndp::rl
