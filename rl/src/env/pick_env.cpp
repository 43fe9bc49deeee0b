// pick: grasp the cube and lift it as high as possible (docs/RL.md).
#include <cmath>

#include "tasks.h"

namespace hndp::rl {
namespace {

using namespace pick_task;

// The grip centre 0.15 m above the middle of the cube's range, pointing
// down, thumb along +x, fingers open (docs/RL.md, "Start poses").
constexpr std::array<double, kCommands> kHome = {-0.2306, 2.0688,  3.9478, 0.4349,
                                                 -1.4995, -2.9360, 0};

double Distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

class PickEnv final : public JacoEnv {
 public:
  explicit PickEnv(uint64_t seed)
      : JacoEnv(TaskSpec("pick", {{"cube_position", 0, 3}, {"cube_velocity", 0, 3}},
                         {"cube_x", "cube_y"},
                         {kCubeCentre[0] - kCubeHalfRange, kCubeCentre[1] - kCubeHalfRange},
                         {kCubeCentre[0] + kCubeHalfRange, kCubeCentre[1] + kCubeHalfRange}),
                "pick.xml", kHome, kHomeNoise, seed),
        cube_(JointId("cube")),
        cube_body_(BodyId("cube")) {}

 private:
  void PlaceObjects(std::span<const double> context) override {
    SetFreeBody(cube_, {context[0], context[1], kCubeHalf}, {0, 0, 0});
  }

  StepResult Evaluate() const override {
    StepResult r;
    const auto c = BodyPosition(cube_body_);
    const double d = Distance(c, FingerCentre());
    const double height = c[2];
    r.reward = height >= kMinHeight && d <= kRewardReach ? height : 0.0;
    r.success = height > kMinHeight && d <= kSuccessReach;
    return r;
  }

  void ObserveTask(std::span<double> out) const override {
    ObserveFreeBody(cube_, cube_body_, out);
  }

  int cube_, cube_body_;
};

}  // namespace

std::unique_ptr<JacoEnv> MakePickEnv(uint64_t seed) { return std::make_unique<PickEnv>(seed); }

}  // namespace hndp::rl
