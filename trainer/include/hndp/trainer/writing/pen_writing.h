// The writing task's physical set-up and its two halves that touch the robot:
// the expert (digit strokes -> pen-tip path on the board -> IK -> joints) and
// the pen trace (executed joints -> FK of the pen tip -> what got drawn).
//
// Board: a vertical whiteboard in front of the Panda. Board frame: centre `c`
// of the writing area, `u` to the writer's right (as seen from the robot),
// `v` up, `n` = u x v the outward normal pointing at the robot. With yaw 0
// the board is the plane x = c.x facing -x, u = -y, v = +z.
//
// Pen: a marker held across the Panda hand's fingers, pointing forward: tip
// 0.1034 m along the flange z (the fingertip centre) plus 0.10 m forward. The
// tool frame has z along the pen (into the board) and, at the home pose,
// x = +y, y = +z of the base — so at home the pen already faces the board
// squarely and writing needs no wrist reorientation.
//
// Contact model (the commanded joints are judged; a joint-impedance robot
// pressing on a board stops at its surface): signed distance of the commanded
// tip from the board plane d = (p - c) . n. The pen writes where
// d <= kContactDistance (felt-tip compliance) inside the board rectangle;
// d < -kMaxPressDepth means the arm pushes through the board (a collision).
#pragma once

#include "hndp/robot.h"
#include "hndp/trainer/min_jerk.h"
#include "hndp/trainer/task.h"
#include "hndp/trainer/writing/digit_strokes.h"

#include <Eigen/Geometry>

#include <vector>

namespace hndp::trainer::writing {

inline constexpr double kPenForward = 0.10;        // [m] tip ahead of the fingertip centre
inline constexpr double kFingertipDepth = 0.1034;  // [m] Panda hand TCP along flange z
inline constexpr double kContactDistance = 0.001;  // [m] writes when d <= this
inline constexpr double kMaxPressDepth = 0.020;    // [m] d below -this: pushes through the board

struct WritingBoard {
  Eigen::Vector3d centre{0.50, 0.0, 0.45};  // [m] centre of the writing area, base frame
  double yaw = 0;                           // [rad] about z; 0: facing -x
  double width = 0.60, height = 0.45;       // [m] writable area (u, v extents)

  // Board ObjectPose convention (Region::object / Scene::object): x, y, z of
  // the centre and yaw.
  static WritingBoard FromPose(const ObjectPose& pose);
  ObjectPose Pose() const;

  Eigen::Vector3d U() const;  // writer's right
  Eigen::Vector3d V() const;  // up
  Eigen::Vector3d N() const;  // outward normal (toward the robot)
  // Board coordinates (u, v) [m] and distance d along N -> base frame point.
  Eigen::Vector3d Point(double u, double v, double d = 0) const;
  // Pen orientation for writing: tool z = -N, tool y = V.
  Eigen::Quaterniond PenOrientation() const;
  bool Inside(double u, double v) const;
};

// The Panda with the pen as its tool (RobotModel::tool = flange -> pen tip).
RobotModel PenRobot();

// How the expert writes: digit size and placement on the board, speeds.
struct WritingStyle {
  double digit_height = 0.18;        // [m] the template's unit box side
  Eigen::Vector2d offset{0.0, 0.0};  // [m] box centre relative to the board centre (u, v)
  double press_depth = 0.004;        // [m] pen-down tip 4 mm behind the board surface
  double lift = 0.025;               // [m] pen-up clearance off the board
  double approach_time = 1.0;        // [s] home -> above the first stroke
  double pen_time = 0.40;            // [s] each pen-down / pen-up
  double travel_time = 0.45;         // [s] minimum pen-up move between strokes
  double retreat_time = 0.60;        // [s] final lift to `retreat` off the board
  double retreat = 0.06;             // [m]
  double mean_speed = 0.15;          // [m/s] pen-down, per section between stops
  double min_section_time = 0.25;    // [s]
};

// The expert's pen-tip path for `strokes` (unit box, as DigitTemplate) at
// kControlPeriod, kDemoPoints samples, starting from `start` (the home tool
// pose): approach, then per stroke pen down / trace each section with a
// minimum-jerk profile along its arc length / pen up / travel, then retreat
// and hold. Pen-down sections are slowed uniformly if the digit would not fit
// in the 7 s. Throws std::runtime_error if it cannot fit at all.
std::vector<CartesianSample> WritingPath(const WritingBoard& board, const DigitStrokes& strokes,
                                         const CartesianSample& start,
                                         const WritingStyle& style = {});

// The expert demo: WritingPath tracked by IK (trainer/ik.h) from start_q.
JointTrajectory WritingDemo(const RobotModel& pen_robot, const WritingBoard& board,
                            const DigitStrokes& strokes, const double* start_q,
                            const WritingStyle& style = {});

// What an executed trajectory did at the board.
struct PenTrace {
  DigitStrokes drawn;       // pen-down runs in board (u, v) [m], v up
  double ink_length = 0;    // [m] total drawn length
  double closest = 1e9;     // [m] smallest d over the motion (negative: pressed)
  double closest_time = 0;  // [s]
  int contact_samples = 0;
  int off_board_samples = 0;     // at writing depth outside the board rectangle
  double off_board_time = -1;    // [s] first such sample, -1 if none
  double deepest_link = 1e9;     // [m] smallest d of the arm's link origins and flange
  double deepest_link_time = 0;  // [s]
};

// FK of the pen tip for the start state (t = 0) and every point of
// `executed` (point k at (k+1)*period).
PenTrace TracePen(const RobotModel& pen_robot, const WritingBoard& board, const double* start_q,
                  const JointTrajectory& executed);

}  // namespace hndp::trainer::writing
