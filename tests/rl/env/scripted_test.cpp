// The scripted controllers solve each task for some contexts: the scenes are
// solvable (docs/RL.md, "Scripted controllers", has the measured rates).
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hndp/rl/jaco_env.h"
#include "hndp/rl/regions.h"
#include "hndp/rl/scripted.h"
#include "hndp/trainer/rng.h"

namespace hndp::rl {
namespace {

struct Outcome {
  double episode_return = 0;
  bool success = false;
  std::vector<double> last;  // observation
};

Outcome RunEpisode(JacoEnv& env, const std::vector<double>& context) {
  Outcome o;
  o.last.resize(size_t(env.spec().observation_size));
  env.Reset(context, o.last);
  auto controller = MakeScriptedController(env);
  controller->Reset(env);
  std::vector<double> action(7);
  for (int t = 0; t < env.spec().episode_steps; ++t) {
    controller->Act(env, action);
    for (double a : action) EXPECT_LE(std::abs(a), 1.0);
    const StepResult r = env.Step(action, o.last);
    o.episode_return += r.reward;
    o.success = r.success;
  }
  return o;
}

int Successes(const std::string& task, int episodes, uint64_t seed) {
  auto env = MakeJacoEnv(task, seed);
  trainer::Rng rng(seed);
  std::vector<double> context(size_t(env->spec().context_size));
  int ok = 0;
  for (int e = 0; e < episodes; ++e) {
    SampleContext(env->spec(), rng, context);
    ok += RunEpisode(*env, context).success;
  }
  return ok;
}

TEST(RlScripted, PickGraspsAndLiftsTheCube) {
  auto env = MakeJacoEnv("pick", 1);
  const Outcome o = RunEpisode(*env, {0.6, 0.2});
  EXPECT_TRUE(o.success);
  EXPECT_GT(o.last[19], 0.6) << "cube height at the end";
  EXPECT_GT(o.episode_return, 5.0);
  EXPECT_GE(Successes("pick", 10, 2), 8);  // 46 of 50 measured (docs/RL.md)
}

TEST(RlScripted, ThrowTossesTheCubeIntoTheBox) {
  for (double y : {-0.3, 0.0, 0.25}) {
    auto env = MakeJacoEnv("throw", 1);
    const Outcome o = RunEpisode(*env, {y});
    EXPECT_TRUE(o.success) << "goal_y " << y << ": cube at " << o.last[17] << " " << o.last[18];
  }
  EXPECT_GE(Successes("throw", 10, 2), 7);  // 43 of 50 measured
}

TEST(RlScripted, CatchHoldsTheBallLaunchedAtTheMiddle) {
  auto env = MakeJacoEnv("catch", 1);
  const Outcome o = RunEpisode(*env, {0.1, 1.7});
  EXPECT_TRUE(o.success);
  EXPECT_GE(o.episode_return, 40.0);        // held from about step 7 to the end
  EXPECT_GE(Successes("catch", 12, 2), 2);  // 17 of 50 measured
}

}  // namespace
}  // namespace hndp::rl
