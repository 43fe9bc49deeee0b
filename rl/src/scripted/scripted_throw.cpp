// Scripted throw: close on the cube, lift it a little, turn the base to face
// the box, then one fixed swing of the shoulder, elbow and wrist at constant
// joint rates, opening the hand after a fixed number of steps. Turning joint 1
// turns the whole throw about the base (gravity and the floor do not care), so
// one swing, found by a search over constant swings in this scene
// (docs/RL.md), serves every box position.
#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>

#include "hndp/rl/arm_ik.h"
#include "joint_mover.h"
#include "scripted_tasks.h"

namespace hndp::rl {
namespace {

class ScriptedThrow final : public ScriptedController {
 public:
  explicit ScriptedThrow(const ThrowScript& script) : script_(script) {}

  void Reset(const JacoEnv& env) override {
    std::copy(env.home().begin(), env.home().begin() + kArmJoints, hold_.begin());
    // The lift: straight up, the hand's orientation kept.
    ArmIk ik(env);
    std::array<double, 3> grip;
    std::array<double, 9> r;
    ik.Forward(hold_, &grip, &r);
    HandTarget up;
    up.position = {grip[0], grip[1], grip[2] + script_.lift};
    up.z_axis = std::array<double, 3>{r[2], r[5], r[8]};
    up.x_axis = std::array<double, 3>{r[0], r[3], r[6]};
    lifted_ = ik.Solve(up, hold_).q;
    const int box = mj_name2id(env.model(), mjOBJ_BODY, "goal_box");
    const double* p = env.data()->mocap_pos + 3 * env.model()->body_mocapid[box];
    facing_ = lifted_;
    facing_[0] -= std::atan2(p[1], p[0]);  // theta1 = -q1
    phase_ = 0;
    count_ = 0;
  }

  void Act(const JacoEnv& env, std::span<double> action) override {
    std::fill(action.begin(), action.end(), 0.0);
    switch (phase_) {
      case 0:  // close on the cube
        MoveArmToward(env, hold_, action);
        action[kArmJoints] = FingerToward(env, script_.squeeze);
        if (action[kArmJoints] == 0 && ++count_ > 2) phase_ = 1;
        break;
      case 1:  // lift
        action[kArmJoints] = FingerToward(env, script_.squeeze);
        if (MoveArmToward(env, lifted_, action) == 0) phase_ = 2;
        break;
      case 2:  // face the box
        action[kArmJoints] = FingerToward(env, script_.squeeze);
        if (MoveArmToward(env, facing_, action) == 0 && ArmLag(env) < script_.settle) {
          phase_ = 3;
          count_ = 0;
        }
        break;
      default:  // swing; open after release_after steps
        if (count_ < script_.release_after + script_.follow_through) {
          for (int j = 0; j < kArmJoints; ++j) action[size_t(j)] = script_.swing[size_t(j)];
        }
        action[kArmJoints] =
            count_ >= script_.release_after ? -1.0 : FingerToward(env, script_.squeeze);
        ++count_;
    }
  }

 private:
  ThrowScript script_;
  std::array<double, kArmJoints> hold_{}, lifted_{}, facing_{};
  int phase_ = 0, count_ = 0;
};

}  // namespace

std::unique_ptr<ScriptedController> MakeScriptedThrow(const ThrowScript& script) {
  return std::make_unique<ScriptedThrow>(script);
}

}  // namespace hndp::rl
