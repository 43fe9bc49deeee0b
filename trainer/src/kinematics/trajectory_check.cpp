#include "hndp/trainer/trajectory_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hndp::trainer {

namespace {

struct Worst {
  double ratio = 0, value = 0, limit = 0, t = 0;
};

std::string Line(int joint, const char* what, const char* unit, const Worst& w) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "j%d %s %.3f %s at t=%.2f s exceeds %.3f", joint + 1, what,
                w.value, unit, w.t, w.limit);
  return buf;
}

}  // namespace

LimitCheck CheckJointLimits(const RobotModel& robot, const double* start_q,
                            const JointTrajectory& traj) {
  LimitCheck r;
  const int n = robot.dof;
  if (traj.dof != n || traj.points() < 1 ||
      traj.q.size() != static_cast<size_t>(traj.points()) * n) {
    r.ok = r.path_ok = false;
    r.violations.push_back("trajectory has " + std::to_string(traj.dof) + " joints and " +
                           std::to_string(traj.q.size()) + " values, expected " +
                           std::to_string(n) + " joints");
    return r;
  }
  if (!(traj.period > 0)) {
    r.ok = r.path_ok = false;
    r.violations.push_back("trajectory period must be > 0");
    return r;
  }
  for (size_t i = 0; i < traj.q.size(); ++i) {
    if (!std::isfinite(traj.q[i])) {
      r.ok = r.path_ok = false;
      r.violations.push_back("point " + std::to_string(i / n) + " j" + std::to_string(i % n + 1) +
                             " is not finite");
      return r;
    }
  }
  const int points = traj.points();
  const double dt = traj.period;
  constexpr int kPad = 3;
  const int total = points + 2 * kPad;
  // Padded position sequence: index s, time (s - kPad + 1) * dt for the trajectory part.
  auto at = [&](int s, int j) {
    if (s < kPad) return start_q[j];
    if (s >= kPad + points) return traj.point(points - 1)[j];
    return traj.point(s - kPad)[j];
  };
  struct Candidate {
    double ratio;
    std::string text;
  };
  std::vector<Candidate> found;
  for (int j = 0; j < n; ++j) {
    const JointLimits& l = robot.limits[j];
    Worst wp, wv, wa, wj;
    for (int s = 0; s < total; ++s) {
      const double t = (s - kPad + 1) * dt;
      const double q = at(s, j);
      const double half = 0.5 * (l.q_max - l.q_min), mid = 0.5 * (l.q_max + l.q_min);
      const double pr = std::abs(q - mid) / half;
      if (pr > wp.ratio) wp = {pr, q, q < mid ? l.q_min : l.q_max, t};
      if (s >= 1) {
        const double v = (at(s, j) - at(s - 1, j)) / dt;
        if (std::abs(v) / l.v_max > wv.ratio) wv = {std::abs(v) / l.v_max, v, l.v_max, t};
      }
      if (s >= 2) {
        const double a = (at(s, j) - 2 * at(s - 1, j) + at(s - 2, j)) / (dt * dt);
        if (std::abs(a) / l.a_max > wa.ratio) wa = {std::abs(a) / l.a_max, a, l.a_max, t};
      }
      if (s >= 3) {
        const double jk =
            (at(s, j) - 3 * at(s - 1, j) + 3 * at(s - 2, j) - at(s - 3, j)) / (dt * dt * dt);
        if (std::abs(jk) / l.j_max > wj.ratio) wj = {std::abs(jk) / l.j_max, jk, l.j_max, t};
      }
    }
    r.position_ratio = std::max(r.position_ratio, wp.ratio);
    r.velocity_ratio = std::max(r.velocity_ratio, wv.ratio);
    r.acceleration_ratio = std::max(r.acceleration_ratio, wa.ratio);
    r.jerk_ratio = std::max(r.jerk_ratio, wj.ratio);
    if (wp.ratio > 1) {
      r.path_ok = false;
      char buf[160];
      std::snprintf(buf, sizeof buf, "j%d position %.4f rad at t=%.2f s is outside [%.4f, %.4f]",
                    j + 1, wp.value, wp.t, l.q_min, l.q_max);
      found.push_back({wp.ratio, buf});
    }
    if (wv.ratio > 1 || wa.ratio > 1 || wj.ratio > 1) r.rates_ok = false;
    if (wv.ratio > 1) found.push_back({wv.ratio, Line(j, "velocity", "rad/s", wv)});
    if (wa.ratio > 1) found.push_back({wa.ratio, Line(j, "acceleration", "rad/s^2", wa)});
    if (wj.ratio > 1) found.push_back({wj.ratio, Line(j, "jerk", "rad/s^3", wj)});
    if (points >= 2) {
      r.final_speed = std::max(
          r.final_speed, std::abs(traj.point(points - 1)[j] - traj.point(points - 2)[j]) / dt);
    }
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const Candidate& a, const Candidate& b) { return a.ratio > b.ratio; });
  for (auto& c : found) r.violations.push_back(std::move(c.text));
  r.ok = r.violations.empty();
  return r;
}

bool PassesJointLimits(const RobotModel& robot, const double* start_q,
                       const JointTrajectory& trajectory, bool check_rates, Verdict* v) {
  const LimitCheck limits = CheckJointLimits(robot, start_q, trajectory);
  v->metrics.emplace_back("velocity_ratio", limits.velocity_ratio);
  v->metrics.emplace_back("acceleration_ratio", limits.acceleration_ratio);
  v->metrics.emplace_back("jerk_ratio", limits.jerk_ratio);
  v->metrics.emplace_back("rate_limits_ok", limits.rates_ok ? 1 : 0);
  if (limits.ok || (!check_rates && limits.path_ok)) return true;
  v->reasons.push_back("rejected by the joint-limit check: " + limits.violations.front());
  return false;
}

}  // namespace hndp::trainer
