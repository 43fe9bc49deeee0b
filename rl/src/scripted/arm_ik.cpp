#include "hndp/rl/arm_ik.h"

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

namespace hndp::rl {
namespace {

constexpr int kIterations = 200;
constexpr double kDamping = 0.02;      // lambda of the damped least squares
constexpr double kMaxStep = 0.25;      // [rad] per iteration and joint
constexpr double kPositionTol = 1e-4;  // [m]
constexpr double kAngleTol = 1e-3;     // [rad]

Eigen::Vector3d Vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

}  // namespace

ArmIk::ArmIk(const JacoEnv& env) : env_(env), scratch_(mj_makeData(env.model())) {
  const mjModel* m = env.model();
  for (int j = 0; j < kArmJoints; ++j) {
    const std::string name = "jaco_joint_" + std::to_string(j + 1);
    const int joint = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    qpos_adr_[size_t(j)] = m->jnt_qposadr[joint];
    dof_adr_[size_t(j)] = m->jnt_dofadr[joint];
  }
  site_ = mj_name2id(m, mjOBJ_SITE, "grip_centre");
}

ArmIk::~ArmIk() { mj_deleteData(scratch_); }

void ArmIk::Forward(const std::array<double, kArmJoints>& q, std::array<double, 3>* position,
                    std::array<double, 9>* rotation) const {
  const mjModel* m = env_.model();
  std::copy(env_.data()->qpos, env_.data()->qpos + m->nq, scratch_->qpos);
  for (int j = 0; j < kArmJoints; ++j) scratch_->qpos[qpos_adr_[size_t(j)]] = q[size_t(j)];
  mj_kinematics(m, scratch_);
  mj_comPos(m, scratch_);
  if (position)
    std::copy(scratch_->site_xpos + 3 * site_, scratch_->site_xpos + 3 * site_ + 3,
              position->begin());
  if (rotation)
    std::copy(scratch_->site_xmat + 9 * site_, scratch_->site_xmat + 9 * site_ + 9,
              rotation->begin());
}

IkResult ArmIk::Solve(const HandTarget& target, const std::array<double, kArmJoints>& start) const {
  const mjModel* m = env_.model();
  const Eigen::Vector3d p_goal = Vec(target.position);
  const bool oriented = target.z_axis.has_value();
  const Eigen::Vector3d z_goal =
      oriented ? Vec(*target.z_axis).normalized() : Eigen::Vector3d::UnitZ();
  std::optional<Eigen::Vector3d> x_goal;
  if (oriented && target.x_axis) {
    // The thumb direction made orthogonal to the pointing direction.
    Eigen::Vector3d x = Vec(*target.x_axis);
    x_goal = (x - x.dot(z_goal) * z_goal).normalized();
  }
  IkResult result;
  result.q = start;
  std::vector<double> jacp(size_t(3 * m->nv)), jacr(size_t(3 * m->nv));
  for (int it = 0; it <= kIterations; ++it) {
    std::array<double, 3> p;
    std::array<double, 9> r;
    Forward(result.q, &p, &r);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rot(r.data());
    const Eigen::Vector3d e_p = p_goal - Vec(p);
    // Orientation error: the rotation vector (small-angle) taking the hand's
    // axes onto the requested ones.
    Eigen::Vector3d e_r =
        oriented ? Eigen::Vector3d(0.5 * rot.col(2).cross(z_goal)) : Eigen::Vector3d::Zero();
    double angle = oriented ? std::acos(std::clamp(rot.col(2).dot(z_goal), -1.0, 1.0)) : 0.0;
    if (x_goal) {
      e_r += 0.5 * rot.col(0).cross(*x_goal);
      angle = std::max(angle, std::acos(std::clamp(rot.col(0).dot(*x_goal), -1.0, 1.0)));
    }
    result.position_error = e_p.norm();
    result.angle_error = angle;
    result.converged = result.position_error < kPositionTol && angle < kAngleTol;
    if (result.converged || it == kIterations) break;

    mj_jacSite(m, scratch_, jacp.data(), jacr.data(), site_);
    Eigen::Matrix<double, 6, kArmJoints> J;
    for (int j = 0; j < kArmJoints; ++j) {
      for (int i = 0; i < 3; ++i) {
        J(i, j) = jacp[size_t(i * m->nv + dof_adr_[size_t(j)])];
        J(3 + i, j) = jacr[size_t(i * m->nv + dof_adr_[size_t(j)])];
      }
    }
    Eigen::Matrix<double, 6, 1> e;
    e << e_p, e_r;
    if (!oriented) {
      J.bottomRows<3>().setZero();  // orientation free: position rows only
    } else if (!x_goal) {
      // Roll about the hand axis is free: drop that component of the
      // angular rows.
      const Eigen::Vector3d z = rot.col(2);
      const Eigen::Matrix3d project = Eigen::Matrix3d::Identity() - z * z.transpose();
      J.bottomRows<3>() = project * J.bottomRows<3>();
      e.tail<3>() = project * e.tail<3>();
    }
    const Eigen::Matrix<double, 6, 6> JJt =
        J * J.transpose() + kDamping * kDamping * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, kArmJoints, 1> dq = J.transpose() * JJt.ldlt().solve(e);
    const double scale = std::min(1.0, kMaxStep / std::max(1e-12, dq.cwiseAbs().maxCoeff()));
    for (int j = 0; j < kArmJoints; ++j) {
      result.q[size_t(j)] =
          std::clamp(result.q[size_t(j)] + scale * dq(j), env_.target_low(j), env_.target_high(j));
    }
  }
  return result;
}

}  // namespace hndp::rl
