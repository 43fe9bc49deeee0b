// What an executed joint trajectory drew: FK of the pen tip and the arm
// against the board plane (contact model in pen_writing.h).
#include <algorithm>
#include <cmath>

#include "hndp/kinematics.h"
#include "hndp/trainer/writing/pen_writing.h"

namespace hndp::trainer::writing {
namespace {
constexpr double kFrame = 0.03;  // [m] board frame around the writing area
}  // namespace

PenTrace TracePen(const RobotModel& robot, const WritingBoard& board, const double* start_q,
                  const JointTrajectory& executed) {
  PenTrace trace;
  const Eigen::Vector3d u = board.U(), v = board.V(), n = board.N();
  const int states = executed.points() + 1;
  bool in_contact = false;
  Pose frames[LinkFrameCount(kMaxJoints)];
  for (int k = 0; k < states; ++k) {
    const double* q = k == 0 ? start_q : executed.point(k - 1);
    const double t = k * executed.period;
    if (!LinkFrames(robot, q, frames)) continue;  // non-finite: the caller's limit check says so
    const Pose& tool = frames[robot.dof + 2];
    const Eigen::Vector3d tip(tool.position[0], tool.position[1], tool.position[2]);
    const Eigen::Vector3d rel = tip - board.centre;
    const double d = rel.dot(n), pu = rel.dot(u), pv = rel.dot(v);
    if (d < trace.closest) trace.closest = d, trace.closest_time = t;
    const bool on_board = board.Inside(pu, pv);
    const bool on_frame = !on_board && std::abs(pu) <= board.width / 2 + kFrame &&
                          std::abs(pv) <= board.height / 2 + kFrame;
    const bool writing = d <= kContactDistance;
    if (writing && on_frame) {
      ++trace.off_board_samples;
      if (trace.off_board_time < 0) trace.off_board_time = t;
    }
    if (writing && on_board) {
      ++trace.contact_samples;
      if (!in_contact) trace.drawn.emplace_back();
      Stroke& s = trace.drawn.back();
      const Eigen::Vector2d p(pu, pv);
      if (!s.points.empty()) trace.ink_length += (p - s.points.back()).norm();
      s.points.push_back(p);
    }
    in_contact = writing && on_board;
    // The arm itself: joint origins from link 3 on, the flange and the
    // fingertip centre, wherever they face the board (with its frame).
    Eigen::Vector3d pts[kMaxJoints + 2];
    int m = 0;
    for (int i = 3; i <= robot.dof + 1; ++i)
      pts[m++] =
          Eigen::Vector3d(frames[i].position[0], frames[i].position[1], frames[i].position[2]);
    const Pose& f = frames[robot.dof + 1];
    pts[m++] = Eigen::Vector3d(f.position[0], f.position[1], f.position[2]) +
               kFingertipDepth * Eigen::Vector3d(f.rotation[2], f.rotation[5], f.rotation[8]);
    for (int i = 0; i < m; ++i) {
      const Eigen::Vector3d r = pts[i] - board.centre;
      if (std::abs(r.dot(u)) > board.width / 2 + kFrame ||
          std::abs(r.dot(v)) > board.height / 2 + kFrame)
        continue;
      const double dl = r.dot(n);
      if (dl < trace.deepest_link) trace.deepest_link = dl, trace.deepest_link_time = t;
    }
  }
  return trace;
}

}  // namespace hndp::trainer::writing
