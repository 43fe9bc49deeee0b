// The MuJoCo side of the three Jaco tasks (docs/RL.md): the scene, the
// joint-target servo loop with gravity compensation, the observation. MakeEnv
// hands out the same objects as plain Env; tests, scripted controllers and the
// frame renderer reach the simulation through this class.
#ifndef HNDP_RL_JACO_ENV_H_
#define HNDP_RL_JACO_ENV_H_

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hndp/rl/env.h"
#include "hndp/trainer/rng.h"

// MuJoCo's C types (mujoco/mjmodel.h, mujoco/mjdata.h).
typedef struct mjModel_ mjModel;
typedef struct mjData_ mjData;

namespace hndp::rl {

inline constexpr int kArmJoints = 6;
inline constexpr int kFingers = 3;
inline constexpr int kCommands = kArmJoints + 1;  // 6 arm joints + 1 shared finger command

// The observation's first fields, the same in every task (docs/RL.md).
inline constexpr int kJointPositionOffset = 0;
inline constexpr int kJointVelocityOffset = kCommands;
inline constexpr int kFingerCentreOffset = 2 * kCommands;
inline constexpr int kTaskObservationOffset = kFingerCentreOffset + 3;

class JacoEnv : public Env {
 public:
  ~JacoEnv() override;
  JacoEnv(const JacoEnv&) = delete;
  JacoEnv& operator=(const JacoEnv&) = delete;

  const EnvSpec& spec() const final { return spec_; }
  void Reset(std::span<const double> context, std::span<double> observation) final;
  StepResult Step(std::span<const double> action, std::span<double> observation) final;

  // The simulation. Editing data() (qpos, qvel, mocap_pos) and then calling
  // Score() or Observe() is how tests build hand-made states.
  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }

  // Scores the current state as Step does (reward, success; done as after the
  // last Step), after recomputing the kinematics of an edited data().
  StepResult Score();
  // Writes the observation of the current state (kinematics as last computed).
  void Observe(std::span<double> observation) const;

  // What the servos track now: action_size targets (6 arm joints [rad], the
  // finger command [rad], Kinova's angle convention, docs/RL.md).
  std::span<const double> joint_targets() const { return targets_; }
  // The commanded joints' positions and velocities (the finger value is the
  // mean of the three finger hinges).
  std::array<double, kCommands> JointPositions() const;
  std::array<double, kCommands> JointVelocities() const;
  // The grip centre between the fingers (DH frame 6, site "grip_centre") in
  // the world frame [m].
  std::array<double, 3> FingerCentre() const;
  // The arm's start pose (before the per-episode noise), Kinova angles [rad].
  const std::array<double, kCommands>& home() const { return home_; }
  int step_count() const { return steps_; }
  // Restarts the within-episode random stream (the start-pose noise) from
  // `seed`: a learner that reseeds before every Reset makes episodes a
  // function of what it saved (rl/driver, docs/RL.md "Run folder").
  void Reseed(uint64_t seed) { rng_ = trainer::Rng(seed); }
  std::span<const double> context() const { return context_; }

  // Target joint limits (the actuators' ctrlrange) [rad].
  double target_low(int command) const { return target_low_[size_t(command)]; }
  double target_high(int command) const { return target_high_[size_t(command)]; }

 protected:
  // `scene_file` is found with SceneFile(); `home` is the arm's start pose.
  JacoEnv(EnvSpec spec, const std::string& scene_file, const std::array<double, kCommands>& home,
          double home_noise, uint64_t seed);

  // Puts the task's objects where `context` says (the arm is already placed,
  // kinematics not yet computed). The simulation is fresh from mj_resetData.
  virtual void PlaceObjects(std::span<const double> context) = 0;
  // Called after PlaceObjects and the first kinematics, e.g. to remember a
  // start distance.
  virtual void OnEpisodeStart() {}
  // Reward and success of the current state (kinematics up to date).
  virtual StepResult Evaluate() const = 0;
  // Writes the task's fields (observation from kTaskObservationOffset on).
  virtual void ObserveTask(std::span<double> out) const = 0;

  // Ids in the model; a missing name is an EnvError naming the scene file.
  int BodyId(const char* name) const;
  int JointId(const char* name) const;
  // A free body's position and linear velocity in the world frame.
  std::array<double, 3> BodyPosition(int body) const;
  std::array<double, 3> FreeBodyVelocity(int joint) const;
  // Writes a free body's position and linear velocity (6 values).
  void ObserveFreeBody(int joint, int body, std::span<double> out) const;
  // Sets a free joint's pose (identity orientation) and linear velocity.
  void SetFreeBody(int joint, const std::array<double, 3>& position,
                   const std::array<double, 3>& velocity);

 private:
  void RunPhysics();
  void UpdateKinematics();
  // The commanded joints' values from qpos or qvel at `address` (the fingers'
  // mean last).
  std::array<double, kCommands> Commanded(
      const double* values, const std::array<int, kArmJoints + kFingers>& address) const;

  EnvSpec spec_;
  std::string scene_file_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  trainer::Rng rng_;
  std::array<double, kCommands> home_{};
  double home_noise_ = 0;
  std::vector<double> targets_;
  std::vector<double> context_;
  std::array<double, kCommands> target_low_{}, target_high_{};
  std::array<int, kArmJoints + kFingers> qpos_adr_{}, dof_adr_{}, actuator_{};
  std::vector<int> robot_dofs_;
  int grip_site_ = -1;
  int steps_ = 0;
  bool started_ = false;
};

// MakeEnv with the concrete type.
std::unique_ptr<JacoEnv> MakeJacoEnv(const std::string& task, uint64_t seed);

}  // namespace hndp::rl

#endif  // HNDP_RL_JACO_ENV_H_
