// The safety check every trajectory passes before it may be streamed.
//
// What is checked is what the drives will see: the measured state at t = 0,
// then point j at t = j * period (j = 1..T), then the last point held. The
// robot is taken to be at rest before t = 0 (libfranka refuses motions that do
// not start at rest) and after the end. Velocity, acceleration and jerk are
// backward finite differences at the control period of that sequence:
//   v_j = (s_j - s_{j-1}) / dt,  a_j = (v_j - v_{j-1}) / dt,  jerk_j = (a_j - a_{j-1}) / dt.
// Checked per joint: all finite; q_min <= q <= q_max; |v| <= v_max, |a| <= a_max,
// |jerk| <= j_max. A limit exceeded in the transition from the measured state
// to point 1 is reported as kStartJump; one exceeded while stopping after the
// last point as kEndNotAtRest. SafetyOptions turns the rest, acceleration and
// jerk checks off for plan chunks (PlanChunkSafetyOptions). Allocation-free,
// noexcept. C++17.
#ifndef HNDP_SAFETY_H_
#define HNDP_SAFETY_H_

#include "hndp/robot.h"
#include "hndp/trajectory.h"

namespace hndp {

enum class ViolationKind : int {
  kNonFinite = 0,  // NaN/Inf position
  kPositionBelowMin = 1,
  kPositionAboveMax = 2,
  kVelocity = 3,
  kAcceleration = 4,
  kJerk = 5,
  kStartJump = 6,       // first point not reachable from the measured state within limits
  kStartNotAtRest = 7,  // measured velocity over SafetyOptions::rest_velocity
  kEndNotAtRest = 8,    // stopping at the last point exceeds acceleration/jerk limits
};
const char* ViolationKindName(ViolationKind kind) noexcept;  // "velocity", ...

struct Violation {
  ViolationKind kind = ViolationKind::kNonFinite;
  int joint = 0;       // 0-based
  int point = 0;       // 0-based trajectory point (T..T+2: the stop after the end)
  double value = 0;    // offending value (rad, rad/s, rad/s^2, rad/s^3)
  double limit = 0;    // the limit it exceeded
  int derivative = 0;  // 0 position, 1 velocity, 2 acceleration, 3 jerk
};

struct SafetyOptions {
  bool require_start_at_rest = true;
  double rest_velocity = 1e-3;  // [rad/s] |measured dq| that still counts as at rest
  // Scale applied to v/a/j limits (e.g. 0.9 to keep a margin); positions are never scaled.
  double limit_scale = 1.0;
  // Check the stop after the last point (kEndNotAtRest); off for a plan chunk
  // that the next chunk continues.
  bool require_end_at_rest = true;
  // Check the acceleration and jerk limits (finiteness, positions and
  // velocities are always checked).
  bool check_acceleration = true;
  bool check_jerk = true;
};

// The checks for one plan chunk of a continuing motion (Policy::InferState,
// docs/RUNTIME.md "Plan chunks"): finite, within the position limits, within
// the velocity limits from the measured state on; the motion does not start
// or end at rest, and acceleration and jerk are left to the layer that
// interpolates the set-points at its own rate.
inline SafetyOptions PlanChunkSafetyOptions() noexcept {
  SafetyOptions o;
  o.require_start_at_rest = false;
  o.require_end_at_rest = false;
  o.check_acceleration = false;
  o.check_jerk = false;
  return o;
}

struct SafetyReport {
  static constexpr int kMaxReported = 32;
  bool safe = true;
  int violation_count = 0;  // all violations found
  int reported = 0;         // the first min(count, kMaxReported), in (point, joint) order
  Violation violations[kMaxReported];
  // Per joint, the largest |value| seen over the whole checked sequence.
  double peak_velocity[kMaxJoints] = {};
  double peak_acceleration[kMaxJoints] = {};
  double peak_jerk[kMaxJoints] = {};
};

// Checks `trajectory` (positions; period > 0) starting from the measured
// state q0 (dof values) and dq0 (nullable: at rest). Returns report->safe.
bool CheckTrajectory(const RobotModel& robot, const TrajectoryView& trajectory, const double* q0,
                     const double* dq0, const SafetyOptions& options,
                     SafetyReport* report) noexcept;

// One line per violation: "joint 2 (j3) point 17: velocity 2.41 > 2.175 rad/s".
// Writes at most `capacity` bytes (always NUL-terminated); returns bytes needed.
int FormatViolation(const Violation& v, const char* joint_name, char* buffer,
                    int capacity) noexcept;

}  // namespace hndp

#endif  // HNDP_SAFETY_H_
