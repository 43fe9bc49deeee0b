// A small OpenCV rasteriser for the simulated webcam: pinhole projection,
// a painter's-algorithm queue of shaded primitives (table, truncated cones
// for bowls and cups, capsules for the arm), supersampled then area-averaged
// so edges are smooth. Not a physics renderer: enough that a person (and a
// CNN) sees where the bowl is and how the arm stands.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "hndp/robot.h"

namespace hndp::trainer {

// OpenCV camera convention: x right, y down, z forward (optical axis).
struct PinholeCamera {
  int width = 224, height = 224;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // [px]
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();

  // Pixel of a world point; false if it is behind the camera.
  bool Project(const Eigen::Vector3d& world, cv::Point2d* pixel, double* depth = nullptr) const;
};

// A camera at `eye` looking at `target` with world `up` roughly up in the
// image, horizontal field of view `hfov` [rad].
PinholeCamera LookAtCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                           const Eigen::Vector3d& up, int width, int height, double hfov);

// RGB colour in [0, 1].
using Rgb = Eigen::Vector3d;

// Surface light: Lambert with one key light plus ambient.
struct Lighting {
  Eigen::Vector3d direction = Eigen::Vector3d(0.3, 0.4, 1.0).normalized();  // towards the light
  double ambient = 0.45;
  double diffuse = 0.6;
  double Shade(const Eigen::Vector3d& normal) const;
};

class SceneCanvas {
 public:
  SceneCanvas(const PinholeCamera& camera, const Lighting& lighting, int supersample = 3);

  // Background: a wall gradient above the horizon.
  void Background(const Rgb& top, const Rgb& bottom);
  // A horizontal rectangle at height z (table top), with wood-like stripes.
  void Table(double x0, double x1, double y0, double y1, double z, const Rgb& color);
  // A soft dark ellipse on the table under an object.
  void Shadow(const Eigen::Vector3d& center, double radius, double strength);
  // A solid of revolution about the vertical axis through `base` (truncated
  // cone from radius r_bottom at base.z to r_top at base.z + height). If
  // `open`, the inside is visible from above, drawn in `inner` with a fill
  // (beans/almonds) of colour `fill` at fill_height (0: none).
  void UprightFrustum(const Eigen::Vector3d& base, double r_bottom, double r_top, double height,
                      const Rgb& outer, const Rgb& inner, bool open, double fill_height = 0,
                      const Rgb& fill = Rgb(0.55, 0.38, 0.22));
  // The same solid along an arbitrary axis (a cup held in the hand).
  void Frustum(const Eigen::Vector3d& base, const Eigen::Vector3d& axis, double r_bottom,
               double r_top, double height, const Rgb& outer, const Rgb& inner);
  // A shaded cylinder with rounded ends (arm links, spoon handle).
  void Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, const Rgb& color);

  // Draws everything far to near, then applies exposure: pixel = gain *
  // colour * 255 + bias + N(0, noise_sigma), clamped. Returns CV_8UC3 in RGB
  // order at the camera's size. `noise_seed` makes the noise reproducible.
  cv::Mat Finish(double gain, double bias, double noise_sigma, uint64_t noise_seed);

  const PinholeCamera& camera() const { return camera_; }

 private:
  struct Item {
    double depth;
    std::function<void(cv::Mat&)> draw;
  };
  cv::Point ToCanvas(const cv::Point2d& p) const;
  bool ProjectCanvas(const Eigen::Vector3d& world, cv::Point* pixel, double* depth) const;
  void Push(double depth, std::function<void(cv::Mat&)> draw);

  PinholeCamera camera_;
  Lighting light_;
  int ss_;
  cv::Mat canvas_;  // CV_32FC3, RGB, supersampled
  std::vector<Item> items_;
};

// Draws the arm at joint angles q: links as capsules between the frame
// origins, a hand (two fingers) at the flange. Tools are drawn by the task.
void DrawPandaArm(SceneCanvas& canvas, const RobotModel& robot, const double* q);

}  // namespace hndp::trainer
