// catch: catch the launched ball and keep it in the hand (docs/RL.md).
#include <cmath>

#include "tasks.h"

namespace hndp::rl {
namespace {

using namespace catch_task;

// The grip centre on the middle context's flight path at x = 0.45 m, the palm
// facing the ball, thumb up, fingers open (docs/RL.md, "Start poses").
constexpr std::array<double, kCommands> kHome = {-0.2386, 1.5939,  0.9621, 0.9455,
                                                 -2.1241, -2.2682, 0};

class CatchEnv final : public JacoEnv {
 public:
  explicit CatchEnv(uint64_t seed)
      : JacoEnv(TaskSpec("catch", {{"ball_position", 0, 3}, {"ball_velocity", 0, 3}},
                         {"ball_y", "ball_z"},
                         {kStartCentre[0] - kStartHalfRange, kStartCentre[1] - kStartHalfRange},
                         {kStartCentre[0] + kStartHalfRange, kStartCentre[1] + kStartHalfRange}),
                "catch.xml", kHome, kHomeNoise, seed),
        ball_(JointId("ball")),
        ball_body_(BodyId("ball")) {}

 private:
  void PlaceObjects(std::span<const double> context) override {
    SetFreeBody(ball_, {kStartX, context[0], context[1]}, kLaunchVelocity);
  }

  StepResult Evaluate() const override {
    StepResult r;
    const auto b = BodyPosition(ball_body_);
    const auto f = FingerCentre();
    const bool held =
        std::hypot(b[0] - f[0], b[1] - f[1], b[2] - f[2]) <= kReach && b[2] > kMinHeight;
    r.reward = held ? 1.0 : 0.0;
    r.success = held;
    return r;
  }

  void ObserveTask(std::span<double> out) const override {
    ObserveFreeBody(ball_, ball_body_, out);
  }

  int ball_, ball_body_;
};

}  // namespace

std::unique_ptr<JacoEnv> MakeCatchEnv(uint64_t seed) { return std::make_unique<CatchEnv>(seed); }

}  // namespace hndp::rl
