// What scooping and pouring share: the table and its train/test locations,
// the webcam, per-observation perturbations, vessels (bowls, cups) as
// truncated cones, and a base class that samples scenes and renders them.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "hndp/trainer/render.h"
#include "hndp/trainer/task.h"

namespace hndp::trainer {

// Deterministic random numbers (SplitMix64): identical on every platform,
// unlike std:: distributions.
class SceneRng {
 public:
  explicit SceneRng(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  double Uniform(double lo, double hi);  // [lo, hi)
  double Normal();                       // N(0, 1), Box-Muller

 private:
  uint64_t state_;
};

// Mixes the identifying parts of an observation into one seed.
uint64_t MixSeed(std::string_view task, Split split, int region, int round, uint64_t seed);

// The table locations of the paper's supplementary Figure 1, as a layout:
// 18 training locations on a 3 x 6 grid (x 0.42..0.62 m, y -0.25..0.25 m),
// 10 held-out test locations between the grid points. Pouring uses 16 of
// the 18 (the two far corners are dropped).
std::vector<Eigen::Vector2d> ScoopTrainLocations();
std::vector<Eigen::Vector2d> PourTrainLocations();
std::vector<Eigen::Vector2d> TableTestLocations();

// A bowl or cup standing on the table: a truncated cone, open at the top.
// Radii are inner radii; the wall has thickness `wall`, the floor `floor`.
struct Vessel {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double r_bottom = 0.045, r_top = 0.08;  // [m] inner radius at floor / rim
  double height = 0.07;                   // [m] rim above the table
  double wall = 0.005, floor = 0.01;      // [m]

  enum class Zone {
    kAbove,     // above the rim
    kOutside,   // below the rim, outside the wall
    kInterior,  // inside the vessel, above the floor
    kWall,      // inside the wall material
    kFloor,     // inside the floor material (or below it within the footprint)
  };
  double InnerRadius(double z) const;  // at height z (clamped to [floor, height])
  Zone Classify(const Eigen::Vector3d& p) const;
  double Radial(const Eigen::Vector3d& p) const;
};
const char* ZoneName(Vessel::Zone zone);

// The fixed webcam: in front of the robot, looking back at the table. The
// perturbation shifts and rotates it (the paper moved its camera a little).
PinholeCamera TableWebcam(const Perturbation& perturbation, int width, int height);

// Nuisance for one observation (all within the ranges of Perturbation).
Perturbation SamplePerturbation(SceneRng& rng);

// Lowest height [m] of the arm's link frame origins from link 2 to the
// flange, the hand centre and the finger tips (table clearance check).
double ArmLowestPoint(const RobotModel& robot, const double* q);

// Flange pose as Eigen (for tool geometry computed by the tasks).
Eigen::Isometry3d FlangePose(const RobotModel& robot, const double* q);

// Flange orientation for a hand-held tool: pointing down (flange z along -z
// of the base), turned by `yaw` about the base z, then pitched by `pitch`
// about the turned y axis. The spoon and the cup share this parametrisation.
Eigen::Quaterniond ToolOrientation(double yaw, double pitch);

// The Panda holding a tool in Franka's end-effector frame (the flange turned
// -45 deg about z, x forward at home): TCP with that orientation, `forward`
// along the EE frame's x and `up` along the flange z. Spoon and cup share it.
RobotModel PandaHoldingTool(double forward, double up);

// Base for scooping and pouring: regions are table locations of one object.
class TabletopTask : public Task {
 public:
  TabletopTask(std::string name, std::vector<Eigen::Vector2d> train,
               std::vector<Eigen::Vector2d> test, RobotModel robot);

  std::string Name() const override { return name_; }
  const RobotModel& Robot() const override { return robot_; }
  ImageSpec Image() const override { return {224, 224, 3}; }
  int RegionCount(Split split) const override;
  Region GetRegion(Split split, int index) const override;
  Scene SampleScene(Split split, int index, int round, uint64_t seed) const override;
  Scene NominalScene(Split split, int index) const override;
  cv::Mat RenderObservation(const Scene& scene) const override;
  cv::Mat RenderOutcome(const Scene& scene, const JointTrajectory& executed) const override;

 protected:
  // The objects on the table (drawn after the table, before the arm).
  virtual void DrawObjects(SceneCanvas& canvas, const Scene& scene) const = 0;
  // The tool in the hand at joint angles q.
  virtual void DrawTool(SceneCanvas& canvas, const double* q) const = 0;
  // Frame-by-frame tool point for RenderOutcome (default: the TCP).
  virtual Eigen::Vector3d PathPoint(const double* q) const;
  // Checks shared by both judges, appended to `v`: trajectory shape and
  // limits, and the arm against the table. Returns false if the motion
  // cannot be executed at all (then the task-specific part is skipped).
  bool JudgeCommon(const Scene& scene, const JointTrajectory& executed, Verdict* v) const;
  // The executed states: start followed by every trajectory point.
  std::vector<std::array<double, 7>> States(const Scene& scene,
                                            const JointTrajectory& executed) const;

  std::string name_;
  std::vector<Eigen::Vector2d> train_, test_;
  RobotModel robot_;
};

}  // namespace hndp::trainer
