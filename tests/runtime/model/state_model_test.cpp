// State-input models (schema v2; the vanilla head v3): builder/loader round
// trip, the checked-in v2 and v3 files, and every verification failure with
// its exact message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "hndp/kinematics.h"
#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp_model_generated.h"
#include "model_test_util.h"
#include "state_model_test_util.h"

namespace hndp {
namespace {

// 30 observation values, the Panda's q at 3..9 and dq at 12..18.
ModelSpec StateSpec(uint64_t seed = 1) {
  ModelSpec spec = StateModelSpec(PandaRobotSpec(), 30, 3, 12);
  trainer::Rng rng(seed);
  test::FillStateWeights(&spec, rng);
  for (int i = 0; i < 30; ++i) {
    spec.state.mean[size_t(i)] = rng.Uniform(-1, 1);
    spec.state.variance[size_t(i)] = rng.Uniform(0.01, 2);
  }
  return spec;
}

TEST(StateModelLoad, RoundTripsEveryField) {
  const ModelSpec spec = StateSpec();
  Model m;
  const Status s = test::LoadSpec(spec, &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.schema_version(), 2u);  // an NDP head: nothing of v3
  EXPECT_EQ(m.input_kind(), InputKind::kState);
  EXPECT_STREQ(InputKindName(m.input_kind()), "state");
  const StateInputInfo& in = m.state_input();
  EXPECT_EQ(in.size, 30);
  EXPECT_EQ(in.joint_position_offset, 3);
  EXPECT_EQ(in.joint_velocity_offset, 12);
  EXPECT_EQ(in.epsilon, 1e-8);
  EXPECT_EQ(in.clip, 10);
  for (int i = 0; i < 30; ++i) {  // doubles, bit for bit
    EXPECT_EQ(in.mean[i], spec.state.mean[size_t(i)]) << i;
    EXPECT_EQ(in.variance[i], spec.state.variance[size_t(i)]) << i;
  }
  EXPECT_EQ(m.image().width, 0);
  EXPECT_EQ(m.image().channels, 0);
  ASSERT_EQ(m.layer_count(), 5);
  const LayerKind kinds[] = {LayerKind::kDense, LayerKind::kTanh, LayerKind::kDense,
                             LayerKind::kTanh, LayerKind::kDense};
  const int outputs[] = {100, 100, 100, 100, 42};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(m.layer(i).kind, kinds[i]) << i;
    EXPECT_EQ(m.layer(i).output.c, outputs[i]) << i;
    EXPECT_FALSE(m.layer(i).output.spatial) << i;
  }
  EXPECT_EQ(m.layer(0).input.c, 30);
  EXPECT_STREQ(LayerKindName(m.layer(1).kind), "tanh");
  EXPECT_STREQ(m.layer(1).name, "fc1_tanh");
  EXPECT_EQ(m.parameter_count(), size_t(30 * 100 + 100 + 100 * 100 + 100 + 100 * 42 + 42));
  const HeadInfo& h = m.head();
  EXPECT_EQ(h.kind, HeadKind::kNdp);
  EXPECT_EQ(h.n_basis, 5);
  EXPECT_EQ(h.points, 5);
  EXPECT_EQ(h.substeps, 8);
  EXPECT_DOUBLE_EQ(h.control_period, 0.05);
  EXPECT_GT(m.arena_bytes(), size_t(2 * 100 * 4));
  // Deterministic bytes.
  EXPECT_EQ(BuildModel(spec), BuildModel(StateSpec()));
  EXPECT_NE(BuildModel(spec), BuildModel(StateSpec(2)));
}

TEST(StateModelLoad, ImageModelsReportNoStateInput) {
  Model m;
  ASSERT_TRUE(test::LoadSpec(test::SmallSpec(), &m).ok());
  EXPECT_EQ(m.input_kind(), InputKind::kImage);
  EXPECT_STREQ(InputKindName(m.input_kind()), "image");
  EXPECT_EQ(m.state_input().size, 0);
  EXPECT_EQ(m.state_input().mean, nullptr);
}

// Models written by schema version 2, checked in (schemas/README.md rule 5):
// an image model with a tanh layer and a state model. Regenerate only when the
// schema version changes, as new files: HNDP_WRITE_TEST_DATA=1 writes them.
TEST(StateModelLoad, CheckedInVersion2ModelsStillLoad) {
  const std::string dir = std::string(HNDP_TEST_DATA_DIR) + "/model/";
  if (std::getenv("HNDP_WRITE_TEST_DATA")) {
    ModelSpec image = test::SmallSpec(2025);
    image.layers[7] = LayerSpec::Tanh("fc1_tanh");
    image.name = "v2-small";
    image.created_utc = "2027-01-04T09:00:00Z";
    ASSERT_TRUE(WriteModelFile(image, dir + "v2_small.hndp").ok());
    ModelSpec state = StateSpec(2026);
    state.name = "v2-state";
    state.head.a_z = 5;  // the throwing task's setting
    state.seed = 2026;
    state.task = "throw";
    state.created_utc = "2027-01-04T09:00:00Z";
    ASSERT_TRUE(WriteModelFile(state, dir + "v2_state.hndp").ok());
  }
  Model m;
  Status s = Model::Load((dir + "v2_small.hndp").c_str(), &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.schema_version(), 2u);
  EXPECT_STREQ(m.name(), "v2-small");
  EXPECT_EQ(m.input_kind(), InputKind::kImage);
  EXPECT_EQ(m.layer(7).kind, LayerKind::kTanh);
  s = Model::Load((dir + "v2_state.hndp").c_str(), &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.schema_version(), 2u);
  EXPECT_STREQ(m.name(), "v2-state");
  EXPECT_STREQ(m.provenance().task, "throw");
  EXPECT_EQ(m.input_kind(), InputKind::kState);
  EXPECT_EQ(m.state_input().size, 30);
  EXPECT_EQ(m.state_input().joint_velocity_offset, 12);
  EXPECT_EQ(m.head().a_z, 5);
  EXPECT_EQ(m.layer_count(), 5);
  // What they compute is checked against the oracles in tests/runtime/policy.
}

// A per-step action model (schema v3, docs/MODEL.md): the vanilla head with
// the cumulative basis, written as v3; the same file claiming v2 is refused.
TEST(StateModelLoad, ActionHeadNeedsVersion3) {
  ModelSpec spec = StateSpec(7);
  test::UseActionHead(&spec, 5, 0.05);
  trainer::Rng rng(8);
  test::FillStateWeights(&spec, rng);
  EXPECT_EQ(RequiredSchemaVersion(spec), 3u);
  Model m;
  Status s = test::LoadSpec(spec, &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.schema_version(), 3u);
  EXPECT_EQ(m.head().kind, HeadKind::kVanilla);
  EXPECT_EQ(m.head().points, 5);
  EXPECT_EQ(m.head().basis_size, 5);
  spec.schema_version = 2;
  s = test::LoadSpec(spec, &m);
  EXPECT_EQ(s.code(), StatusCode::kBadHead);
  EXPECT_STREQ(s.message(),
               "head: a state-input model with a vanilla head needs schema version 3, the file "
               "says 2");
}

// Written by schema version 3, checked in (rule 5): a per-step action state
// model (multi-action, T = 5). HNDP_WRITE_TEST_DATA=1 writes it.
TEST(StateModelLoad, CheckedInVersion3ModelStillLoads) {
  const std::string path = std::string(HNDP_TEST_DATA_DIR) + "/model/v3_state_action.hndp";
  if (std::getenv("HNDP_WRITE_TEST_DATA")) {
    ModelSpec spec = StateSpec(2027);
    test::UseActionHead(&spec, 5, 0.05);
    trainer::Rng rng(2027);
    test::FillStateWeights(&spec, rng);
    spec.name = "v3-state-action";
    spec.task = "throw";
    spec.seed = 2027;
    spec.created_utc = "2027-01-05T09:00:00Z";
    ASSERT_TRUE(WriteModelFile(spec, path).ok());
  }
  Model m;
  const Status s = Model::Load(path.c_str(), &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.schema_version(), 3u);
  EXPECT_STREQ(m.name(), "v3-state-action");
  EXPECT_EQ(m.input_kind(), InputKind::kState);
  EXPECT_EQ(m.head().kind, HeadKind::kVanilla);
  EXPECT_EQ(m.head().points, 5);
  EXPECT_EQ(m.state_input().size, 30);
  // What it computes: StatePolicyOracle.CheckedInVersion3ActionModel.
}

struct BadCase {
  const char* what;
  std::function<void(ModelSpec*)> edit;
  StatusCode code;
  const char* message;  // exact
};

TEST(StateModelBad, EveryCheckNamesItsField) {
  const BadCase cases[] = {
      {"size 0",
       [](ModelSpec* s) {
         s->state.size = 0;
         s->state.mean.clear();
         s->state.variance.clear();
       },
       StatusCode::kBadStateInput, "state_input.size is 0 (need 1..65536)"},
      {"size absurd", [](ModelSpec* s) { s->state.size = 70000; }, StatusCode::kBadStateInput,
       "state_input.size is 70000 (need 1..65536)"},
      {"mean short", [](ModelSpec* s) { s->state.mean.pop_back(); }, StatusCode::kBadStateInput,
       "state_input.mean has 29 values, state_input.size is 30"},
      {"variance long", [](ModelSpec* s) { s->state.variance.push_back(1); },
       StatusCode::kBadStateInput, "state_input.variance has 31 values, state_input.size is 30"},
      {"mean inf", [](ModelSpec* s) { s->state.mean[4] = -INFINITY; }, StatusCode::kBadStateInput,
       "state_input.mean[4] is Inf"},
      {"mean nan", [](ModelSpec* s) { s->state.mean[0] = NAN; }, StatusCode::kBadStateInput,
       "state_input.mean[0] is NaN"},
      {"variance 0", [](ModelSpec* s) { s->state.variance[7] = 0; }, StatusCode::kBadStateInput,
       "state_input.variance[7] is 0 (need finite, > 0)"},
      {"variance negative", [](ModelSpec* s) { s->state.variance[29] = -0.5; },
       StatusCode::kBadStateInput, "state_input.variance[29] is -0.5 (need finite, > 0)"},
      {"variance inf", [](ModelSpec* s) { s->state.variance[2] = INFINITY; },
       StatusCode::kBadStateInput, "state_input.variance[2] is inf (need finite, > 0)"},
      {"epsilon negative", [](ModelSpec* s) { s->state.epsilon = -1e-8; },
       StatusCode::kBadStateInput, "state_input.epsilon is -1e-08 (need finite, >= 0)"},
      {"clip 0", [](ModelSpec* s) { s->state.clip = 0; }, StatusCode::kBadStateInput,
       "state_input.clip is 0 (need finite, > 0)"},
      {"clip nan", [](ModelSpec* s) { s->state.clip = NAN; }, StatusCode::kBadStateInput,
       "state_input.clip is nan (need finite, > 0)"},
      {"positions past the end", [](ModelSpec* s) { s->state.joint_position_offset = 24; },
       StatusCode::kBadStateInput,
       "state_input.joint_position_offset 24 + 7 joints is past state_input.size 30"},
      {"velocities past the end (no wrap)",
       [](ModelSpec* s) { s->state.joint_velocity_offset = -3; },  // 4294967293 in the file
       StatusCode::kBadStateInput,
       "state_input.joint_velocity_offset 4294967293 + 7 joints is past state_input.size 30"},
      {"blocks overlap", [](ModelSpec* s) { s->state.joint_velocity_offset = 9; },
       StatusCode::kBadStateInput,
       "state_input.joint_position_offset 3 and joint_velocity_offset 9 overlap (7 joints each)"},
      {"first layer size",
       [](ModelSpec* s) {
         s->layers[0] = LayerSpec::Dense("fc1", 29, 100);
         trainer::Rng rng(1);
         test::FillStateWeights(s, rng);
       },
       StatusCode::kShapeMismatch,
       "layer 0 'fc1' (dense): in_features 29, but its input has 30 features"},
      {"conv layer",
       [](ModelSpec* s) { s->layers.insert(s->layers.begin(), LayerSpec::Conv("c", 1, 1, 1, 1)); },
       StatusCode::kBadLayer,
       "layer 0 'c': conv2d is not allowed in a state-input model (its layers are dense, relu "
       "and tanh)"},
      {"robot state layer",
       [](ModelSpec* s) { s->layers.insert(s->layers.begin() + 2, LayerSpec::RobotState("q")); },
       StatusCode::kBadLayer,
       "layer 2 'q': robot_state is not allowed in a state-input model (its layers are dense, "
       "relu and tanh)"},
      {"head size",
       [](ModelSpec* s) {
         s->layers.back() = LayerSpec::Dense("head", 100, 40);
         trainer::Rng rng(1);
         test::FillStateWeights(s, rng);
       },
       StatusCode::kBadHead,
       "last layer 'head' outputs 40 values, the NDP head needs 42 (dof x (n_basis + 1))"},
      {"vanilla head in a file of version 2",
       [](ModelSpec* s) {
         HeadSpec& h = s->head;
         h.kind = HeadKind::kVanilla;
         h.basis_size = 1;
         h.basis.assign(size_t(h.points), 1.f);
         h.traj_scale.assign(7, 0.05f);
         s->schema_version = 2;
       },
       StatusCode::kBadHead,
       "head: a state-input model with a vanilla head needs schema version 3, the file says 2"},
      {"tanh layer weights are still checked", [](ModelSpec* s) { s->layers[2].bias[5] = NAN; },
       StatusCode::kNonFiniteWeight, "layer 2 'fc2' (dense) bias: value 5 is NaN"},
  };
  {
    Model unedited;  // each case is one edit away from a model that loads
    ASSERT_TRUE(test::LoadSpec(StateSpec(), &unedited).ok());
  }
  for (const BadCase& c : cases) {
    ModelSpec spec = StateSpec();
    c.edit(&spec);
    Model m;
    const Status s = test::LoadSpec(spec, &m);
    EXPECT_EQ(s.code(), c.code) << c.what << ": " << StatusCodeName(s.code());
    EXPECT_STREQ(s.message(), c.message) << c.what;
    EXPECT_FALSE(m.loaded()) << c.what;
  }
}

// What BuildModel cannot write: an image in a state model, arrays missing.
std::vector<uint8_t> HandBuiltStateModel(bool with_image, bool with_variance) {
  const ModelSpec spec = StateSpec();
  flatbuffers::FlatBufferBuilder fbb;
  std::vector<float> c{0.5f};
  auto image =
      with_image ? fb::CreateImageSpec(fbb, 8, 8, 1, fb::PixelFormat::Gray8, fbb.CreateVector(c),
                                       fbb.CreateVector(c), fb::ResizePolicy::BilinearStretch, 8, 8)
                 : fb::CreateImageSpec(fbb);
  auto state = fb::CreateStateInput(fbb, 30, fbb.CreateVector(spec.state.mean),
                                    with_variance ? fbb.CreateVector(spec.state.variance) : 0, 1e-8,
                                    10, 3, 12);
  auto layers = fbb.CreateVector(std::vector<flatbuffers::Offset<fb::Layer>>{});
  auto dmp = fb::CreateDmpSettings(fbb, fb::ForcingMode::Scaled, 5, 1, 25, 1, 5, 10, 0.05);
  auto head = fb::CreateNdpHead(fbb, dmp, fbb.CreateVector(spec.head.goal_scale),
                                fbb.CreateVector(spec.head.weight_scale));
  const RobotModel& r = spec.robot.model;
  std::vector<fb::DhLink> links;
  std::vector<fb::JointLimits> limits;
  for (int j = 0; j < 7; ++j) {
    links.emplace_back(r.links[j].a, r.links[j].d, r.links[j].alpha, r.links[j].theta_offset);
    limits.emplace_back(r.limits[j].q_min, r.limits[j].q_max, r.limits[j].v_max, r.limits[j].a_max,
                        r.limits[j].j_max);
  }
  auto robot = fb::CreateRobot(fbb, fbb.CreateString("panda"),
                               fbb.CreateVectorOfStrings(spec.robot.joint_names),
                               fbb.CreateVectorOfStructs(links), fbb.CreateVectorOfStructs(limits));
  auto root = fb::CreateModel(fbb, kSchemaVersion, /*content_hash=*/1, fbb.CreateString("hand"),
                              image, layers, fb::Head::NdpHead, head.Union(), robot, 0, state);
  fb::FinishModelBuffer(fbb, root);
  std::vector<uint8_t> bytes(fbb.GetBufferPointer(), fbb.GetBufferPointer() + fbb.GetSize());
  auto* t = reinterpret_cast<flatbuffers::Table*>(fb::GetMutableModel(bytes.data()));
  uint8_t* field = t->GetAddressOf(fb::Model::VT_CONTENT_HASH);
  flatbuffers::WriteScalar<uint64_t>(
      field, ModelContentHash(bytes.data(), bytes.size(), size_t(field - bytes.data())));
  return bytes;
}

TEST(StateModelBad, AnImageInAStateModelOrAMissingArrayIsNamed) {
  Model m;
  auto bytes = HandBuiltStateModel(true, true);
  Status s = Model::LoadBytes(bytes.data(), bytes.size(), &m);
  EXPECT_EQ(s.code(), StatusCode::kBadImageSpec);
  EXPECT_STREQ(s.message(), "image: must be empty in a state-input model (state_input is set)");
  bytes = HandBuiltStateModel(false, false);
  s = Model::LoadBytes(bytes.data(), bytes.size(), &m);
  EXPECT_EQ(s.code(), StatusCode::kBadStateInput);
  EXPECT_STREQ(s.message(), "state_input.variance: missing (need 30 values)");
  // The same file with the variance passes the input checks and stops at the
  // (deliberately) empty layer list.
  bytes = HandBuiltStateModel(false, true);
  s = Model::LoadBytes(bytes.data(), bytes.size(), &m);
  EXPECT_EQ(s.code(), StatusCode::kBadLayer);
  EXPECT_STREQ(s.message(), "layers: empty");
}

TEST(StateModelBad, TruncatedOrFlippedStateModelsAreNamedErrors) {
  const auto bytes = BuildModel(StateSpec());
  for (size_t n = 0; n < bytes.size(); n += 97) {
    Model m;
    const Status s = Model::LoadBytes(bytes.data(), n, &m);
    ASSERT_FALSE(s.ok()) << n;
  }
  for (size_t i = 0; i < bytes.size(); i += 61) {
    auto bad = bytes;
    bad[i] ^= 0x5a;
    Model m;
    EXPECT_FALSE(Model::LoadBytes(bad.data(), bad.size(), &m).ok()) << "flip at " << i;
  }
}

}  // namespace
}  // namespace hndp
