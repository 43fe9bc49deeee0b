#include "hndp/trainer/tabletop.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "hndp/constants.h"
#include "hndp/fnv1a.h"
#include "hndp/kinematics.h"
#include "hndp/splitmix64.h"
#include "hndp/trainer/trajectory_check.h"

namespace hndp::trainer {

namespace {
constexpr double kDeg = kPi / 180.0;
}  // namespace

uint64_t SceneRng::Next() { return SplitMix64(state_); }

double SceneRng::Uniform(double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(Next() >> 11) * 0x1.0p-53;
}

double SceneRng::Normal() {
  const double u1 = std::max(Uniform(0, 1), 1e-300), u2 = Uniform(0, 1);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

uint64_t MixSeed(std::string_view task, Split split, int region, int round, uint64_t seed) {
  // FNV-1a over the parts, each as 8 bytes, from the short basis: every
  // scene, and so every kept Table I cell, is drawn from these seeds.
  uint64_t h = kFnv1a64ShortBasis;
  for (char c : task) h = Fnv1a64Le(static_cast<unsigned char>(c), h);
  h = Fnv1a64Le(split == Split::kTrain ? 1 : 2, h);
  h = Fnv1a64Le(static_cast<uint64_t>(region), h);
  h = Fnv1a64Le(static_cast<uint64_t>(round), h);
  return Fnv1a64Le(seed, h);
}

std::vector<Eigen::Vector2d> ScoopTrainLocations() {
  std::vector<Eigen::Vector2d> v;
  for (double x : {0.42, 0.52, 0.62}) {
    for (double y : {-0.25, -0.15, -0.05, 0.05, 0.15, 0.25}) v.emplace_back(x, y);
  }
  return v;
}

std::vector<Eigen::Vector2d> PourTrainLocations() {
  std::vector<Eigen::Vector2d> v;
  for (const auto& p : ScoopTrainLocations()) {
    if (p.x() > 0.6 && std::abs(p.y()) > 0.2) continue;  // the two far corners
    v.push_back(p);
  }
  return v;
}

std::vector<Eigen::Vector2d> TableTestLocations() {
  std::vector<Eigen::Vector2d> v;
  for (double x : {0.47, 0.57}) {
    for (double y : {-0.20, -0.10, 0.0, 0.10, 0.20}) v.emplace_back(x, y);
  }
  return v;
}

double Vessel::InnerRadius(double z) const {
  const double u = std::clamp((z - floor) / (height - floor), 0.0, 1.0);
  return r_bottom + (r_top - r_bottom) * u;
}

double Vessel::Radial(const Eigen::Vector3d& p) const { return (p.head<2>() - center).norm(); }

Vessel::Zone Vessel::Classify(const Eigen::Vector3d& p) const {
  if (p.z() >= height) return Zone::kAbove;
  const double r = Radial(p);
  const double r_in = InnerRadius(p.z());
  if (r > r_in + wall) return Zone::kOutside;
  if (p.z() < floor) return Zone::kFloor;
  if (r > r_in) return Zone::kWall;
  return Zone::kInterior;
}

const char* ZoneName(Vessel::Zone zone) {
  switch (zone) {
    case Vessel::Zone::kAbove:
      return "above";
    case Vessel::Zone::kOutside:
      return "outside";
    case Vessel::Zone::kInterior:
      return "interior";
    case Vessel::Zone::kWall:
      return "wall";
    case Vessel::Zone::kFloor:
      return "floor";
  }
  return "?";
}

PinholeCamera TableWebcam(const Perturbation& p, int width, int height) {
  // In front of the robot and to its right, 0.8 m up, looking at the middle
  // of the work area.
  const Eigen::Vector3d eye(1.30, -0.55, 0.85);
  const Eigen::Vector3d target(0.40, 0.0, 0.12);
  PinholeCamera cam =
      LookAtCamera(eye, target, Eigen::Vector3d::UnitZ(), width, height, 58.0 * kDeg);
  // Perturb in the camera's own frame: shift, then small rotations.
  Eigen::Isometry3d world_from_cam = cam.camera_from_world.inverse();
  world_from_cam.translation() +=
      Eigen::Vector3d(p.camera_shift[0], p.camera_shift[1], p.camera_shift[2]);
  world_from_cam.linear() =
      world_from_cam.linear() * (Eigen::AngleAxisd(p.camera_rotate[0], Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(p.camera_rotate[1], Eigen::Vector3d::UnitX()) *
                                 Eigen::AngleAxisd(p.camera_rotate[2], Eigen::Vector3d::UnitY()))
                                    .toRotationMatrix();
  cam.camera_from_world = world_from_cam.inverse();
  return cam;
}

Perturbation SamplePerturbation(SceneRng& rng) {
  Perturbation p;
  for (double& s : p.camera_shift) s = rng.Uniform(-0.01, 0.01);
  for (double& r : p.camera_rotate) r = rng.Uniform(-1.0, 1.0) * kDeg;
  p.light_gain = rng.Uniform(0.85, 1.15);
  p.light_bias = rng.Uniform(-12, 12);
  p.light_azimuth = rng.Uniform(-0.6, 0.6);
  p.noise_sigma = rng.Uniform(1.0, 4.0);
  p.object_shift[0] = rng.Uniform(-0.008, 0.008);
  p.object_shift[1] = rng.Uniform(-0.008, 0.008);
  return p;
}

double ArmLowestPoint(const RobotModel& robot, const double* q) {
  Pose frames[LinkFrameCount(kMaxJoints)];
  if (!LinkFrames(robot, q, frames)) return -1e9;
  double lowest = 1e9;
  for (int i = 2; i <= robot.dof + 1; ++i) lowest = std::min(lowest, frames[i].position[2]);
  // Fingertips: 0.1034 m along the flange z axis.
  const Pose& f = frames[robot.dof + 1];
  lowest = std::min(lowest, f.position[2] + 0.1034 * f.rotation[8]);
  return lowest;
}

Eigen::Quaterniond ToolOrientation(double yaw, double pitch) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
}

RobotModel PandaHoldingTool(double forward, double up) {
  RobotModel r = PandaRobot();
  const double c = std::cos(-kPi / 4), s = std::sin(-kPi / 4);
  r.tool.rotation[0] = c, r.tool.rotation[1] = -s, r.tool.rotation[3] = s, r.tool.rotation[4] = c;
  if (forward != 0) {  // (else +0.0 stays, not sin * 0 = -0.0: model bytes would change)
    r.tool.position[0] = c * forward;
    r.tool.position[1] = s * forward;
  }
  r.tool.position[2] = up;
  return r;
}

Eigen::Isometry3d FlangePose(const RobotModel& robot, const double* q) {
  Pose flange;
  ForwardKinematics(robot, q, nullptr, &flange);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = flange.rotation[r * 3 + c];
    t.translation()[r] = flange.position[r];
  }
  return t;
}

TabletopTask::TabletopTask(std::string name, std::vector<Eigen::Vector2d> train,
                           std::vector<Eigen::Vector2d> test, RobotModel robot)
    : name_(std::move(name)), train_(std::move(train)), test_(std::move(test)), robot_(robot) {}

int TabletopTask::RegionCount(Split split) const {
  return static_cast<int>(split == Split::kTrain ? train_.size() : test_.size());
}

Region TabletopTask::GetRegion(Split split, int index) const {
  const auto& list = split == Split::kTrain ? train_ : test_;
  if (index < 0 || index >= static_cast<int>(list.size())) {
    throw std::out_of_range(name_ + ": " + SplitName(split) + " region " + std::to_string(index) +
                            " does not exist (0.." + std::to_string(list.size()) + ")");
  }
  Region r;
  r.id = index;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s-%02d", SplitName(split), index);
  r.name = buf;
  r.object.x = list[index].x();
  r.object.y = list[index].y();
  return r;
}

Scene TabletopTask::NominalScene(Split split, int index) const {
  const Region r = GetRegion(split, index);
  Scene s;
  s.task = name_;
  s.split = split;
  s.region = index;
  s.object = r.object;
  std::copy(kPandaHome, kPandaHome + 7, s.start_q.begin());
  return s;
}

Scene TabletopTask::SampleScene(Split split, int index, int round, uint64_t seed) const {
  Scene s = NominalScene(split, index);
  s.round = round;
  s.seed = seed;
  SceneRng rng(MixSeed(name_, split, index, round, seed));
  s.perturbation = SamplePerturbation(rng);
  s.object.x += s.perturbation.object_shift[0];
  s.object.y += s.perturbation.object_shift[1];
  return s;
}

cv::Mat TabletopTask::RenderObservation(const Scene& scene) const {
  const Perturbation& p = scene.perturbation;
  const ImageSpec spec = Image();
  const PinholeCamera cam = TableWebcam(p, spec.width, spec.height);
  Lighting light;
  light.direction =
      Eigen::Vector3d(0.4 * std::cos(p.light_azimuth), 0.4 * std::sin(p.light_azimuth), 1.0)
          .normalized();
  SceneCanvas canvas(cam, light);
  canvas.Background(Rgb(0.78, 0.80, 0.83), Rgb(0.60, 0.62, 0.66));
  canvas.Table(-0.35, 1.05, -0.75, 0.75, 0.0, Rgb(0.72, 0.55, 0.36));
  DrawObjects(canvas, scene);
  DrawPandaArm(canvas, robot_, scene.start_q.data());
  DrawTool(canvas, scene.start_q.data());
  return canvas.Finish(p.light_gain, p.light_bias, p.noise_sigma,
                       MixSeed(name_, scene.split, scene.region, scene.round, scene.seed) ^ 0x5eed);
}

Eigen::Vector3d TabletopTask::PathPoint(const double* q) const {
  Pose tool;
  ForwardKinematics(robot_, q, &tool);
  return {tool.position[0], tool.position[1], tool.position[2]};
}

cv::Mat TabletopTask::RenderOutcome(const Scene& scene, const JointTrajectory& executed) const {
  cv::Mat img = RenderObservation(scene);
  cv::Mat big;
  cv::resize(img, big, cv::Size(), 3, 3, cv::INTER_CUBIC);
  const PinholeCamera cam = TableWebcam(scene.perturbation, big.cols, big.rows);
  std::vector<cv::Point> path;
  for (const auto& q : States(scene, executed)) {
    cv::Point2d px;
    bool finite = true;
    for (double v : q) finite = finite && std::isfinite(v);
    if (finite && cam.Project(PathPoint(q.data()), &px)) {
      path.emplace_back(static_cast<int>(px.x), static_cast<int>(px.y));
    }
  }
  if (path.size() >= 2) {
    cv::polylines(big, path, false, cv::Scalar(255, 40, 40), 2, cv::LINE_AA);  // RGB red
    cv::circle(big, path.front(), 5, cv::Scalar(40, 200, 40), cv::FILLED, cv::LINE_AA);
    cv::circle(big, path.back(), 5, cv::Scalar(40, 40, 255), cv::FILLED, cv::LINE_AA);
  }
  return big;
}

std::vector<std::array<double, 7>> TabletopTask::States(const Scene& scene,
                                                        const JointTrajectory& executed) const {
  std::vector<std::array<double, 7>> out;
  out.push_back(scene.start_q);
  if (executed.dof != 7) return out;
  for (int k = 0; k < executed.points(); ++k) {
    std::array<double, 7> q;
    std::copy(executed.point(k), executed.point(k) + 7, q.begin());
    out.push_back(q);
  }
  return out;
}

bool TabletopTask::JudgeCommon(const Scene& scene, const JointTrajectory& executed,
                               Verdict* v) const {
  if (executed.dof != robot_.dof || executed.points() != kDemoPoints) {
    v->reasons.push_back("trajectory has " + std::to_string(executed.points()) + " points of " +
                         std::to_string(executed.dof) + " joints, expected " +
                         std::to_string(kDemoPoints) + " of " + std::to_string(robot_.dof));
    return false;
  }
  if (!PassesJointLimits(robot_, scene.start_q.data(), executed, check_rate_limits_, v))
    return false;
  double lowest = 1e9;
  int at = 0;
  for (int k = 0; k < executed.points(); ++k) {
    const double z = ArmLowestPoint(robot_, executed.point(k));
    if (z < lowest) lowest = z, at = k;
  }
  v->metrics.emplace_back("arm_lowest_m", lowest);
  if (lowest < 0.04) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "arm hits the table at t=%.2f s (link %.3f m above it)",
                  (at + 1) * executed.period, lowest);
    v->reasons.push_back(buf);
  }
  return true;
}

}  // namespace hndp::trainer
