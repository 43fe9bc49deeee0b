// The pre-streaming limit check (see safety.h for the exact sequence checked).
#include "hndp/safety.h"

#include <cmath>
#include <cstdio>

namespace hndp {

const char* ViolationKindName(ViolationKind kind) noexcept {
  switch (kind) {
    case ViolationKind::kNonFinite:
      return "non-finite position";
    case ViolationKind::kPositionBelowMin:
      return "position below q_min";
    case ViolationKind::kPositionAboveMax:
      return "position above q_max";
    case ViolationKind::kVelocity:
      return "velocity";
    case ViolationKind::kAcceleration:
      return "acceleration";
    case ViolationKind::kJerk:
      return "jerk";
    case ViolationKind::kStartJump:
      return "start jump";
    case ViolationKind::kStartNotAtRest:
      return "start not at rest";
    case ViolationKind::kEndNotAtRest:
      return "end not at rest";
  }
  return "?";
}

namespace {

void Add(SafetyReport* r, ViolationKind kind, int joint, int point, double value, double limit,
         int derivative = 0) {
  r->safe = false;
  if (r->reported < SafetyReport::kMaxReported)
    r->violations[r->reported++] = Violation{kind, joint, point, value, limit, derivative};
  ++r->violation_count;
}

// Extra held points after the last one: enough for the jerk of the stop to settle.
constexpr int kHold = 3;

}  // namespace

bool CheckTrajectory(const RobotModel& robot, const TrajectoryView& traj, const double* q0,
                     const double* dq0, const SafetyOptions& options,
                     SafetyReport* report) noexcept {
  if (report == nullptr) return false;
  *report = SafetyReport{};
  const int dof = traj.dof, T = traj.points;
  const double dt = traj.period;
  if (dof != robot.dof || dof < 1 || dof > kMaxJoints || T < 1 || traj.position == nullptr ||
      q0 == nullptr || !(dt > 0) || !std::isfinite(dt)) {
    Add(report, ViolationKind::kNonFinite, 0, 0, 0, 0);  // malformed input: never safe
    return false;
  }
  const double scale = options.limit_scale > 0 ? options.limit_scale : 1.0;

  // Start state: at rest unless a measured velocity is given (then the history
  // before t = 0 moves at that velocity, so the first acceleration is honest).
  double prev_q[kMaxJoints], prev_v[kMaxJoints], prev_a[kMaxJoints];
  for (int d = 0; d < dof; ++d) {
    const double v0 = dq0 ? dq0[d] : 0.0;
    if (!std::isfinite(q0[d]) || !std::isfinite(v0)) {
      Add(report, ViolationKind::kNonFinite, d, 0, q0[d], 0);
      continue;
    }
    if (options.require_start_at_rest && std::fabs(v0) > options.rest_velocity)
      Add(report, ViolationKind::kStartNotAtRest, d, 0, v0, options.rest_velocity);
    prev_q[d] = q0[d];
    prev_v[d] = v0;
    prev_a[d] = 0;
  }
  if (!report->safe && report->violations[0].kind == ViolationKind::kNonFinite) return false;

  // Points 0..T-1 of the trajectory, then kHold copies of the last (the stop).
  const int checked = T + (options.require_end_at_rest ? kHold : 0);
  for (int p = 0; p < checked; ++p) {
    const float* row = traj.position + size_t(p < T ? p : T - 1) * size_t(dof);
    for (int d = 0; d < dof; ++d) {
      const JointLimits& lim = robot.limits[d];
      const double q = row[d];
      if (!std::isfinite(q)) {
        if (p < T) Add(report, ViolationKind::kNonFinite, d, p, q, 0);
        // Keep the previous state so one bad value is reported once, not as
        // velocity/acceleration/jerk as well.
        continue;
      }
      if (p < T && q < lim.q_min) Add(report, ViolationKind::kPositionBelowMin, d, p, q, lim.q_min);
      if (p < T && q > lim.q_max) Add(report, ViolationKind::kPositionAboveMax, d, p, q, lim.q_max);
      const double v = (q - prev_q[d]) / dt;
      const double a = (v - prev_v[d]) / dt;
      const double j = (a - prev_a[d]) / dt;
      report->peak_velocity[d] = std::fmax(report->peak_velocity[d], std::fabs(v));
      report->peak_acceleration[d] = std::fmax(report->peak_acceleration[d], std::fabs(a));
      report->peak_jerk[d] = std::fmax(report->peak_jerk[d], std::fabs(j));
      const double vmax = lim.v_max * scale, amax = lim.a_max * scale, jmax = lim.j_max * scale;
      const bool start = p == 0, end = p >= T;
      auto kind = [&](ViolationKind k) {
        return start ? ViolationKind::kStartJump : end ? ViolationKind::kEndNotAtRest : k;
      };
      if (std::fabs(v) > vmax) Add(report, kind(ViolationKind::kVelocity), d, p, v, vmax, 1);
      if (options.check_acceleration && std::fabs(a) > amax)
        Add(report, kind(ViolationKind::kAcceleration), d, p, a, amax, 2);
      if (options.check_jerk && std::fabs(j) > jmax)
        Add(report, kind(ViolationKind::kJerk), d, p, j, jmax, 3);
      prev_q[d] = q;
      prev_v[d] = v;
      prev_a[d] = a;
    }
  }
  return report->safe;
}

int FormatViolation(const Violation& v, const char* joint_name, char* buffer,
                    int capacity) noexcept {
  if (joint_name == nullptr) joint_name = "";
  static const char* const kUnits[] = {"rad", "rad/s", "rad/s^2", "rad/s^3"};
  static const char* const kQuantities[] = {"position", "velocity", "acceleration", "jerk"};
  const int deriv = v.derivative >= 0 && v.derivative <= 3 ? v.derivative : 0;
  const char* unit = v.kind == ViolationKind::kStartNotAtRest ? "rad/s" : kUnits[deriv];
  if (v.kind == ViolationKind::kNonFinite)
    return std::snprintf(buffer, size_t(capacity), "joint %d (%s) point %d: non-finite position",
                         v.joint, joint_name, v.point);
  if (v.kind == ViolationKind::kStartJump || v.kind == ViolationKind::kEndNotAtRest)
    return std::snprintf(buffer, size_t(capacity), "joint %d (%s) point %d: %s: %s %g > %g %s",
                         v.joint, joint_name, v.point, ViolationKindName(v.kind),
                         kQuantities[deriv], v.value, v.limit, unit);
  const char* cmp = v.kind == ViolationKind::kPositionBelowMin ? "<" : ">";
  if (v.kind == ViolationKind::kStartNotAtRest) cmp = ">";
  return std::snprintf(buffer, size_t(capacity), "joint %d (%s) point %d: %s %g %s %g %s", v.joint,
                       joint_name, v.point, ViolationKindName(v.kind), v.value, cmp, v.limit, unit);
}

}  // namespace hndp
