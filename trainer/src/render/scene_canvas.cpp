#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hndp/constants.h"
#include "hndp/trainer/render.h"

namespace hndp::trainer {

namespace {

cv::Scalar ToScalar(const Rgb& c, double shade = 1.0) {
  return cv::Scalar(std::clamp(c[0] * shade, 0.0, 1.0), std::clamp(c[1] * shade, 0.0, 1.0),
                    std::clamp(c[2] * shade, 0.0, 1.0));
}
}  // namespace

bool PinholeCamera::Project(const Eigen::Vector3d& world, cv::Point2d* pixel, double* depth) const {
  const Eigen::Vector3d c = camera_from_world * world;
  if (c.z() <= 1e-3) return false;
  if (pixel) *pixel = {fx * c.x() / c.z() + cx, fy * c.y() / c.z() + cy};
  if (depth) *depth = c.z();
  return true;
}

PinholeCamera LookAtCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                           const Eigen::Vector3d& up, int width, int height, double hfov) {
  PinholeCamera cam;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = 0.5 * width / std::tan(0.5 * hfov);
  cam.cx = 0.5 * width;
  cam.cy = 0.5 * height;
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();  // image right
  const Eigen::Vector3d y = z.cross(x);                // image down
  Eigen::Matrix3d world_from_cam;
  world_from_cam.col(0) = x;
  world_from_cam.col(1) = y;
  world_from_cam.col(2) = z;
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  w.linear() = world_from_cam;
  w.translation() = eye;
  cam.camera_from_world = w.inverse();
  return cam;
}

double Lighting::Shade(const Eigen::Vector3d& normal) const {
  return ambient + diffuse * std::max(0.0, normal.normalized().dot(direction));
}

SceneCanvas::SceneCanvas(const PinholeCamera& camera, const Lighting& lighting, int supersample)
    : camera_(camera), light_(lighting), ss_(std::max(1, supersample)) {
  canvas_ = cv::Mat(camera.height * ss_, camera.width * ss_, CV_32FC3, cv::Scalar(0, 0, 0));
}

cv::Point SceneCanvas::ToCanvas(const cv::Point2d& p) const {
  // 4 fractional bits keep sub-pixel precision in cv::fillPoly/line (shift = 4).
  return cv::Point(static_cast<int>(std::lround(p.x * ss_ * 16)),
                   static_cast<int>(std::lround(p.y * ss_ * 16)));
}

bool SceneCanvas::ProjectCanvas(const Eigen::Vector3d& world, cv::Point* pixel,
                                double* depth) const {
  cv::Point2d p;
  if (!camera_.Project(world, &p, depth)) return false;
  *pixel = ToCanvas(p);
  return true;
}

void SceneCanvas::Push(double depth, std::function<void(cv::Mat&)> draw) {
  items_.push_back({depth, std::move(draw)});
}

void SceneCanvas::Background(const Rgb& top, const Rgb& bottom) {
  const int h = canvas_.rows;
  for (int r = 0; r < h; ++r) {
    const double u = static_cast<double>(r) / std::max(1, h - 1);
    canvas_.row(r).setTo(ToScalar(top * (1 - u) + bottom * u));
  }
}

void SceneCanvas::Table(double x0, double x1, double y0, double y1, double z, const Rgb& color) {
  const Eigen::Vector3d up(0, 0, 1);
  const double shade = light_.Shade(up);
  Push(1e9, [=, this](cv::Mat& img) {
    // Split the table into strips along x so the near part can be clipped
    // by the camera plane without distorting the far part.
    const int strips = 24;
    for (int s = 0; s < strips; ++s) {
      const double xa = x0 + (x1 - x0) * s / strips, xb = x0 + (x1 - x0) * (s + 1) / strips;
      cv::Point q[4];
      bool ok = ProjectCanvas({xa, y0, z}, &q[0], nullptr) &&
                ProjectCanvas({xb, y0, z}, &q[1], nullptr) &&
                ProjectCanvas({xb, y1, z}, &q[2], nullptr) &&
                ProjectCanvas({xa, y1, z}, &q[3], nullptr);
      if (!ok) continue;
      // Wood grain: alternate slightly different tones.
      const double grain = (s % 2 == 0) ? 1.0 : 0.95;
      cv::fillConvexPoly(img, q, 4, ToScalar(color, shade * grain), cv::LINE_AA, 4);
    }
  });
}

void SceneCanvas::Shadow(const Eigen::Vector3d& center, double radius, double strength) {
  Push(1e8, [=, this](cv::Mat& img) {
    std::vector<cv::Point> poly;
    for (int i = 0; i < 36; ++i) {
      const double a = 2 * kPi * i / 36;
      cv::Point p;
      if (ProjectCanvas(center + Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), 0), &p,
                        nullptr)) {
        poly.push_back(p);
      }
    }
    if (poly.size() < 3) return;
    cv::Mat mask(img.size(), CV_32FC1, cv::Scalar(0));
    cv::fillConvexPoly(mask, poly, cv::Scalar(strength), cv::LINE_AA, 4);
    const int k = 2 * (3 * ss_) + 1;
    cv::GaussianBlur(mask, mask, cv::Size(k, k), 0);
    cv::Mat keep;
    cv::subtract(cv::Scalar(1.0), mask, keep);
    cv::Mat keep3;
    cv::merge(std::vector<cv::Mat>{keep, keep, keep}, keep3);
    cv::multiply(img, keep3, img);
  });
}

void SceneCanvas::UprightFrustum(const Eigen::Vector3d& base, double r_bottom, double r_top,
                                 double height, const Rgb& outer, const Rgb& inner, bool open,
                                 double fill_height, const Rgb& fill) {
  Frustum(base, Eigen::Vector3d::UnitZ(), r_bottom, r_top, height, outer, inner);
  if (!open || fill_height <= 0) return;
  // Contents: a disc at the fill level, drawn just in front of the cup.
  double depth = 0;
  camera_.Project(base + Eigen::Vector3d(0, 0, height), nullptr, &depth);
  const double r_fill = r_bottom + (r_top - r_bottom) * std::min(1.0, fill_height / height);
  Push(depth - 1e-4, [=, this](cv::Mat& img) {
    std::vector<cv::Point> poly;
    for (int i = 0; i < 40; ++i) {
      const double a = 2 * kPi * i / 40;
      cv::Point p;
      if (ProjectCanvas(base + Eigen::Vector3d(0.92 * r_fill * std::cos(a),
                                               0.92 * r_fill * std::sin(a), fill_height),
                        &p, nullptr)) {
        poly.push_back(p);
      }
    }
    if (poly.size() >= 3) {
      cv::fillConvexPoly(img, poly, ToScalar(fill, light_.Shade({0, 0, 1})), cv::LINE_AA, 4);
    }
    // A few darker almonds so the fill has texture.
    for (int i = 0; i < 9; ++i) {
      const double a = 2.4 * i, rr = 0.6 * r_fill * std::sqrt((i + 0.5) / 9.0);
      cv::Point p;
      if (ProjectCanvas(base + Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), fill_height), &p,
                        nullptr)) {
        cv::circle(img, p, 2 * ss_ * 16 / 3, ToScalar(fill, 0.6), cv::FILLED, cv::LINE_AA, 4);
      }
    }
  });
}

void SceneCanvas::Frustum(const Eigen::Vector3d& base, const Eigen::Vector3d& axis_in,
                          double r_bottom, double r_top, double height, const Rgb& outer,
                          const Rgb& inner) {
  const Eigen::Vector3d axis = axis_in.normalized();
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  const Eigen::Vector3d top = base + height * axis;
  double depth = 0;
  if (!camera_.Project(base + 0.5 * height * axis, nullptr, &depth)) return;
  const Eigen::Vector3d eye = camera_.camera_from_world.inverse().translation();
  Push(depth, [=, this](cv::Mat& img) {
    constexpr int kN = 40;
    const double slope = (r_bottom - r_top) / height;
    // Outer side: front-facing quads only, shaded by their normal.
    for (int i = 0; i < kN; ++i) {
      const double a0 = 2 * kPi * i / kN, a1 = 2 * kPi * (i + 1) / kN, am = 0.5 * (a0 + a1);
      const Eigen::Vector3d d0 = std::cos(a0) * e1 + std::sin(a0) * e2;
      const Eigen::Vector3d d1 = std::cos(a1) * e1 + std::sin(a1) * e2;
      const Eigen::Vector3d dm = std::cos(am) * e1 + std::sin(am) * e2;
      const Eigen::Vector3d normal = (dm + slope * axis).normalized();
      const Eigen::Vector3d mid = base + 0.5 * height * axis + 0.5 * (r_bottom + r_top) * dm;
      if (normal.dot(eye - mid) <= 0) continue;
      cv::Point q[4];
      if (!ProjectCanvas(base + r_bottom * d0, &q[0], nullptr) ||
          !ProjectCanvas(base + r_bottom * d1, &q[1], nullptr) ||
          !ProjectCanvas(top + r_top * d1, &q[2], nullptr) ||
          !ProjectCanvas(top + r_top * d0, &q[3], nullptr)) {
        continue;
      }
      cv::fillConvexPoly(img, q, 4, ToScalar(outer, light_.Shade(normal)), cv::LINE_AA, 4);
    }
    // Mouth: if it faces the camera, the inside shows (darker, unlit).
    std::vector<cv::Point> rim;
    for (int i = 0; i < kN; ++i) {
      const double a = 2 * kPi * i / kN;
      cv::Point p;
      if (ProjectCanvas(top + r_top * (std::cos(a) * e1 + std::sin(a) * e2), &p, nullptr)) {
        rim.push_back(p);
      }
    }
    if (rim.size() < 3) return;
    if (axis.dot(eye - top) > 0) {
      cv::fillConvexPoly(img, rim, ToScalar(inner, light_.ambient + 0.2), cv::LINE_AA, 4);
      cv::polylines(img, rim, true, ToScalar(outer, 1.15), std::max(1, ss_), cv::LINE_AA, 4);
    } else if (axis.dot(eye - base) < 0) {
      // Bottom visible (cup tilted away): the base disc.
      std::vector<cv::Point> bottom;
      for (int i = 0; i < kN; ++i) {
        const double a = 2 * kPi * i / kN;
        cv::Point p;
        if (ProjectCanvas(base + r_bottom * (std::cos(a) * e1 + std::sin(a) * e2), &p, nullptr)) {
          bottom.push_back(p);
        }
      }
      if (bottom.size() >= 3) {
        cv::fillConvexPoly(img, bottom, ToScalar(outer, light_.Shade(-axis)), cv::LINE_AA, 4);
      }
    }
  });
}

void SceneCanvas::Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                          const Rgb& color) {
  double da = 0, db = 0;
  cv::Point2d pa, pb;
  if (!camera_.Project(a, &pa, &da) || !camera_.Project(b, &pb, &db)) return;
  const double depth = 0.5 * (da + db);
  const Eigen::Vector3d eye = camera_.camera_from_world.inverse().translation();
  // Normal facing the camera, perpendicular to the link: its shading sets
  // the tone; a highlight stripe offset towards the light gives the volume.
  Eigen::Vector3d dir = b - a;
  if (dir.norm() < 1e-9) dir = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d view = (eye - 0.5 * (a + b)).normalized();
  Eigen::Vector3d n = view - view.dot(dir.normalized()) * dir.normalized();
  if (n.norm() < 1e-9) n = view;
  n.normalize();
  const double base_shade = light_.Shade(n);
  Push(depth, [=, this](cv::Mat& img) {
    const double r_px = radius * camera_.fx * ss_ / depth;
    const cv::Point ca = ToCanvas(pa), cb = ToCanvas(pb);
    const int layers = 4;
    for (int l = 0; l < layers; ++l) {
      const double f = 1.0 - static_cast<double>(l) / layers;  // 1 .. 0.25 of the radius
      const double shade = base_shade * (0.7 + 0.45 * (1 - f));
      const int thick = std::max(1, static_cast<int>(std::lround(2 * r_px * f)));
      // cv::line has no sub-pixel thickness: draw at canvas resolution.
      cv::line(img, cv::Point(ca.x / 16, ca.y / 16), cv::Point(cb.x / 16, cb.y / 16),
               ToScalar(color, shade), thick, cv::LINE_AA);
    }
  });
}

cv::Mat SceneCanvas::Finish(double gain, double bias, double noise_sigma, uint64_t noise_seed) {
  std::stable_sort(items_.begin(), items_.end(),
                   [](const Item& x, const Item& y) { return x.depth > y.depth; });
  for (auto& it : items_) it.draw(canvas_);
  items_.clear();
  cv::Mat small;
  cv::resize(canvas_, small, cv::Size(camera_.width, camera_.height), 0, 0, cv::INTER_AREA);
  small = small * (255.0 * gain) + cv::Scalar::all(bias);
  if (noise_sigma > 0) {
    cv::Mat noise(small.size(), CV_32FC3);
    cv::RNG rng(noise_seed);
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(noise_sigma));
    small += noise;
  }
  cv::Mat out;
  small.convertTo(out, CV_8UC3);  // saturating
  return out;
}

}  // namespace hndp::trainer
