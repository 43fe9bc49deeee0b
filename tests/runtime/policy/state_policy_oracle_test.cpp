// Policy::InferState against an independent double-precision forward of a
// state-input model, written from docs/MODEL.md ("State-input models"), not
// from the runtime's code: normalise and clip, dense / tanh / relu layers,
// goal and weights from the head, the step-by-step DMP integrator from the
// joint state inside the observation, physical units. Random models and
// states, fast and reference kernels, and the checked-in v2 model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hndp/dmp.h"
#include "hndp/policy.h"
#include "model_test_util.h"
#include "state_model_test_util.h"

namespace hndp {
namespace {

struct Forward {
  std::vector<double> input;  // normalised observation
  std::vector<double> head;   // raw head outputs
  std::vector<double> goal, weights;
  std::vector<double> y, dy, ddy;  // [T][dof], physical units
};

Forward OracleForward(const ModelSpec& spec, const std::vector<double>& s) {
  const StateInputSpec& in = spec.state;
  Forward f;
  for (int i = 0; i < in.size; ++i) {
    const double x =
        (s[size_t(i)] - in.mean[size_t(i)]) / std::sqrt(in.variance[size_t(i)] + in.epsilon);
    f.input.push_back(std::min(in.clip, std::max(-in.clip, x)));
  }
  std::vector<double> v = f.input;
  for (const LayerSpec& l : spec.layers) {
    if (l.kind == LayerKind::kDense) {
      std::vector<double> o(size_t(l.out_features));
      for (int i = 0; i < l.out_features; ++i) {
        double acc = l.bias[size_t(i)];
        for (int k = 0; k < l.in_features; ++k)
          acc += double(l.weights[size_t(i) * size_t(l.in_features) + size_t(k)]) * v[size_t(k)];
        o[size_t(i)] = acc;
      }
      v = o;
    } else if (l.kind == LayerKind::kTanh) {
      for (double& x : v) x = std::tanh(x);
    } else if (l.kind == LayerKind::kRelu) {
      for (double& x : v) x = std::max(0.0, x);
    } else {
      ADD_FAILURE() << "unexpected layer " << LayerKindName(l.kind);
    }
  }
  f.head = v;
  const HeadSpec& h = spec.head;
  const int dof = spec.robot.model.dof, N = h.n_basis;
  if (h.kind == HeadKind::kVanilla) {  // y[t][d] = q_d + scale_d sum_k basis[t][k] o[k][d]
    for (int t = 0; t < h.points; ++t)
      for (int j = 0; j < dof; ++j) {
        double acc = 0;
        for (int k = 0; k < h.basis_size; ++k)
          acc += double(h.basis[size_t(t * h.basis_size + k)]) * v[size_t(k * dof + j)];
        f.y.push_back(s[size_t(in.joint_position_offset + j)] + h.traj_scale[size_t(j)] * acc);
      }
    return f;
  }
  const DmpSettings d = test::HeadDmpSettings(spec);
  // The plan's DMP time runs over tau; the robot's over T control periods.
  const double k = h.tau / (h.points * h.control_period);
  std::vector<double> start, start_velocity;  // y0, dy0 (DMP time)
  for (int j = 0; j < dof; ++j) {
    start.push_back(s[size_t(in.joint_position_offset + j)]);
    start_velocity.push_back(s[size_t(in.joint_velocity_offset + j)] / k);
    f.goal.push_back(start.back() + h.goal_scale[size_t(j)] * v[size_t(j * (N + 1))]);
    for (int i = 0; i < N; ++i)
      f.weights.push_back(h.weight_scale[size_t(j)] * v[size_t(j * (N + 1) + 1 + i)]);
  }
  const size_t n = size_t(h.points) * size_t(dof);
  f.y.resize(n);
  f.dy.resize(n);
  f.ddy.resize(n);
  DmpIntegrate<double>(d, f.weights.data(), f.goal.data(), start.data(), start_velocity.data(),
                       f.y.data(), f.dy.data(), f.ddy.data());
  for (size_t i = 0; i < n; ++i) {
    f.dy[i] *= k;
    f.ddy[i] *= k * k;
  }
  return f;
}

// Largest |got - want| / max(1, |want|) (absolute below 1, relative above),
// or with `common_scale`, / max(1, max |want|): accelerations are the ODE's
// right-hand side, a difference of terms ~ a_z^2/4 |g - y| k^2, so float
// rounding is relative to the plan's largest acceleration, not to each value.
double WorstError(const float* got, const std::vector<double>& want, bool common_scale = false) {
  double largest = 1;
  for (double w : want) largest = std::max(largest, std::fabs(w));
  double worst = 0;
  for (size_t i = 0; i < want.size(); ++i) {
    const double scale = common_scale ? largest : std::max(1.0, std::fabs(want[i]));
    worst = std::max(worst, std::fabs(double(got[i]) - want[i]) / scale);
  }
  return worst;
}

// Runs `states` random observations through the policy of `model` and the
// oracle of `spec` (the model built from `spec` when null).
void ExpectMatchesOracle(const ModelSpec& spec, bool reference_kernels, uint64_t seed, int states,
                         std::shared_ptr<const Model> model = nullptr) {
  if (!model) model = test::MustLoad(spec);
  ASSERT_TRUE(model) << "model does not load";
  PolicyOptions options;
  options.reference_kernels = reference_kernels;
  options.check_safety = false;  // numbers here; the gate is tested in state_policy_test
  std::unique_ptr<Policy> policy;
  ASSERT_TRUE(Policy::Create(model, &policy, options).ok());
  trainer::Rng rng(seed);
  for (int n = 0; n < states; ++n) {
    const std::vector<double> s = test::RandomState(spec, rng);
    TrajectoryView plan;
    const Status st = policy->InferState(StateView{s.data(), int(s.size())}, &plan);
    ASSERT_TRUE(st.ok()) << st.message();
    const Forward want = OracleForward(spec, s);
    ASSERT_EQ(plan.points, spec.head.points);
    ASSERT_EQ(plan.dof, spec.robot.model.dof);
    EXPECT_DOUBLE_EQ(plan.period, spec.head.control_period);
    ASSERT_EQ(policy->feature_count(), spec.state.size);
    SCOPED_TRACE("state " + std::to_string(n));
    if (spec.head.kind == HeadKind::kVanilla) {
      EXPECT_LT(WorstError(policy->features(), want.input), 1e-6) << "normalised input";
      EXPECT_LT(WorstError(policy->head_output(), want.head), 1e-5) << "head outputs";
      EXPECT_LT(WorstError(plan.position, want.y), 1e-5) << "positions";
      EXPECT_EQ(plan.velocity, nullptr);
      continue;
    }
    ASSERT_NE(plan.velocity, nullptr);
    ASSERT_NE(plan.acceleration, nullptr);
    EXPECT_LT(WorstError(policy->features(), want.input), 1e-6) << "normalised input";
    EXPECT_LT(WorstError(policy->head_output(), want.head), 1e-5) << "head outputs";
    EXPECT_LT(WorstError(policy->dmp_goal(), want.goal), 1e-5) << "goal";
    EXPECT_LT(WorstError(policy->dmp_weights(), want.weights), 1e-5) << "weights";
    EXPECT_LT(WorstError(plan.position, want.y), 1e-5) << "positions";
    EXPECT_LT(WorstError(plan.velocity, want.dy), 1e-5) << "velocities";
    EXPECT_LT(WorstError(plan.acceleration, want.ddy, true), 1e-5) << "accelerations";
  }
}

TEST(StatePolicyOracle, RandomModelsFastKernels) {
  for (uint64_t seed = 1; seed <= 24; ++seed) {
    SCOPED_TRACE("model seed " + std::to_string(seed));
    ExpectMatchesOracle(test::RandomStateSpec(seed), false, 100 + seed, 8);
  }
}

TEST(StatePolicyOracle, RandomModelsReferenceKernels) {
  for (uint64_t seed = 1; seed <= 24; ++seed) {
    SCOPED_TRACE("model seed " + std::to_string(seed));
    ExpectMatchesOracle(test::RandomStateSpec(seed), true, 200 + seed, 8);
  }
}

// Per-step action models (schema v3): the vanilla head's cumulative plan, T = 1
// (PPO) and T = 5 (multi-action), both kernel sets.
TEST(StatePolicyOracle, ActionHeadModels) {
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("model seed " + std::to_string(seed));
    ModelSpec spec = test::RandomStateSpec(seed);
    test::UseActionHead(&spec, seed % 2 ? 1 : 5, 0.05 * double(seed));
    trainer::Rng rng(seed);
    test::FillStateWeights(&spec, rng);
    ExpectMatchesOracle(spec, seed > 4, 300 + seed, 6);
  }
}

TEST(StatePolicyOracle, PaperSizedNetworkWithReluInsteadOfTanh) {
  // 2 x 100 as in the paper, but ReLU hidden layers (fused into the dense
  // kernels) to cover that path in a state model too.
  ModelSpec spec = StateModelSpec(test::PandaPrefix(7), 33, 0, 7);
  for (LayerSpec& l : spec.layers)
    if (l.kind == LayerKind::kTanh) l = LayerSpec::Relu(l.name);
  trainer::Rng rng(5);
  test::FillStateWeights(&spec, rng);
  ExpectMatchesOracle(spec, false, 9, 16);
  ExpectMatchesOracle(spec, true, 10, 4);
}

// A state model's spec rebuilt from what the loaded file holds.
ModelSpec SpecFromModel(const Model& m) {
  const StateInputInfo& in = m.state_input();
  ModelSpec spec;
  spec.input = InputKind::kState;
  spec.robot.model = m.robot();
  spec.state.size = in.size;
  spec.state.mean.assign(in.mean, in.mean + in.size);
  spec.state.variance.assign(in.variance, in.variance + in.size);
  spec.state.epsilon = in.epsilon;
  spec.state.clip = in.clip;
  spec.state.joint_position_offset = in.joint_position_offset;
  spec.state.joint_velocity_offset = in.joint_velocity_offset;
  for (int i = 0; i < m.layer_count(); ++i) {
    const LayerInfo& L = m.layer(i);
    LayerSpec l;
    l.kind = L.kind;
    if (L.kind == LayerKind::kDense) {
      l.in_features = L.input.c;
      l.out_features = L.output.c;
      l.weights.assign(L.weights, L.weights + L.weight_count);
      l.bias.assign(L.bias, L.bias + L.output.c);
    }
    spec.layers.push_back(l);
  }
  const HeadInfo& h = m.head();
  spec.head.kind = h.kind;
  spec.head.points = h.points;
  spec.head.control_period = h.control_period;
  if (h.kind == HeadKind::kVanilla) {
    spec.head.basis_size = h.basis_size;
    spec.head.basis.assign(h.basis, h.basis + size_t(h.points) * size_t(h.basis_size));
    spec.head.traj_scale.assign(h.traj_scale, h.traj_scale + h.dof);
    return spec;
  }
  spec.head.n_basis = h.n_basis;
  spec.head.substeps = h.substeps;
  spec.head.a_x = h.a_x;
  spec.head.a_z = h.a_z;
  spec.head.tau = h.tau;
  spec.head.forcing_scaled = h.forcing_scaled;
  spec.head.goal_scale.assign(h.goal_scale, h.goal_scale + h.dof);
  spec.head.weight_scale.assign(h.weight_scale, h.weight_scale + h.dof);
  return spec;
}

// The checked-in state models (tests/data/model/v2_state.hndp, schema v2,
// and v3_state_action.hndp, schema v3) compute what their contents say: the
// spec is rebuilt from the file.
void ExpectCheckedInModelMatches(const char* file, uint64_t seed) {
  const std::string path = std::string(HNDP_TEST_DATA_DIR) + "/model/" + file;
  auto model = std::make_shared<Model>();
  ASSERT_TRUE(Model::Load(path.c_str(), model.get()).ok()) << file;
  ASSERT_EQ(model->input_kind(), InputKind::kState);
  const ModelSpec spec = SpecFromModel(*model);
  ExpectMatchesOracle(spec, false, seed, 8, model);
  ExpectMatchesOracle(spec, true, seed + 1, 4, model);
}

TEST(StatePolicyOracle, CheckedInVersion2StateModel) {
  ExpectCheckedInModelMatches("v2_state.hndp", 11);
}

TEST(StatePolicyOracle, CheckedInVersion3ActionModel) {
  ExpectCheckedInModelMatches("v3_state_action.hndp", 13);
}

}  // namespace
}  // namespace hndp
