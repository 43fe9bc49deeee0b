// The three tasks behind MakeJacoEnv and the numbers they are built from
// (docs/RL.md states each one; the tests check them from the docs, not from
// here).
#ifndef HNDP_RL_SRC_ENV_TASKS_H_
#define HNDP_RL_SRC_ENV_TASKS_H_

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hndp/rl/jaco_env.h"

namespace hndp::rl {

// The spec every task shares (control, the first observation fields), with
// the task's own fields after them and its context range.
EnvSpec TaskSpec(const std::string& task, const std::vector<ObservationField>& task_fields,
                 const std::vector<std::string>& context_names, const std::vector<double>& low,
                 const std::vector<double>& high);

// Per-episode start noise on each arm joint, uniform +- this [rad].
inline constexpr double kHomeNoise = 0.01;

namespace throw_task {
inline constexpr double kBoxX = 0.85;          // the slide runs along y at this x [m]
inline constexpr double kSlideHalf = 0.4;      // goal y in [-0.4, 0.4] [m]
inline constexpr double kBoxInnerHalf = 0.15;  // inside 0.30 x 0.30 m
inline constexpr double kBoxRim = 0.10;        // wall height [m]
inline constexpr double kNearGoal = 0.18;      // planar distance for the full reward [m]
inline constexpr double kRewardScale = 40;
inline constexpr double kRestSpeed = 0.1;  // "at rest" [m/s]
inline constexpr std::array<double, 3> kCubeStart = {0.45, 0.0, 0.025};
}  // namespace throw_task

namespace pick_task {
inline constexpr std::array<double, 2> kCubeCentre = {0.6, 0.2};
inline constexpr double kCubeHalfRange = 0.1;
inline constexpr double kCubeHalf = 0.025;     // half the edge [m]
inline constexpr double kMinHeight = 0.08;     // rewarded / successful above this [m]
inline constexpr double kRewardReach = 0.1;    // cube-finger-centre distance for reward [m]
inline constexpr double kSuccessReach = 0.15;  // ... for success [m]
}  // namespace pick_task

namespace catch_task {
inline constexpr double kStartX = 3.0;
inline constexpr std::array<double, 2> kStartCentre = {0.1, 1.7};  // (y, z) [m]
inline constexpr double kStartHalfRange = 0.2;
inline constexpr std::array<double, 3> kLaunchVelocity = {-7.0, 0.0, 0.0};  // [m/s]
inline constexpr double kReach = 0.15;      // ball-finger-centre distance [m]
inline constexpr double kMinHeight = 0.05;  // the ball is off the floor [m]
}  // namespace catch_task

std::unique_ptr<JacoEnv> MakeThrowEnv(uint64_t seed);
std::unique_ptr<JacoEnv> MakePickEnv(uint64_t seed);
std::unique_ptr<JacoEnv> MakeCatchEnv(uint64_t seed);

}  // namespace hndp::rl

#endif  // HNDP_RL_SRC_ENV_TASKS_H_
