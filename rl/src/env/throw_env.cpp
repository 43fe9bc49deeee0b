// throw: grab the cube and throw it into the goal box (docs/RL.md).
#include <mujoco/mujoco.h>

#include <cmath>

#include "tasks.h"

namespace hndp::rl {
namespace {

using namespace throw_task;

// The hand around the cube, ready to close: the grip centre 0.025 m above the
// cube's centre, pointing down, thumb along +x, fingers open at 0.1 rad
// (docs/RL.md, "Start poses").
constexpr std::array<double, kCommands> kHome = {0.1419,  2.2137,  4.9102, 0.1313,
                                                 -0.5153, -2.8683, 0.1};

class ThrowEnv final : public JacoEnv {
 public:
  explicit ThrowEnv(uint64_t seed)
      : JacoEnv(
            TaskSpec("throw",
                     {{"cube_position", 0, 3}, {"cube_velocity", 0, 3}, {"goal_position", 0, 2}},
                     {"goal_y"}, {-kSlideHalf}, {kSlideHalf}),
            "throw.xml", kHome, kHomeNoise, seed),
        cube_(JointId("cube")),
        cube_body_(BodyId("cube")),
        box_mocap_(model()->body_mocapid[BodyId("goal_box")]) {
    if (box_mocap_ < 0) throw EnvError("rl: throw.xml: body 'goal_box' is not a mocap body");
  }

 private:
  void PlaceObjects(std::span<const double> context) override {
    double* box = data()->mocap_pos + 3 * box_mocap_;
    box[0] = kBoxX;
    box[1] = context[0];
    box[2] = 0;
    SetFreeBody(cube_, kCubeStart, {0, 0, 0});
  }

  void OnEpisodeStart() override { start_distance_ = PlanarDistance(); }

  double PlanarDistance() const {
    const auto c = BodyPosition(cube_body_);
    const double* box = data()->mocap_pos + 3 * box_mocap_;
    return std::hypot(c[0] - box[0], c[1] - box[1]);
  }

  StepResult Evaluate() const override {
    StepResult r;
    const double d = PlanarDistance();
    r.reward =
        d < kNearGoal ? kRewardScale : kRewardScale * (1 - std::min(1.0, d / start_distance_));
    const auto c = BodyPosition(cube_body_);
    const auto v = FreeBodyVelocity(cube_);
    const double* box = data()->mocap_pos + 3 * box_mocap_;
    const bool inside = std::abs(c[0] - box[0]) < kBoxInnerHalf &&
                        std::abs(c[1] - box[1]) < kBoxInnerHalf && c[2] < kBoxRim;
    r.success = inside && std::hypot(v[0], v[1], v[2]) < kRestSpeed;
    return r;
  }

  void ObserveTask(std::span<double> out) const override {
    ObserveFreeBody(cube_, cube_body_, out);
    const double* box = data()->mocap_pos + 3 * box_mocap_;
    out[6] = box[0];
    out[7] = box[1];
  }

  int cube_, cube_body_, box_mocap_;
  double start_distance_ = 1;
};

}  // namespace

std::unique_ptr<JacoEnv> MakeThrowEnv(uint64_t seed) { return std::make_unique<ThrowEnv>(seed); }

}  // namespace hndp::rl
