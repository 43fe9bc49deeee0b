#include "hndp/trainer/ik.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hndp/io/error.h"
#include "hndp/kinematics.h"

namespace hndp::trainer {

Eigen::Isometry3d ToEigen(const Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = pose.rotation[r * 3 + c];
    t.translation()[r] = pose.position[r];
  }
  return t;
}

Pose FromEigen(const Eigen::Isometry3d& t) {
  Pose p;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.rotation[r * 3 + c] = t.linear()(r, c);
    p.position[r] = t.translation()[r];
  }
  return p;
}

namespace {

// Pose error as a 6-vector: position [m] and rotation vector [rad], base frame.
Eigen::Matrix<double, 6, 1> PoseError(const Eigen::Isometry3d& target,
                                      const Eigen::Isometry3d& current) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

// Secondary task: toward the rest posture, pushed harder near the limits
// (gradient of sum ((q - q_rest)/range)^2 plus a barrier on the margin).
Eigen::VectorXd Secondary(const Eigen::VectorXd& x, const Eigen::VectorXd& q_rest,
                          const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                          const Eigen::VectorXd& range) {
  Eigen::VectorXd secondary(x.size());
  for (int i = 0; i < x.size(); ++i) {
    const double to_rest = (q_rest[i] - x[i]) / (range[i] * range[i]);
    const double d_lo = std::max(x[i] - lo[i], 1e-3), d_hi = std::max(hi[i] - x[i], 1e-3);
    secondary[i] = to_rest + 0.002 * (1.0 / (d_lo * d_lo) - 1.0 / (d_hi * d_hi));
  }
  return secondary;
}

// Exact null-space projector I - J^+ J (undamped pseudo-inverse): the
// secondary task never disturbs the pose, so the iteration converges onto it.
Eigen::MatrixXd NullSpaceProjector(
    const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>& jac) {
  const auto n = jac.cols();
  const Eigen::MatrixXd pinv0 =
      jac.transpose() * (jac * jac.transpose()).ldlt().solve(Eigen::MatrixXd::Identity(6, 6));
  return Eigen::MatrixXd::Identity(n, n) - pinv0 * jac;
}

void Bounds(const RobotModel& robot, double margin, Eigen::VectorXd* lo, Eigen::VectorXd* hi,
            Eigen::VectorXd* range) {
  const int n = robot.dof;
  lo->resize(n), hi->resize(n), range->resize(n);
  for (int i = 0; i < n; ++i) {
    (*lo)[i] = robot.limits[i].q_min + margin;
    (*hi)[i] = robot.limits[i].q_max - margin;
    (*range)[i] = robot.limits[i].q_max - robot.limits[i].q_min;
  }
}

}  // namespace

bool SolveIk(const RobotModel& robot, const Eigen::Isometry3d& target, const double* seed,
             const double* rest, double* q, const IkOptions& o) {
  const int n = robot.dof;
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(seed, n);
  const Eigen::VectorXd q_rest = rest ? Eigen::Map<const Eigen::VectorXd>(rest, n) : x;
  Eigen::VectorXd lo, hi, range;
  Bounds(robot, o.limit_margin, &lo, &hi, &range);
  x = x.cwiseMax(lo).cwiseMin(hi);
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> jac(6, n);
  bool converged = false;
  for (int it = 0; it < o.max_iterations; ++it) {
    Pose tool;
    ToolJacobian(robot, x.data(), jac.data(), &tool);
    const Eigen::Matrix<double, 6, 1> e = PoseError(target, ToEigen(tool));
    converged =
        e.head<3>().norm() < o.position_tolerance && e.tail<3>().norm() < o.orientation_tolerance;
    if (converged) break;
    const Eigen::MatrixXd jjt =
        jac * jac.transpose() + o.damping * o.damping * Eigen::MatrixXd::Identity(6, 6);
    const Eigen::MatrixXd pinv =
        jac.transpose() * jjt.ldlt().solve(Eigen::MatrixXd::Identity(6, 6));
    Eigen::VectorXd dx = pinv * e;
    if (o.null_space_gain > 0) {
      dx += NullSpaceProjector(jac) * (o.null_space_gain * Secondary(x, q_rest, lo, hi, range));
    }
    const double biggest = dx.cwiseAbs().maxCoeff();
    if (biggest > o.max_step) dx *= o.max_step / biggest;
    x = (x + dx).cwiseMax(lo).cwiseMin(hi);
  }
  std::copy(x.data(), x.data() + n, q);
  return converged;
}

JointTrajectory TrackCartesianPath(const RobotModel& robot, const double* start_q,
                                   const std::vector<CartesianSample>& path, double period,
                                   const IkOptions& options) {
  JointTrajectory out;
  out.dof = robot.dof;
  out.period = period;
  out.q.resize(path.size() * robot.dof);
  const int n = robot.dof;
  Eigen::VectorXd lo, hi, range;
  Bounds(robot, options.limit_margin, &lo, &hi, &range);
  const Eigen::VectorXd q_rest = Eigen::Map<const Eigen::VectorXd>(start_q, n);
  // The self-motion of each control period is a fixed number of null-space
  // steps taken from the previous solution, followed by a pose-only solve:
  // it must not depend on how many iterations the pose needed (one extra
  // iteration was one extra null-space step, a velocity kick of
  // gain*secondary/period along the redundancy that broke the Panda's
  // acceleration limit). The step is rate-limited per period, so the
  // null-space velocity stays bounded even on the limit barrier.
  IkOptions pose_only = options;
  pose_only.null_space_gain = 0;
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> jac(6, n);
  Eigen::VectorXd x = q_rest.cwiseMax(lo).cwiseMin(hi);
  Pose start_pose;
  ForwardKinematics(robot, start_q, &start_pose);
  const Eigen::Isometry3d start_tool = ToEigen(start_pose);
  Eigen::Vector3d prev_position = start_tool.translation();
  Eigen::Quaterniond prev_orientation(start_tool.linear());
  for (size_t k = 0; k < path.size(); ++k) {
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = path[k].orientation.toRotationMatrix();
    target.translation() = path[k].position;
    double* q = out.point(static_cast<int>(k));
    // Rest = start posture: the experts stay close to the demonstrated arm
    // configuration instead of drifting along the self-motion manifold.
    // Self-motion only while the tool moves, faded in and out with the path
    // speed: the min-jerk segments start and end at rest, so does the
    // redundancy, and a held pose holds the joints exactly.
    const double path_speed =
        ((path[k].position - prev_position).norm() +
         options.null_space_length * path[k].orientation.angularDistance(prev_orientation)) /
        period;
    prev_position = path[k].position;
    prev_orientation = path[k].orientation;
    const double fade = path_speed / (path_speed + options.null_space_reference_speed);
    Eigen::VectorXd seed = x;
    for (int s = 0; s < options.null_space_steps && fade > 0; ++s) {
      ToolJacobian(robot, seed.data(), jac.data(), nullptr);
      Eigen::VectorXd dn = NullSpaceProjector(jac) * (fade * options.null_space_gain *
                                                      Secondary(seed, q_rest, lo, hi, range));
      const double limit = fade * options.max_null_space_speed * period / options.null_space_steps;
      const double biggest = dn.cwiseAbs().maxCoeff();
      if (biggest > limit) dn *= limit / biggest;
      seed = (seed + dn).cwiseMax(lo).cwiseMin(hi);
    }
    if (!SolveIk(robot, target, seed.data(), nullptr, q, pose_only)) {
      Pose tool;
      ForwardKinematics(robot, q, &tool);
      std::ostringstream msg;
      msg << "IK failed at sample " << k << " (t=" << (k + 1) * period << " s): target ("
          << target.translation().transpose() << "), reached (" << tool.position[0] << " "
          << tool.position[1] << " " << tool.position[2] << ") with q = (";
      for (int j = 0; j < robot.dof; ++j) msg << (j ? " " : "") << q[j];
      msg << ")";
      throw hndp::Error(msg.str());
    }
    x = Eigen::Map<const Eigen::VectorXd>(q, n);
  }
  return out;
}

}  // namespace hndp::trainer
