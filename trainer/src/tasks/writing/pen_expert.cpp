// The writing expert: a pen-tip path on the board from digit strokes, timed
// segment by segment with minimum-jerk profiles (each segment starts and ends
// at rest, so the pen stops at corners, before lifting and after landing),
// then tracked by damped-least-squares IK.
#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "hndp/io/error.h"
#include "hndp/kinematics.h"
#include "hndp/trainer/ik.h"
#include "hndp/trainer/writing/pen_writing.h"

namespace hndp::trainer::writing {
namespace {

// One timed piece of the path: position as a function of the normalised
// progress s in [0, 1] (s follows the minimum-jerk profile in time).
struct Segment {
  double duration;
  std::function<Eigen::Vector3d(double)> at;
  bool reorient = false;  // approach: slerp from the start orientation
};

Segment Straight(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double duration) {
  return {duration, [a, b](double s) { return Eigen::Vector3d(a + s * (b - a)); }};
}

// A polyline traced at arc length s * total.
Segment Trace(std::vector<Eigen::Vector3d> pts, double duration) {
  std::vector<double> arc(pts.size(), 0.0);
  for (size_t i = 1; i < pts.size(); ++i) arc[i] = arc[i - 1] + (pts[i] - pts[i - 1]).norm();
  return {duration, [pts = std::move(pts), arc = std::move(arc)](double s) {
            const double target = s * arc.back();
            const size_t i = std::upper_bound(arc.begin(), arc.end(), target) - arc.begin();
            if (i == 0) return pts.front();
            if (i >= pts.size()) return pts.back();
            const double len = arc[i] - arc[i - 1];
            const double f = len > 0 ? (target - arc[i - 1]) / len : 0.0;
            return Eigen::Vector3d(pts[i - 1] + f * (pts[i] - pts[i - 1]));
          }};
}

double Length(const std::vector<Eigen::Vector3d>& pts) {
  double l = 0;
  for (size_t i = 1; i < pts.size(); ++i) l += (pts[i] - pts[i - 1]).norm();
  return l;
}

}  // namespace

std::vector<CartesianSample> WritingPath(const WritingBoard& board, const DigitStrokes& strokes,
                                         const CartesianSample& start, const WritingStyle& st) {
  if (strokes.empty()) throw hndp::Error("writing expert: no strokes to write");
  // Unit box -> board (u, v): box centre at st.offset, side st.digit_height.
  const auto on_board = [&](const Eigen::Vector2d& p, double d) {
    const Eigen::Vector2d uv = st.offset + (p - Eigen::Vector2d(0.5, 0.5)) * st.digit_height;
    return board.Point(uv.x(), uv.y(), d);
  };
  const double down = -st.press_depth;

  // Pen-down sections (split at the stops) in board coordinates.
  std::vector<std::vector<std::vector<Eigen::Vector3d>>> sections(strokes.size());
  double wanted = 0;
  for (size_t k = 0; k < strokes.size(); ++k) {
    const Stroke& s = strokes[k];
    if (s.points.empty()) throw hndp::Error("writing expert: empty stroke");
    std::vector<size_t> cuts = s.stops;
    cuts.push_back(s.points.size() - 1);
    size_t from = 0;
    for (size_t cut : cuts) {
      std::vector<Eigen::Vector3d> pts;
      for (size_t i = from; i <= cut; ++i) pts.push_back(on_board(s.points[i], down));
      sections[k].push_back(std::move(pts));
      from = cut;
    }
    for (const auto& pts : sections[k])
      wanted += std::max(st.min_section_time, Length(pts) / st.mean_speed);
  }

  // Fixed-time pieces; travel between strokes takes longer for longer hops.
  std::vector<double> travel(strokes.size(), 0.0);
  double fixed = st.approach_time + st.retreat_time;
  for (size_t k = 0; k < strokes.size(); ++k) {
    fixed += k + 1 < strokes.size() ? 2 * st.pen_time : st.pen_time;
    if (k + 1 < strokes.size()) {
      const double hop =
          (on_board(strokes[k + 1].points.front(), 0) - on_board(strokes[k].points.back(), 0))
              .norm();
      travel[k] = std::max(st.travel_time, 1.875 * hop / 0.30);  // peak 0.30 m/s
      fixed += travel[k];
    }
  }
  const double total = kDemoPoints * kControlPeriod - 0.1;  // keep 0.1 s at rest at the end
  double speedup = 1.0;
  if (fixed + wanted > total) {
    if (fixed >= total - 0.5)
      throw hndp::Error("writing expert: pen lifts and travel alone exceed 7 s");
    speedup = wanted / (total - fixed);
  }

  std::vector<Segment> segs;
  const Eigen::Vector3d first = on_board(strokes.front().points.front(), st.lift);
  segs.push_back(Straight(start.position, first, st.approach_time));
  segs.back().reorient = true;
  for (size_t k = 0; k < strokes.size(); ++k) {
    const Eigen::Vector3d s0 = on_board(strokes[k].points.front(), st.lift);
    segs.push_back(Straight(s0, on_board(strokes[k].points.front(), down), st.pen_time));
    for (auto& pts : sections[k]) {
      const double t = std::max(st.min_section_time, Length(pts) / st.mean_speed) / speedup;
      segs.push_back(Trace(std::move(pts), t));
    }
    const Eigen::Vector3d end_down = on_board(strokes[k].points.back(), down);
    if (k + 1 < strokes.size()) {
      const Eigen::Vector3d end_up = on_board(strokes[k].points.back(), st.lift);
      segs.push_back(Straight(end_down, end_up, st.pen_time));
      segs.push_back(Straight(end_up, on_board(strokes[k + 1].points.front(), st.lift), travel[k]));
    } else {
      segs.push_back(
          Straight(end_down, on_board(strokes[k].points.back(), st.retreat), st.retreat_time));
    }
  }

  const Eigen::Quaterniond pen = board.PenOrientation();
  Eigen::Quaterniond from = start.orientation.normalized();
  if (from.dot(pen) < 0) from.coeffs() = -from.coeffs();
  std::vector<CartesianSample> out;
  out.reserve(kDemoPoints);
  size_t seg = 0;
  double t0 = 0;
  for (int k = 0; k < kDemoPoints; ++k) {
    const double t = (k + 1) * kControlPeriod;
    while (seg < segs.size() && t > t0 + segs[seg].duration + 1e-9) t0 += segs[seg++].duration;
    if (seg >= segs.size()) {
      out.push_back(out.back());
      continue;
    }
    const double s = MinJerk((t - t0) / segs[seg].duration);
    out.push_back({segs[seg].at(s), segs[seg].reorient ? from.slerp(s, pen) : pen});
  }
  return out;
}

JointTrajectory WritingDemo(const RobotModel& pen_robot, const WritingBoard& board,
                            const DigitStrokes& strokes, const double* start_q,
                            const WritingStyle& style) {
  Pose home;
  ForwardKinematics(pen_robot, start_q, &home);
  const Eigen::Isometry3d h = ToEigen(home);
  const CartesianSample start{h.translation(), Eigen::Quaterniond(h.linear())};
  const std::vector<CartesianSample> path = WritingPath(board, strokes, start, style);
  JointTrajectory demo = TrackCartesianPath(pen_robot, start_q, path, kControlPeriod);
  // Once the pen has retreated the target no longer changes: hold the joints
  // exactly, so IK null-space drift cannot keep the arm creeping (libfranka
  // and the runtime require the motion to end at rest).
  int settled = static_cast<int>(path.size()) - 1;
  while (settled > 0 && (path[settled - 1].position - path.back().position).norm() < 1e-12 &&
         path[settled - 1].orientation.isApprox(path.back().orientation, 1e-12))
    --settled;
  for (int k = settled + 1; k < demo.points(); ++k)
    std::copy(demo.point(settled), demo.point(settled) + demo.dof, demo.point(k));
  return demo;
}

}  // namespace hndp::trainer::writing
