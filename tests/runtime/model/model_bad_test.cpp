// Malformed models: every one a named error with a message naming the field,
// never a crash or an out-of-bounds read (the sanitizer build runs these).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp_model_generated.h"
#include "model_test_util.h"

namespace hndp {
namespace {

using test::SmallSpec;

Status LoadVec(const std::vector<uint8_t>& bytes, const LoadOptions& o = {}) {
  Model m;
  Status s = Model::LoadBytes(bytes.data(), bytes.size(), &m, o);
  EXPECT_EQ(m.loaded(), s.ok());
  return s;
}

Status LoadSpecStatus(const ModelSpec& spec, const LoadOptions& o = {}) {
  return LoadVec(BuildModel(spec), o);
}

// Message contains `needle` (the field/layer it must name).
#define EXPECT_ERROR(status, expected_code, needle)                                           \
  do {                                                                                        \
    const ::hndp::Status _s = (status);                                                       \
    EXPECT_EQ(_s.code(), expected_code) << StatusCodeName(_s.code()) << ": " << _s.message(); \
    EXPECT_NE(std::string(_s.message()).find(needle), std::string::npos) << _s.message();     \
  } while (0)

// Recomputes the content hash after a deliberate edit, so that the semantic
// check (not the hash) is what catches it.
void Rehash(std::vector<uint8_t>* bytes) {
  auto* t = reinterpret_cast<flatbuffers::Table*>(fb::GetMutableModel(bytes->data()));
  uint8_t* field = t->GetAddressOf(fb::Model::VT_CONTENT_HASH);
  ASSERT_NE(field, nullptr);
  flatbuffers::WriteScalar<uint64_t>(
      field, ModelContentHash(bytes->data(), bytes->size(), size_t(field - bytes->data())));
}

TEST(ModelBad, EmptyAndTiny) {
  EXPECT_ERROR(LoadVec({}), StatusCode::kTooSmall, "too small");
  EXPECT_ERROR(LoadVec({1, 2, 3}), StatusCode::kTooSmall, "3 bytes");
}

TEST(ModelBad, TruncatedAtManyOffsetsIsAlwaysANamedError) {
  const auto bytes = BuildModel(SmallSpec());
  ASSERT_TRUE(LoadVec(bytes).ok());
  int checked = 0;
  for (size_t n = 0; n < bytes.size(); n += (n < 256 ? 1 : 37)) {
    std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + long(n));
    const Status s = LoadVec(cut);
    ASSERT_FALSE(s.ok()) << "truncated to " << n;
    const StatusCode c = s.code();
    EXPECT_TRUE(c == StatusCode::kTooSmall || c == StatusCode::kVerifierFailed ||
                c == StatusCode::kWrongIdentifier || c == StatusCode::kHashMismatch)
        << n << ": " << StatusCodeName(c) << " " << s.message();
    ++checked;
  }
  EXPECT_GT(checked, 400);
}

TEST(ModelBad, ByteFlipsAnywhereAreCaught) {
  const auto bytes = BuildModel(SmallSpec());
  for (size_t i = 0; i < bytes.size(); i += 13) {
    auto bad = bytes;
    bad[i] ^= 0x5a;
    EXPECT_FALSE(LoadVec(bad).ok()) << "flip at " << i;
  }
}

TEST(ModelBad, WrongIdentifier) {
  auto bytes = BuildModel(SmallSpec());
  std::memcpy(&bytes[4], "TFL3", 4);
  EXPECT_ERROR(LoadVec(bytes), StatusCode::kWrongIdentifier, "'TFL3'");
}

TEST(ModelBad, FutureAndMissingSchemaVersion) {
  ModelSpec spec = SmallSpec();
  spec.schema_version = kSchemaVersion + 1;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kFutureSchemaVersion,
               "schema_version " + std::to_string(kSchemaVersion + 1) + " is newer");
  spec.schema_version = 0;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kOldSchemaVersion, "schema_version 0");
}

TEST(ModelBad, WrongHash) {
  auto bytes = BuildModel(SmallSpec());
  Model m;
  ASSERT_TRUE(Model::LoadBytes(bytes.data(), bytes.size(), &m).ok());
  // Change one weight bit (the verifier cannot see it, the hash must).
  const float* w = m.layer(0).weights;
  const size_t at = size_t(reinterpret_cast<const uint8_t*>(w + 5) - m.file_data());
  bytes[at] ^= 1;
  EXPECT_ERROR(LoadVec(bytes), StatusCode::kHashMismatch, "content_hash");
}

TEST(ModelBad, MissingHash) {
  flatbuffers::FlatBufferBuilder fbb;
  auto mean = fbb.CreateVector(std::vector<float>{0.5f});
  auto image = fb::CreateImageSpec(fbb, 8, 8, 1, fb::PixelFormat::Gray8, mean, mean,
                                   fb::ResizePolicy::BilinearStretch, 8, 8);
  auto layers = fbb.CreateVector(std::vector<flatbuffers::Offset<fb::Layer>>{});
  auto dmp = fb::CreateDmpSettings(fbb, fb::ForcingMode::Scaled, 5, 1, 25, 1, 10, 1, 0.02);
  auto head = fb::CreateNdpHead(fbb, dmp);
  auto robot = fb::CreateRobot(fbb);
  auto root = fb::CreateModel(fbb, kSchemaVersion, /*content_hash=*/0, 0, image, layers,
                              fb::Head::NdpHead, head.Union(), robot);
  fb::FinishModelBuffer(fbb, root);
  std::vector<uint8_t> bytes(fbb.GetBufferPointer(), fbb.GetBufferPointer() + fbb.GetSize());
  EXPECT_ERROR(LoadVec(bytes), StatusCode::kMissingHash, "content_hash");
}

TEST(ModelBad, NanAndInfWeights) {
  ModelSpec spec = SmallSpec();
  spec.layers[2].weights[17] = NAN;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kNonFiniteWeight, "layer 2 'conv2'");
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kNonFiniteWeight, "value 17 is NaN");
  spec = SmallSpec();
  spec.layers[6].bias[3] = INFINITY;  // fc1
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kNonFiniteWeight, "'fc1' (dense) bias");
  spec = SmallSpec();
  spec.layers[4].temperature = NAN;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kNonFiniteWeight, "temperature");
  spec = SmallSpec();
  spec.head.goal_scale[2] = NAN;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kNonFiniteWeight, "head.goal_scale");
}

TEST(ModelBad, MismatchedShapes) {
  ModelSpec spec = SmallSpec();
  spec.layers[2].in_channels = 7;  // conv2 after an 8-channel conv1
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kShapeMismatch, "in_channels 7");

  spec = SmallSpec();
  spec.layers[6].in_features = 25;  // fc1 after 16 + 7 + 3 = 26 features
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kShapeMismatch, "'fc1'");

  spec = SmallSpec();  // dense straight after a conv: needs a vector
  spec.layers.erase(spec.layers.begin() + 4, spec.layers.begin() + 6);
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kShapeMismatch, "needs a feature vector");

  spec = SmallSpec();  // head layer too small for dof x (N + 1)
  spec.layers.back() = LayerSpec::Dense("head", 16, 40);
  FillRandomWeights(&spec, 1);
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadHead, "needs 42");

  spec = SmallSpec();
  spec.layers[0].weights.pop_back();
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kWeightCountMismatch, "expected 216");

  spec = SmallSpec();  // kernel bigger than the image
  spec.layers[0] = LayerSpec::Conv("conv1", 3, 8, 17, 1);
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kShapeMismatch, "larger than its padded input");

  spec = SmallSpec();
  spec.layers[0].stride = 0;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadLayer, "stride 0");
}

TEST(ModelBad, ZeroAndAbsurdImageSizes) {
  ModelSpec spec = SmallSpec();
  spec.image.width = 0;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kImageSizeZero, "image.width is 0");
  spec = SmallSpec();
  spec.image.max_input_height = 0;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kImageSizeZero, "image.max_input_height");
  spec = SmallSpec();
  spec.image.height = 1 << 20;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kImageSizeAbsurd, "image.height is 1048576");
  spec = SmallSpec();
  spec.image.max_input_width = 100000;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kImageSizeAbsurd, "image.max_input_width");
}

TEST(ModelBad, ImageSpecInconsistent) {
  ModelSpec spec = SmallSpec();
  spec.image.channels = 1;  // format rgb8
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadImageSpec, "needs 3");
  spec = SmallSpec();
  spec.image.std[1] = 0;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadImageSpec, "std > 0");
}

TEST(ModelBad, ArenaOverConfigurableCap) {
  LoadOptions o;
  o.max_arena_bytes = 1 << 20;
  EXPECT_ERROR(LoadSpecStatus(test::FullSpec(Task::kScoop), o), StatusCode::kArenaOverCap,
               "over the cap of 1048576");
  o.max_arena_bytes = size_t(1) << 30;
  EXPECT_TRUE(LoadSpecStatus(test::FullSpec(Task::kScoop), o).ok());
  // A large but consistent network: refused by the default cap, not by an allocation failure.
  ModelSpec big = SmallSpec();
  big.image.width = big.image.height = 8000;
  big.image.max_input_width = big.image.max_input_height = 8000;
  EXPECT_ERROR(LoadSpecStatus(big), StatusCode::kArenaOverCap, "arena");
}

TEST(ModelBad, FileOverSizeLimit) {
  LoadOptions o;
  o.max_file_bytes = 100;
  EXPECT_ERROR(LoadSpecStatus(SmallSpec(), o), StatusCode::kTooLarge, "over the limit of 100");
}

TEST(ModelBad, MisalignedWeights) {
  ModelSpec spec = SmallSpec();
  spec.misalign_weights_for_tests = true;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kMisalignedWeights, "'conv1' (conv2d) weights");
  // Opt-in: copied into aligned memory at load, same values.
  LoadOptions o;
  o.allow_misaligned_weights = true;
  Model m;
  const auto bytes = BuildModel(spec);
  ASSERT_TRUE(Model::LoadBytes(bytes.data(), bytes.size(), &m, o).ok());
  EXPECT_EQ(reinterpret_cast<uintptr_t>(m.layer(0).weights) % 64, 0u);
  for (size_t i = 0; i < m.layer(0).weight_count; ++i)
    ASSERT_EQ(m.layer(0).weights[i], spec.layers[0].weights[i]);
}

TEST(ModelBad, BadRobot) {
  ModelSpec spec = SmallSpec();
  spec.robot.model.limits[3].q_min = 1;
  spec.robot.model.limits[3].q_max = -1;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadRobot, "robot.limits[3] (j4)");
  spec = SmallSpec();
  spec.robot.model.limits[0].j_max = 0;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadRobot, "j_max 0");
  spec = SmallSpec();
  spec.robot.joint_names.pop_back();
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadRobot, "joint_names has 6");
  spec = SmallSpec();
  spec.robot.model.links[2].d = NAN;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadRobot, "links[2]");
}

TEST(ModelBad, BadHeadSettings) {
  ModelSpec spec = SmallSpec();
  spec.head.n_basis = 1;
  spec.layers.back() = LayerSpec::Dense("head", 16, 14);
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadHead, "n_basis is 1");
  spec = SmallSpec();
  spec.head.control_period = 0;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadHead, "control_period");
  spec = SmallSpec();
  spec.head.tau = -1;
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kBadHead, "tau -1");
  spec = SmallSpec();
  spec.head.weight_scale.resize(3);
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kWeightCountMismatch, "head.weight_scale");
}

TEST(ModelBad, TooManyLayers) {
  ModelSpec spec = SmallSpec();
  for (int i = 0; i < kMaxLayers; ++i)
    spec.layers.insert(spec.layers.begin() + 1, LayerSpec::Relu("r"));
  EXPECT_ERROR(LoadSpecStatus(spec), StatusCode::kTooManyLayers, "limit 64");
}

TEST(ModelBad, SemanticCheckRunsEvenWhenHashIsRecomputed) {
  // An attacker (or a buggy exporter) that fixes the hash still cannot get a
  // non-finite weight past the loader.
  auto bytes = BuildModel(SmallSpec());
  Model m;
  ASSERT_TRUE(Model::LoadBytes(bytes.data(), bytes.size(), &m).ok());
  const size_t at =
      size_t(reinterpret_cast<const uint8_t*>(m.layer(6).weights + 2) - m.file_data());
  const float nan = NAN;
  std::memcpy(&bytes[at], &nan, 4);
  Rehash(&bytes);
  EXPECT_ERROR(LoadVec(bytes), StatusCode::kNonFiniteWeight, "'fc1' (dense) weights: value 2");
}

TEST(ModelBad, StatusNamesAreStable) {
  EXPECT_STREQ(StatusCodeName(StatusCode::kHashMismatch), "hash_mismatch");
  EXPECT_STREQ(StatusCodeName(StatusCode::kArenaOverCap), "arena_over_cap");
  EXPECT_EQ(static_cast<int>(StatusCode::kUnsafeTrajectory), 45);
}

}  // namespace
}  // namespace hndp
