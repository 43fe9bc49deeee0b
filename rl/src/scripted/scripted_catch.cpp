// Scripted catch: from the ball's start and velocity, predict its flight;
// pick the first point on it (x from 0.55 m in) that the hand can reach in
// time; go there at full joint speed, fingers part open, and close the hand
// just before the ball arrives.
#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>

#include "hndp/rl/arm_ik.h"
#include "joint_mover.h"
#include "scripted_tasks.h"

namespace hndp::rl {
namespace {

constexpr double kGravity = 9.81;
constexpr double kClosed = 0.6;

class ScriptedCatch final : public ScriptedController {
 public:
  explicit ScriptedCatch(const CatchScript& script) : script_(script) {}

  void Reset(const JacoEnv& env) override {
    const int joint = mj_name2id(env.model(), mjOBJ_JOINT, "ball");
    const double* p = env.data()->qpos + env.model()->jnt_qposadr[joint];
    const double* v = env.data()->qvel + env.model()->jnt_dofadr[joint];
    std::array<double, kArmJoints> home;
    std::copy(env.home().begin(), env.home().begin() + kArmJoints, home.begin());
    ArmIk ik(env);
    const double period = env.spec().control_period;
    bool found = false;
    for (double x = script_.first_x; x >= script_.last_x - 1e-9; x -= 0.05) {
      const double t = (x - p[0]) / v[0];  // the ball flies toward -x
      if (t <= 0) continue;
      HandTarget target;
      target.position = {x, p[1] + v[1] * t, p[2] + v[2] * t - 0.5 * kGravity * t * t};
      // Position only: from the start pose (the palm facing the middle
      // context's ball) the hand gets there fastest with its orientation free.
      target.z_axis.reset();
      const IkResult r = ik.Solve(target, home);
      if (!r.converged) continue;
      double travel = 0;
      for (int j = 0; j < kArmJoints; ++j) {
        travel = std::max(travel, std::abs(r.q[size_t(j)] - home[size_t(j)]));
      }
      const double arrive = travel / env.spec().action_scale * period + script_.servo_lag;
      goal_ = r.q;
      arrival_ = t;
      found = true;
      if (arrive <= t) break;  // in time: the first such point
    }
    if (!found) goal_ = home;
    phase_ = 0;
  }

  void Act(const JacoEnv& env, std::span<double> action) override {
    std::fill(action.begin(), action.end(), 0.0);
    MoveArmToward(env, goal_, action);
    const double t = env.step_count() * env.spec().control_period;
    if (phase_ == 0 && t + script_.close_lead >= arrival_) phase_ = 1;
    action[kArmJoints] = FingerToward(env, phase_ == 0 ? script_.open : kClosed);
  }

 private:
  CatchScript script_;
  std::array<double, kArmJoints> goal_{};
  double arrival_ = 0;
  int phase_ = 0;
};

}  // namespace

std::unique_ptr<ScriptedController> MakeScriptedCatch(const CatchScript& script) {
  return std::make_unique<ScriptedCatch>(script);
}

}  // namespace hndp::rl
