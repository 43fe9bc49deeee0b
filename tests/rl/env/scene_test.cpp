// The Jaco scenes: they load, the arm is the published kinematics, the
// servo loop holds and clips, episodes are deterministic, bad input is named.
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hndp/rl/assets.h"
#include "hndp/rl/env.h"
#include "hndp/rl/jaco_env.h"
#include "hndp/trainer/rng.h"

namespace hndp::rl {
namespace {

std::vector<double> MiddleContext(const EnvSpec& spec) {
  std::vector<double> c(size_t(spec.context_size));
  for (size_t i = 0; i < c.size(); ++i) c[i] = 0.5 * (spec.context_low[i] + spec.context_high[i]);
  return c;
}

int QposOf(const mjModel* m, const std::string& joint) {
  const int id = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
  EXPECT_GE(id, 0) << joint;
  return m->jnt_qposadr[id];
}

// Kinova j2n6s300, standard DH (docs/RL.md): written here from the published
// numbers, independently of the MJCF.
Eigen::Matrix4d DhForward(const double q[6]) {
  const double D1 = 0.2755, D2 = 0.41, D3 = 0.2073, D4 = 0.0741, D5 = 0.0741, D6 = 0.16,
               e2 = 0.0098;
  const double aa = M_PI / 6;  // half the 60 degree wrist
  const double k = std::sin(aa) / std::sin(2 * aa);
  const double d4b = D3 + k * D4, d5b = k * D4 + k * D5, d6b = k * D5 + D6;
  const double alpha[6] = {M_PI / 2, M_PI, M_PI / 2, 2 * aa, 2 * aa, M_PI};
  const double a[6] = {0, D2, 0, 0, 0, 0};
  const double d[6] = {D1, 0, -e2, -d4b, -d5b, -d6b};
  // Kinova's joint angles to DH angles.
  const double theta[6] = {-q[0], q[1] - M_PI / 2, q[2] + M_PI / 2, q[3], q[4] - M_PI, q[5]};
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 6; ++i) {
    const double ct = std::cos(theta[i]), st = std::sin(theta[i]);
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    Eigen::Matrix4d A;
    A << ct, -st * ca, st * sa, a[i] * ct, st, ct * ca, -ct * sa, a[i] * st, 0, sa, ca, d[i], 0, 0,
        0, 1;
    T = T * A;
  }
  return T;
}

TEST(RlScene, EveryTaskLoadsWithTheSharedControl) {
  ASSERT_EQ(TaskNames(), (std::vector<std::string>{"throw", "pick", "catch"}));
  for (const std::string& task : TaskNames()) {
    auto env = MakeJacoEnv(task, 1);
    const EnvSpec& s = env->spec();
    EXPECT_EQ(s.task, task);
    EXPECT_EQ(s.action_size, 7);
    EXPECT_EQ(s.episode_steps, 50);
    EXPECT_DOUBLE_EQ(s.control_period, 0.05);
    EXPECT_DOUBLE_EQ(s.action_scale, 0.05);
    EXPECT_DOUBLE_EQ(env->model()->opt.timestep, 0.01);  // 5 substeps
    EXPECT_EQ(env->model()->nu, 9);                      // 6 arm + 3 finger servos
    // The fields tile the observation, in order.
    int offset = 0;
    for (const ObservationField& f : s.observation_fields) {
      EXPECT_EQ(f.offset, offset) << task << " " << f.name;
      offset += f.size;
    }
    EXPECT_EQ(offset, s.observation_size);
    EXPECT_EQ(s.observation_fields[0].name, "joint_position");
    EXPECT_EQ(s.joint_position_offset, 0);
    EXPECT_EQ(s.joint_velocity_offset, 7);
    EXPECT_EQ(int(s.context_low.size()), s.context_size);
    EXPECT_EQ(int(s.context_names.size()), s.context_size);
  }
  EXPECT_EQ(MakeEnv("throw", 1)->spec().observation_size, 25);
  EXPECT_EQ(MakeEnv("pick", 1)->spec().observation_size, 23);
  EXPECT_EQ(MakeEnv("catch", 1)->spec().observation_size, 23);
}

TEST(RlScene, UnknownTaskAndMissingSceneAreNamed) {
  try {
    MakeEnv("juggle", 1);
    FAIL() << "no error";
  } catch (const EnvError& e) {
    EXPECT_STREQ(e.what(), "rl: unknown task 'juggle' (throw, pick or catch)");
  }
  try {
    SceneFile("nope.xml");
    FAIL() << "no error";
  } catch (const EnvError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("rl: scene nope.xml not found (looked in ", 0), 0u)
        << e.what();
  }
  const std::string found = SceneFile("throw.xml");
  EXPECT_EQ(found.substr(found.size() - 20), "/rl/assets/throw.xml") << found;
}

TEST(RlScene, GripCentreIsTheStandardDhEndEffector) {
  // Several poses over the joint ranges; the catch arm stands on a 0.4 m
  // pedestal.
  trainer::Rng rng(11);
  for (const std::string task : {"pick", "catch"}) {
    auto env = MakeJacoEnv(task, 1);
    std::vector<double> obs(size_t(env->spec().observation_size));
    env->Reset(MiddleContext(env->spec()), obs);
    const mjModel* m = env->model();
    mjData* d = env->data();
    const double base_z = task == "catch" ? 0.4 : 0.0;
    const int site = mj_name2id(m, mjOBJ_SITE, "grip_centre");
    for (int pose = 0; pose < 8; ++pose) {
      double q[6];
      for (int j = 0; j < 6; ++j) {
        q[j] = rng.Uniform(env->target_low(j), env->target_high(j));
        d->qpos[QposOf(m, "jaco_joint_" + std::to_string(j + 1))] = q[j];
      }
      mj_kinematics(m, d);
      const Eigen::Matrix4d T = DhForward(q);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(d->site_xpos[3 * site + i], T(i, 3) + (i == 2 ? base_z : 0.0), 1e-6)
            << task << " pose " << pose << " axis " << i;
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(d->site_xmat[9 * site + 3 * i + k], T(i, k), 1e-9)
              << task << " pose " << pose;
        }
      }
    }
  }
}

TEST(RlScene, JointLimitsAreKinovasAndTargetsStayInside) {
  auto env = MakeJacoEnv("pick", 1);
  const mjModel* m = env->model();
  const double deg = M_PI / 180;
  const int j2 = mj_name2id(m, mjOBJ_JOINT, "jaco_joint_2");
  const int j3 = mj_name2id(m, mjOBJ_JOINT, "jaco_joint_3");
  EXPECT_NEAR(m->jnt_range[2 * j2], 47 * deg, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * j2 + 1], 313 * deg, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * j3], 19 * deg, 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * j3 + 1], 341 * deg, 1e-12);
  // Every servo's target range is its joint's range.
  for (int a = 0; a < m->nu; ++a) {
    const int joint = m->actuator_trnid[2 * a];
    EXPECT_EQ(m->actuator_ctrllimited[a], 1);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a], m->jnt_range[2 * joint]);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a + 1], m->jnt_range[2 * joint + 1]);
  }
  // Full speed down on joint 2 (from 2.07 rad: 25 steps reach 47 deg) and
  // closed fingers: targets stop at the limits, the joints stay inside.
  std::vector<double> obs(size_t(env->spec().observation_size));
  env->Reset(MiddleContext(env->spec()), obs);
  std::vector<double> action = {0, -1, 0, 0, 0, 0, 1};
  for (int t = 0; t < 50; ++t) {
    env->Step(action, obs);
    EXPECT_GE(env->joint_targets()[1], 47 * deg);
    EXPECT_LE(env->joint_targets()[6], 0.6);
    EXPECT_GE(obs[1], 47 * deg - 0.02) << "step " << t;
  }
  EXPECT_DOUBLE_EQ(env->joint_targets()[1], 47 * deg);
  EXPECT_DOUBLE_EQ(env->joint_targets()[6], 0.6);
  // Actions beyond [-1, 1] count as +-1.
  env->Reset(MiddleContext(env->spec()), obs);
  const double before = env->joint_targets()[0];
  env->Step(std::vector<double>{7, 0, 0, 0, 0, 0, 0}, obs);
  EXPECT_DOUBLE_EQ(env->joint_targets()[0], before + 0.05);
}

TEST(RlScene, ZeroActionHoldsTheArmUnderGravityCompensation) {
  // Without the compensation the servos would sag ~1e-2 rad (10 N m of
  // gravity on a 1000 N m/rad servo).
  for (const std::string& task : TaskNames()) {
    auto env = MakeJacoEnv(task, 3);
    const EnvSpec& s = env->spec();
    std::vector<double> obs(size_t(s.observation_size)), action(7, 0.0);
    std::vector<double> context(s.context_low);  // catch: the ball misses the hand
    env->Reset(context, obs);
    const auto q0 = env->JointPositions();
    for (int t = 0; t < s.episode_steps; ++t) {
      env->Step(action, obs);
      const auto q = env->JointPositions();
      for (int j = 0; j < 7; ++j) {
        ASSERT_NEAR(q[size_t(j)], q0[size_t(j)], 1e-9) << task << " joint " << j << " step " << t;
      }
    }
  }
}

TEST(RlScene, SameSeedAndActionsGiveTheSameEpisodeBitForBit) {
  for (const std::string& task : TaskNames()) {
    auto a = MakeEnv(task, 7), b = MakeEnv(task, 7), other = MakeEnv(task, 8);
    const EnvSpec& s = a->spec();
    std::vector<double> oa(size_t(s.observation_size)), ob(oa.size()), oc(oa.size());
    std::vector<double> action(size_t(s.action_size));
    trainer::Rng rng(5);
    for (int episode = 0; episode < 2; ++episode) {
      const auto context = MiddleContext(s);
      a->Reset(context, oa);
      b->Reset(context, ob);
      other->Reset(context, oc);
      ASSERT_EQ(std::memcmp(oa.data(), ob.data(), oa.size() * sizeof(double)), 0) << task;
      EXPECT_NE(std::memcmp(oa.data(), oc.data(), oa.size() * sizeof(double)), 0)
          << task << ": the seed sets the start noise";
      for (int t = 0; t < s.episode_steps; ++t) {
        for (double& v : action) v = rng.Uniform(-1, 1);
        const StepResult ra = a->Step(action, oa), rb = b->Step(action, ob);
        ASSERT_EQ(std::memcmp(oa.data(), ob.data(), oa.size() * sizeof(double)), 0)
            << task << " episode " << episode << " step " << t;
        ASSERT_EQ(ra.reward, rb.reward);
        ASSERT_EQ(ra.done, t == s.episode_steps - 1);
      }
    }
  }
}

TEST(RlScene, ObservationHoldsWhatItsFieldsSay) {
  auto env = MakeJacoEnv("throw", 2);
  std::vector<double> obs(25);
  const double goal_y = -0.25;
  env->Reset(std::vector<double>{goal_y}, obs);
  std::vector<double> action = {0.3, -0.2, 0.5, 0.1, -0.4, 0.2, 1};
  for (int t = 0; t < 5; ++t) env->Step(action, obs);
  const auto q = env->JointPositions();
  const auto v = env->JointVelocities();
  const auto f = env->FingerCentre();
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(obs[size_t(j)], q[size_t(j)]);
    EXPECT_EQ(obs[size_t(7 + j)], v[size_t(j)]);
  }
  const mjModel* m = env->model();
  const mjData* d = env->data();
  double fingers = 0;
  for (int k = 1; k <= 3; ++k) fingers += d->qpos[QposOf(m, "jaco_finger_" + std::to_string(k))];
  EXPECT_NEAR(obs[6], fingers / 3, 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(obs[size_t(14 + i)], f[size_t(i)]);
  const int cube = mj_name2id(m, mjOBJ_BODY, "cube");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(obs[size_t(17 + i)], d->xpos[3 * cube + i]);
  EXPECT_EQ(obs[23], 0.85);
  EXPECT_EQ(obs[24], goal_y);
}

TEST(RlScene, BadInputIsNamed) {
  auto env = MakeEnv("throw", 1);
  std::vector<double> obs(25);
  auto message = [&](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { env->Step(std::vector<double>(7, 0.0), obs); }),
            "throw: Step before Reset");
  EXPECT_EQ(message([&] { env->Reset(std::vector<double>{0.7}, obs); }),
            "throw: context goal_y = 0.7 is outside [-0.4, 0.4]");
  EXPECT_EQ(message([&] {
              env->Reset(std::vector<double>{0, 1}, obs);
            }),
            "throw: context has 2 values, the task takes 1");
  std::vector<double> short_obs(3);
  EXPECT_EQ(message([&] { env->Reset(std::vector<double>{0}, short_obs); }),
            "throw: observation buffer has 3 values, the task writes 25");
  env->Reset(std::vector<double>{0}, obs);
  std::vector<double> nan_action(7, 0.0);
  nan_action[4] = std::nan("");
  EXPECT_EQ(message([&] { env->Step(nan_action, obs); }), "throw: action[4] is not finite");
  EXPECT_EQ(message([&] { env->Step(std::vector<double>(6, 0.0), obs); }),
            "throw: action has 6 values, the task takes 7");
  for (int t = 0; t < 50; ++t) env->Step(std::vector<double>(7, 0.0), obs);
  EXPECT_EQ(message([&] { env->Step(std::vector<double>(7, 0.0), obs); }),
            "throw: Step after the episode's 50 steps (Reset first)");
}

}  // namespace
}  // namespace hndp::rl
