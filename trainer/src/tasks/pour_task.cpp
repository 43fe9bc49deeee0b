// Pouring (paper §IV-C, docs/TASKS.md): a 100 ml paper cup of almonds in the
// hand, a target cup at one of 16 training / 10 held-out table locations.
// The expert brings the cup over the target, tilts it past the pouring angle
// with the lip over the target opening, holds, and turns it back upright.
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

// The held cup in Franka's end-effector frame (x forward at home, z along
// the fingers): gripped by its side, axis offset kCupOffset in front of the
// fingers, mouth kMouthZ below the flange, opening up (along -z) at home.
constexpr double kCupHeight = 0.08, kCupTopRadius = 0.035, kCupBottomRadius = 0.025;
constexpr double kCupOffset = 0.04, kMouthZ = 0.06;
// Success thresholds.
constexpr double kPourAngle = 75 * kDeg;  // almonds leave the cup past this tilt
constexpr double kMinPourTime = 1.0;      // [s] lip over the opening while pouring
constexpr double kMaxSpillTime = 0.04;    // [s] tilted past the angle elsewhere
constexpr double kOpeningMargin = 0.01;   // [m] lip this far inside the target rim
constexpr double kMaxPourHeight = 0.12;   // [m] lip above the target rim

Vessel TargetAt(const ObjectPose& p) {
  Vessel v;
  v.center = {p.x, p.y};
  v.r_bottom = kCupBottomRadius;
  v.r_top = kCupTopRadius;
  v.height = kCupHeight;
  v.wall = 0.002;
  v.floor = 0.004;
  return v;
}

// Yaw psi of the pour direction, tilt theta of the cup axis from vertical.
Eigen::Quaterniond CupOrientation(double psi, double theta) { return ToolOrientation(psi, theta); }

struct HeldCup {
  Eigen::Vector3d axis;           // bottom → mouth
  Eigen::Vector3d bottom, mouth;  // centres
  Eigen::Vector3d lip;            // lowest point of the rim
  double tilt = 0;                // [rad] axis from vertical
  std::vector<Eigen::Vector3d> surface;
  Eigen::Vector3d flange, fingertips;
};

class PourTask final : public TabletopTask {
 public:
  PourTask() : TabletopTask("pour", PourTrainLocations(), TableTestLocations(), CupRobot()) {}

  // TCP = the cup's lip on the pouring side, orientation of Franka's EE frame.
  static RobotModel CupRobot() { return PandaHoldingTool(kCupOffset + kCupTopRadius, kMouthZ); }

  JointTrajectory ExpertDemo(const Scene& scene) const override {
    const Vessel target = TargetAt(scene.object);
    const Eigen::Vector3d c(scene.object.x, scene.object.y, 0);
    // Pour sideways (perpendicular to the line from the base), like the scoop.
    const double psi = std::atan2(c.y(), c.x()) + kPi / 2;
    const Eigen::Vector3d u(std::cos(psi), std::sin(psi), 0);
    Pose home;
    ForwardKinematics(robot_, scene.start_q.data(), &home);
    const Eigen::Isometry3d h = ToEigen(home);
    const CartesianSample start{h.translation(), Eigen::Quaterniond(h.linear())};
    const double rim = target.height;
    const std::vector<CartesianWaypoint> w = {
        {c - 0.02 * u + Eigen::Vector3d(0, 0, rim + 0.13), CupOrientation(psi, 0), 2.0},
        {c + Eigen::Vector3d(0, 0, rim + 0.03), CupOrientation(psi, 105 * kDeg), 1.6},
        {c + Eigen::Vector3d(0, 0, rim + 0.03), CupOrientation(psi, 105 * kDeg), 1.5},
        {c - 0.02 * u + Eigen::Vector3d(0, 0, rim + 0.13), CupOrientation(psi, 0), 1.8},
    };
    const auto path = MinJerkCartesianPath(start, w, kControlPeriod, kDemoPoints);
    return TrackCartesianPath(robot_, scene.start_q.data(), path, kControlPeriod);
  }

  Verdict Judge(const Scene& scene, const JointTrajectory& executed) const override {
    Verdict v;
    if (!JudgeCommon(scene, executed, &v)) return v;
    const Vessel target = TargetAt(scene.object);
    const double dt = executed.period;
    const auto states = States(scene, executed);
    double pour_time = 0, spill_time = 0, max_tilt = 0, worst_spill_distance = 0;
    bool collided = false;
    auto fail = [&](const char* what, size_t k, double value) {
      if (collided) return;
      collided = true;
      char buf[160];
      std::snprintf(buf, sizeof buf, what, k * dt, value);
      v.reasons.push_back(buf);
    };
    for (size_t k = 0; k < states.size(); ++k) {
      const HeldCup cup = Cup(states[k].data());
      max_tilt = std::max(max_tilt, cup.tilt);
      for (const Eigen::Vector3d& p : cup.surface) {
        const Vessel::Zone z = target.Classify(p);
        if (z != Vessel::Zone::kAbove && z != Vessel::Zone::kOutside) {
          fail("held cup hits the target cup at t=%.2f s (%.3f m up)", k, p.z());
        }
        if (p.z() < 0.002) fail("held cup hits the table at t=%.2f s (%.3f m up)", k, p.z());
      }
      for (const Eigen::Vector3d& p : {cup.flange, cup.fingertips}) {
        if (target.Radial(p) < target.r_top + 0.03 && p.z() < target.height + 0.01) {
          fail("hand hits the target cup at t=%.2f s (%.3f m up)", k, p.z());
        }
      }
      if (cup.tilt > kPourAngle && k > 0) {
        const double d = target.Radial(cup.lip);
        const double above = cup.lip.z() - target.height;
        if (d <= target.r_top - kOpeningMargin && above >= 0 && above <= kMaxPourHeight) {
          pour_time += dt;
        } else {
          spill_time += dt;
          worst_spill_distance = std::max(worst_spill_distance, d);
        }
      }
    }
    v.metrics.emplace_back("max_tilt_deg", max_tilt / kDeg);
    v.metrics.emplace_back("pour_time_s", pour_time);
    v.metrics.emplace_back("spill_time_s", spill_time);
    char buf[200];
    if (max_tilt <= kPourAngle) {
      std::snprintf(buf, sizeof buf, "cup never tilted past the pouring angle %.0f deg (max %.0f)",
                    kPourAngle / kDeg, max_tilt / kDeg);
      v.reasons.push_back(buf);
    } else {
      if (spill_time > kMaxSpillTime) {
        std::snprintf(buf, sizeof buf,
                      "almonds spill: tilted past %.0f deg for %.2f s with the lip off the target "
                      "opening (up to %.1f cm from its centre)",
                      kPourAngle / kDeg, spill_time, worst_spill_distance * 100);
        v.reasons.push_back(buf);
      }
      if (pour_time < kMinPourTime) {
        std::snprintf(buf, sizeof buf,
                      "lip over the target opening for %.2f s while pouring (need %.1f s)",
                      pour_time, kMinPourTime);
        v.reasons.push_back(buf);
      }
    }
    v.success = v.reasons.empty();
    return v;
  }

  nlohmann::json Metadata() const override {
    const Vessel t = TargetAt({});
    return {{"name", "pour"},
            {"description", "cup of almonds in the hand, poured into a target cup on the table"},
            {"tool",
             {{"kind", "cup"},
              {"height_m", kCupHeight},
              {"top_radius_m", kCupTopRadius},
              {"bottom_radius_m", kCupBottomRadius},
              {"tcp", "cup lip, pouring side"}}},
            {"object",
             {{"kind", "cup"},
              {"inner_radius_bottom_m", t.r_bottom},
              {"inner_radius_top_m", t.r_top},
              {"height_m", t.height}}},
            {"success",
             {{"pour_angle_deg", kPourAngle / kDeg},
              {"min_pour_time_s", kMinPourTime},
              {"max_spill_time_s", kMaxSpillTime},
              {"opening_margin_m", kOpeningMargin},
              {"max_pour_height_m", kMaxPourHeight}}}};
  }

 protected:
  HeldCup Cup(const double* q) const {
    const Eigen::Isometry3d f = FlangePose(robot_, q);
    const Eigen::Matrix3d ee = f.linear() * Eigen::AngleAxisd(-kPi / 4, Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d ex = ee.col(0), ey = ee.col(1), ez = ee.col(2);
    HeldCup c;
    c.axis = -ez;
    c.mouth = f.translation() + kCupOffset * ex + kMouthZ * ez;
    c.bottom = c.mouth - kCupHeight * c.axis;
    c.tilt = std::acos(std::clamp(c.axis.z(), -1.0, 1.0));
    double lowest = 1e9;
    for (int i = 0; i < 24; ++i) {
      const double a = 2 * kPi * i / 24;
      const Eigen::Vector3d d = std::cos(a) * ex + std::sin(a) * ey;
      const Eigen::Vector3d rim = c.mouth + kCupTopRadius * d;
      if (rim.z() < lowest) lowest = rim.z(), c.lip = rim;
      if (i % 2 == 0) {
        c.surface.push_back(rim);
        c.surface.push_back(c.bottom + kCupBottomRadius * d);
        c.surface.push_back(0.5 * (c.mouth + c.bottom) +
                            0.5 * (kCupTopRadius + kCupBottomRadius) * d);
      }
    }
    c.surface.push_back(c.bottom);
    c.flange = f.translation();
    c.fingertips = f * Eigen::Vector3d(0, 0, 0.1034);
    return c;
  }

  Eigen::Vector3d PathPoint(const double* q) const override { return Cup(q).lip; }

  void DrawObjects(SceneCanvas& canvas, const Scene& scene) const override {
    const Vessel t = TargetAt(scene.object);
    const Eigen::Vector3d base(t.center.x(), t.center.y(), 0);
    canvas.Shadow(base, t.r_top + 0.01, 0.35);
    canvas.UprightFrustum(base, t.r_bottom, t.r_top, t.height, Rgb(0.85, 0.2, 0.15),
                          Rgb(0.9, 0.88, 0.84), true);
  }

  void DrawTool(SceneCanvas& canvas, const double* q) const override {
    const HeldCup c = Cup(q);
    canvas.Frustum(c.bottom, c.axis, kCupBottomRadius, kCupTopRadius, kCupHeight,
                   Rgb(0.95, 0.95, 0.92), Rgb(0.55, 0.38, 0.22));
  }
};

}  // namespace

HNDP_REGISTER_TASK(pour, {"pour", [] { return std::unique_ptr<Task>(new PourTask); }, nullptr});

}  // namespace hndp::trainer
