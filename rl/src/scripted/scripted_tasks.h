// The per-task scripted controllers behind MakeScriptedController.
#ifndef HNDP_RL_SRC_SCRIPTED_SCRIPTED_TASKS_H_
#define HNDP_RL_SRC_SCRIPTED_SCRIPTED_TASKS_H_

#include <array>
#include <memory>

#include "hndp/rl/scripted.h"

namespace hndp::rl {

// The throw's parameters (docs/RL.md, "Scripted controllers").
struct ThrowScript {
  double squeeze = 0.42;  // finger command while holding [rad]
  double lift = 0.04;     // before turning to the box [m]
  double settle = 0.01;   // servo lag accepted before the swing [rad]
  std::array<double, kArmJoints> swing = {0, 0, -1, 0, 1, 0};  // actions
  int release_after = 10;                                      // swing steps before the hand opens
  int follow_through = 3;                                      // swing steps after
};

std::unique_ptr<ScriptedController> MakeScriptedThrow(const ThrowScript& script = {});
std::unique_ptr<ScriptedController> MakeScriptedPick();

// The catch's parameters (docs/RL.md, "Scripted controllers").
struct CatchScript {
  double first_x = 0.55;  // intercept points tried from here in [m]
  double last_x = 0.30;
  double servo_lag = 0.1;    // the hand arrives this long after its targets [s]
  double close_lead = 0.15;  // close this long before the ball arrives [s]
  double open = 0.15;        // finger command while waiting [rad]
};

std::unique_ptr<ScriptedController> MakeScriptedCatch(const CatchScript& script = {});

}  // namespace hndp::rl

#endif  // HNDP_RL_SRC_SCRIPTED_SCRIPTED_TASKS_H_
