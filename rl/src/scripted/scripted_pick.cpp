// Scripted pick: over the cube, straight down, close, straight up. The hand
// points down, tilted outward only as far as the cube's distance needs (the
// far corner of the range is out of reach pointing straight down), thumb
// toward +x as at the start.
#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>

#include "hndp/rl/arm_ik.h"
#include "joint_mover.h"
#include "scripted_tasks.h"

namespace hndp::rl {
namespace {

constexpr double kAboveHeight = 0.12;  // grip centre height before descending [m]
constexpr double kGraspHeight = 0.05;  // ... when closing: the fingertips just above the floor
constexpr double kLiftHeight = 0.95;   // ... where the lift heads
constexpr double kClosed = 0.6;        // finger command: squeezing [rad]
constexpr double kStep = 0.04;         // hand travel per control period at most [m]
constexpr double kNear = 0.005;        // [m]
constexpr double kMaxTilt = 1.0;       // [rad]
constexpr double kTiltStep = 0.05;

class ScriptedPick final : public ScriptedController {
 public:
  void Reset(const JacoEnv& env) override {
    ik_ = std::make_unique<ArmIk>(env);
    const int cube = mj_name2id(env.model(), mjOBJ_BODY, "cube");
    const double* c = env.data()->xpos + 3 * cube;
    cube_ = {c[0], c[1]};
    const double heading = std::atan2(c[1], c[0]);
    const double ux = std::cos(heading), uy = std::sin(heading);
    std::array<double, kArmJoints> home;
    std::copy(env.home().begin(), env.home().begin() + kArmJoints, home.begin());
    for (double tilt = 0; tilt <= kMaxTilt; tilt += kTiltStep) {
      target_.z_axis =
          std::array<double, 3>{std::sin(tilt) * ux, std::sin(tilt) * uy, -std::cos(tilt)};
      target_.x_axis = std::array<double, 3>{1, 0, 0};
      target_.position = {c[0], c[1], kGraspHeight};
      if (ik_->Solve(target_, home).converged) break;
    }
    target_.position = {c[0], c[1], kAboveHeight};
    phase_ = 0;
    wait_ = 0;
  }

  void Act(const JacoEnv& env, std::span<double> action) override {
    switch (phase_) {
      case 0:  // over the cube, fingers open
      case 1:  // down to it
        action[kArmJoints] = FingerToward(env, 0);
        if (MoveHandToward(env, *ik_, target_, kStep, action) < kNear && ArmLag(env) < 0.02) {
          ++phase_;
          target_.position = {cube_[0], cube_[1], kGraspHeight};
        }
        break;
      case 2:  // close, then let the grip settle
        MoveHandToward(env, *ik_, target_, kStep, action);
        action[kArmJoints] = FingerToward(env, kClosed);
        if (action[kArmJoints] == 0 && ++wait_ > 2) {
          phase_ = 3;
          // Straight up, the hand free to turn: the wrist then helps lift.
          target_.position = {cube_[0], cube_[1], kLiftHeight};
          target_.z_axis.reset();
          target_.x_axis.reset();
        }
        break;
      default:  // lift straight up
        MoveHandToward(env, *ik_, target_, kStep, action);
        action[kArmJoints] = FingerToward(env, kClosed);
    }
  }

 private:
  std::unique_ptr<ArmIk> ik_;
  HandTarget target_;
  std::array<double, 2> cube_{};
  int phase_ = 0, wait_ = 0;
};

}  // namespace

std::unique_ptr<ScriptedController> MakeScriptedPick() { return std::make_unique<ScriptedPick>(); }

}  // namespace hndp::rl
