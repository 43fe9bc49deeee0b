// Scooping (paper §IV-B, docs/TASKS.md): a spoon on the flange, a bowl of
// almonds at one of 18 training / 10 held-out table locations. The expert
// dips into the near side of the bowl, drags along the bottom while turning
// the spoon level, and lifts it out level.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hndp/constants.h"
#include "hndp/kinematics.h"
#include "hndp/trainer/ik.h"
#include "hndp/trainer/min_jerk.h"
#include "hndp/trainer/tabletop.h"

namespace hndp::trainer {

namespace {

constexpr double kDeg = kPi / 180.0;

// Spoon: straight handle along the flange z axis, tip 0.24 m from the flange
// (past the Panda hand's 0.1034 m fingers). Its cup is bent back by 45 deg:
// the cup's opening normal in the tool frame is (1, 0, -1)/sqrt(2), so the
// spoon holds almonds when the handle is tilted 45 deg with the tip forward.
constexpr double kSpoonLength = 0.24;
constexpr double kCupLength = 0.025;  // tip to the centre of the spoon's cup
constexpr double kCupHalfWidth = 0.015;

// Success thresholds.
constexpr double kNearBottom = 0.02;  // [m] tip this close to the inner floor
constexpr double kMinDrag = 0.03;     // [m] horizontal travel near the bottom
constexpr double kLevelTilt = 25 * kDeg;
constexpr double kHoldAfterExit = 0.5;  // [s] stay level after leaving the bowl
// Where the expert dips, this far from the bowl's centre toward its near
// side: 2 cm inside the 4.5 cm floor radius. At 3.5 cm (before 2026-12-22)
// a policy 1-2 cm off at the dip hit the wall in fresh scenes (docs/TASKS.md,
// "Why fresh scenes fail").
constexpr double kDipOffset = 0.025;

Vessel BowlAt(const ObjectPose& p) {
  Vessel v;
  v.center = {p.x, p.y};
  v.r_bottom = 0.045;
  v.r_top = 0.08;
  v.height = 0.07;
  v.wall = 0.005;
  v.floor = 0.01;
  return v;
}

// Tool orientation: yaw psi toward the bowl from the base, handle pitched by
// phi (phi = 0: handle straight down, cup facing forward; phi = -45 deg: cup level).
Eigen::Quaterniond SpoonOrientation(double psi, double phi) { return ToolOrientation(psi, phi); }

struct SpoonState {
  Eigen::Vector3d tip;
  Eigen::Vector3d normal;               // opening of the spoon's cup
  std::vector<Eigen::Vector3d> points;  // collision samples: cup and handle
  Eigen::Vector3d flange, fingertips;
};

class ScoopTask final : public TabletopTask {
 public:
  ScoopTask() : TabletopTask("scoop", ScoopTrainLocations(), TableTestLocations(), SpoonRobot()) {}

  // Tool frame = Franka's end-effector orientation shifted along z to the spoon tip.
  static RobotModel SpoonRobot() { return PandaHoldingTool(0.0, kSpoonLength); }

  JointTrajectory ExpertDemo(const Scene& scene) const override {
    const Eigen::Vector2d c(scene.object.x, scene.object.y);
    const Vessel bowl = BowlAt(scene.object);
    // Drag sideways (perpendicular to the line from the base): the flange
    // trails the tip by the handle's tilt, and sideways that keeps it at a
    // comfortable reach for near and far bowls alike.
    const double psi = std::atan2(c.y(), c.x()) + kPi / 2;
    const Eigen::Vector3d u(std::cos(psi), std::sin(psi), 0);
    const Eigen::Vector3d center(c.x(), c.y(), 0);
    Pose home;
    ForwardKinematics(robot_, scene.start_q.data(), &home);
    const Eigen::Isometry3d h = ToEigen(home);
    const CartesianSample start{h.translation(), Eigen::Quaterniond(h.linear())};
    const double floor = bowl.floor;
    const std::vector<CartesianWaypoint> w = {
        // Above the near side of the bowl, handle vertical.
        {center - kDipOffset * u + Eigen::Vector3d(0, 0, bowl.height + 0.08),
         SpoonOrientation(psi, 0), 1.8},
        // Dip to just above the floor.
        {center - kDipOffset * u + Eigen::Vector3d(0, 0, floor + 0.008), SpoonOrientation(psi, 0),
         1.1},
        // Drag forward along the bottom, turning the cup level.
        {center + 0.02 * u + Eigen::Vector3d(0, 0, floor + 0.012),
         SpoonOrientation(psi, -45 * kDeg), 1.4},
        // Lift straight out, level.
        {center + 0.02 * u + Eigen::Vector3d(0, 0, bowl.height + 0.09),
         SpoonOrientation(psi, -45 * kDeg), 1.1},
        // Carry back toward the robot, still level.
        {0.5 * (center + 0.02 * u) + 0.5 * h.translation() + Eigen::Vector3d(0, 0, 0.05),
         SpoonOrientation(psi, -45 * kDeg), 1.4},
    };
    const auto path = MinJerkCartesianPath(start, w, kControlPeriod, kDemoPoints);
    return TrackCartesianPath(robot_, scene.start_q.data(), path, kControlPeriod);
  }

  Verdict Judge(const Scene& scene, const JointTrajectory& executed) const override {
    Verdict v;
    if (!JudgeCommon(scene, executed, &v)) return v;
    const Vessel bowl = BowlAt(scene.object);
    const double dt = executed.period;
    const auto states = States(scene, executed);
    double deepest = 1e9, drag = 0, worst_exit_tilt = 0;
    int exit_index = -1, last_inside = -1;
    bool collided = false;
    std::vector<Vessel::Zone> prev_zones;
    Eigen::Vector3d prev_tip = Eigen::Vector3d::Zero();
    bool prev_near_bottom = false;
    std::vector<SpoonState> spoon(states.size());
    for (size_t k = 0; k < states.size(); ++k) spoon[k] = Spoon(states[k].data());
    auto fail = [&](const char* what, size_t k, double value) {
      if (collided) return;
      collided = true;
      char buf[160];
      std::snprintf(buf, sizeof buf, what, k * dt, value);
      v.reasons.push_back(buf);
    };
    for (size_t k = 0; k < states.size(); ++k) {
      const SpoonState& s = spoon[k];
      std::vector<Vessel::Zone> zones;
      for (size_t i = 0; i < s.points.size(); ++i) {
        const Eigen::Vector3d& p = s.points[i];
        const Vessel::Zone z = bowl.Classify(p);
        zones.push_back(z);
        if (z == Vessel::Zone::kWall)
          fail("spoon hits the bowl wall at t=%.2f s (%.3f m up)", k, p.z());
        if (z == Vessel::Zone::kFloor && p.z() < bowl.floor - 0.003) {
          fail("spoon pushes through the bowl floor at t=%.2f s (%.3f m up)", k, p.z());
        }
        if (z == Vessel::Zone::kOutside && p.z() < 0.002) {
          fail("spoon hits the table at t=%.2f s (%.3f m up)", k, p.z());
        }
        if (!prev_zones.empty()) {
          const Vessel::Zone a = prev_zones[i];
          if ((a == Vessel::Zone::kInterior && z == Vessel::Zone::kOutside) ||
              (a == Vessel::Zone::kOutside && z == Vessel::Zone::kInterior)) {
            fail("spoon passes through the bowl wall at t=%.2f s (%.3f m up)", k, p.z());
          }
        }
      }
      for (const Eigen::Vector3d& p : {s.flange, s.fingertips}) {
        if (bowl.Radial(p) < bowl.r_top + bowl.wall + 0.03 && p.z() < bowl.height + 0.01) {
          fail("hand hits the bowl at t=%.2f s (%.3f m up)", k, p.z());
        }
      }
      const bool inside = zones[0] == Vessel::Zone::kInterior;
      if (inside) {
        deepest = std::min(deepest, s.tip.z() - bowl.floor);
        last_inside = static_cast<int>(k);
      }
      const bool near_bottom = inside && s.tip.z() - bowl.floor < kNearBottom + 0.01;
      if (near_bottom && prev_near_bottom) drag += (s.tip - prev_tip).head<2>().norm();
      prev_near_bottom = near_bottom;
      prev_tip = s.tip;
      prev_zones = std::move(zones);
    }
    // Exit: the first sample above the rim after the last one inside.
    if (last_inside >= 0) {
      for (size_t k = last_inside + 1; k < states.size(); ++k) {
        if (spoon[k].tip.z() >= bowl.height) {
          exit_index = static_cast<int>(k);
          break;
        }
      }
    }
    if (exit_index >= 0) {
      const size_t end =
          std::min(states.size(), exit_index + static_cast<size_t>(kHoldAfterExit / dt) + 1);
      for (size_t k = exit_index; k < end; ++k) {
        worst_exit_tilt =
            std::max(worst_exit_tilt, std::acos(std::clamp(spoon[k].normal.z(), -1.0, 1.0)));
      }
    }
    const double final_height = spoon.back().tip.z() - bowl.height;
    v.metrics.emplace_back("deepest_above_floor_m", deepest > 1e8 ? -1 : deepest);
    v.metrics.emplace_back("drag_m", drag);
    v.metrics.emplace_back("exit_tilt_deg", worst_exit_tilt / kDeg);
    v.metrics.emplace_back("final_above_rim_m", final_height);
    char buf[200];
    if (last_inside < 0) {
      v.reasons.push_back("spoon never enters the bowl");
    } else if (deepest > kNearBottom) {
      std::snprintf(buf, sizeof buf,
                    "spoon tip never within %.0f mm of the bowl floor (closest %.1f mm)",
                    kNearBottom * 1000, deepest * 1000);
      v.reasons.push_back(buf);
    } else if (drag < kMinDrag) {
      std::snprintf(buf, sizeof buf, "spoon drags only %.1f mm along the bottom (need %.0f mm)",
                    drag * 1000, kMinDrag * 1000);
      v.reasons.push_back(buf);
    }
    if (last_inside >= 0) {
      if (exit_index < 0 || final_height < 0.02) {
        v.reasons.push_back("spoon is not lifted out of the bowl by the end");
      } else if (worst_exit_tilt > kLevelTilt) {
        std::snprintf(buf, sizeof buf,
                      "spoon leaves the bowl tilted %.0f deg from level (max %.0f): almonds spill",
                      worst_exit_tilt / kDeg, kLevelTilt / kDeg);
        v.reasons.push_back(buf);
      }
    }
    v.success = v.reasons.empty();
    return v;
  }

  nlohmann::json Metadata() const override {
    const Vessel b = BowlAt({});
    return {{"name", "scoop"},
            {"description", "spoon on the flange scoops almonds from a bowl on the table"},
            {"tool", {{"kind", "spoon"}, {"length_m", kSpoonLength}, {"tcp", "spoon tip"}}},
            {"object",
             {{"kind", "bowl"},
              {"inner_radius_bottom_m", b.r_bottom},
              {"inner_radius_top_m", b.r_top},
              {"height_m", b.height},
              {"wall_m", b.wall},
              {"floor_m", b.floor}}},
            {"success",
             {{"near_bottom_m", kNearBottom},
              {"min_drag_m", kMinDrag},
              {"max_exit_tilt_deg", kLevelTilt / kDeg},
              {"level_hold_s", kHoldAfterExit}}}};
  }

 protected:
  SpoonState Spoon(const double* q) const {
    const Eigen::Isometry3d f = FlangePose(robot_, q);
    Eigen::Isometry3d tool = f * ToEigen(robot_.tool);
    const Eigen::Vector3d x = tool.linear().col(0), y = tool.linear().col(1),
                          z = tool.linear().col(2);
    SpoonState s;
    s.tip = tool.translation();
    s.normal = (x - z).normalized();
    const Eigen::Vector3d cup = s.tip - kCupLength * z;
    s.points = {s.tip, cup, cup + kCupHalfWidth * y, cup - kCupHalfWidth * y};
    for (double d = 0.05; d <= 0.141; d += 0.01) s.points.push_back(s.tip - d * z);
    s.flange = f.translation();
    s.fingertips = f * Eigen::Vector3d(0, 0, 0.1034);
    return s;
  }

  void DrawObjects(SceneCanvas& canvas, const Scene& scene) const override {
    const Vessel b = BowlAt(scene.object);
    const Eigen::Vector3d base(b.center.x(), b.center.y(), 0);
    canvas.Shadow(base, b.r_top + 0.015, 0.35);
    canvas.UprightFrustum(base, b.r_bottom + b.wall, b.r_top + b.wall, b.height,
                          Rgb(0.20, 0.35, 0.75), Rgb(0.78, 0.82, 0.88), true, 0.045);
  }

  void DrawTool(SceneCanvas& canvas, const double* q) const override {
    const SpoonState s = Spoon(q);
    const Eigen::Isometry3d f = FlangePose(robot_, q);
    canvas.Capsule(f * Eigen::Vector3d(0, 0, 0.08), s.tip - kCupLength * (f.linear().col(2)), 0.006,
                   Rgb(0.75, 0.76, 0.8));
    canvas.Capsule(s.tip - 2 * kCupLength * f.linear().col(2), s.tip, 0.016, Rgb(0.8, 0.8, 0.84));
  }
};

}  // namespace

HNDP_REGISTER_TASK(scoop, {"scoop", [] { return std::unique_ptr<Task>(new ScoopTask); }, nullptr});

}  // namespace hndp::trainer
