// Round trip through the builder and the loader; what Load reports.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "hndp/io/atomic_file.h"
#include "hndp/kinematics.h"
#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "model_test_util.h"
#include "scratch_dir.h"

namespace hndp {
namespace {

TEST(ModelLoad, DefaultScoopModelRoundTrips) {
  ModelSpec spec = test::FullSpec(Task::kScoop, 3);
  spec.created_utc = "2026-12-12T22:00:00Z";
  Model m;
  Status s = test::LoadSpec(spec, &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.schema_version(), 1u);  // uses nothing newer: written as v1
  EXPECT_STREQ(m.name(), "scoop-ndp");
  EXPECT_NE(m.content_hash(), 0u);

  const ImageSpec& im = m.image();
  EXPECT_EQ(im.width, 224);
  EXPECT_EQ(im.height, 224);
  EXPECT_EQ(im.channels, 3);
  EXPECT_EQ(im.format, PixelFormat::kRgb8);
  EXPECT_EQ(im.max_input_width, 4096);

  // Shapes chain as NETWORK.md says: 224 -> 109 -> 105 -> 101, 64 + 7 + 3 = 74 features.
  ASSERT_EQ(m.layer_count(), 13);
  EXPECT_EQ(m.layer(0).kind, LayerKind::kConv2D);
  EXPECT_EQ(m.layer(0).output.h, 109);
  EXPECT_EQ(m.layer(0).output.c, 64);
  EXPECT_EQ(m.layer(2).output.h, 105);
  EXPECT_EQ(m.layer(4).output.w, 101);
  EXPECT_EQ(m.layer(6).kind, LayerKind::kSpatialSoftmax);
  EXPECT_EQ(m.layer(6).output.c, 64);
  EXPECT_EQ(m.layer(7).output.c, 74);
  EXPECT_EQ(m.layer(12).output.c, 7 * 11);
  EXPECT_STREQ(m.layer(2).name, "conv2");
  // 1.876 GFLOP at 224^2 (2 FLOP per MAC), the figure the benchmarks use.
  EXPECT_NEAR(2 * m.total_macs() / 1e9, 1.876, 0.002);
  EXPECT_EQ(m.parameter_count(),
            size_t(64 * 7 * 7 * 3 + 64 + 32 * 5 * 5 * 64 + 32 + 32 * 5 * 5 * 32 + 32 + 1 + 74 * 40 +
                   40 + 40 * 40 + 40 + 40 * 77 + 77));

  const HeadInfo& h = m.head();
  EXPECT_EQ(h.kind, HeadKind::kNdp);
  EXPECT_EQ(h.dof, 7);
  EXPECT_EQ(h.points, 350);
  EXPECT_DOUBLE_EQ(h.control_period, 0.02);
  EXPECT_EQ(h.n_basis, 10);
  EXPECT_EQ(h.outputs, 77);

  const RobotModel panda = PandaRobot();
  ASSERT_EQ(m.robot().dof, 7);
  for (int j = 0; j < 7; ++j) {
    EXPECT_DOUBLE_EQ(m.robot().limits[j].v_max, panda.limits[j].v_max);
    EXPECT_DOUBLE_EQ(m.robot().limits[j].j_max, panda.limits[j].j_max);
    EXPECT_DOUBLE_EQ(m.robot().links[j].d, panda.links[j].d);
  }
  EXPECT_DOUBLE_EQ(m.robot().flange.position[2], panda.flange.position[2]);
  EXPECT_STREQ(m.joint_name(3), "j4");
  EXPECT_STREQ(m.robot_name(), "franka_panda");
  EXPECT_EQ(m.provenance().seed, 3u);
  EXPECT_STREQ(m.provenance().created_utc, "2026-12-12T22:00:00Z");
  EXPECT_STREQ(m.provenance().dataset_id, "random-init");

  // Weights come back bit-exact and 64-byte aligned.
  const LayerInfo& conv2 = m.layer(2);
  ASSERT_EQ(conv2.weight_count, spec.layers[2].weights.size());
  EXPECT_EQ(reinterpret_cast<uintptr_t>(conv2.weights) % 64, 0u);
  for (size_t i = 0; i < conv2.weight_count; i += 997)
    EXPECT_EQ(conv2.weights[i], spec.layers[2].weights[i]);

  // Arena: at least input + two 109x109x64 activations + three 350x7 trajectories.
  const size_t floor_bytes = 4 * (size_t(224) * 224 * 3 + 2 * size_t(109) * 109 * 64 + 3 * 350 * 7);
  EXPECT_GE(m.arena_bytes(), floor_bytes);
  EXPECT_LT(m.arena_bytes(), floor_bytes + 64 * 1024 + 4 * size_t(109) * 109 * 64);
}

TEST(ModelLoad, SameSeedSameBytesOtherSeedOtherBytes) {
  const auto a = BuildModel(test::SmallSpec(11));
  const auto b = BuildModel(test::SmallSpec(11));
  const auto c = BuildModel(test::SmallSpec(12));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(ModelLoad, WriteModeIsGrayAndHundredSquare) {
  Model m;
  ASSERT_TRUE(test::LoadSpec(test::FullSpec(Task::kWrite), &m).ok());
  EXPECT_EQ(m.image().width, 100);
  EXPECT_EQ(m.image().channels, 1);
  EXPECT_EQ(m.image().format, PixelFormat::kGray8);
  EXPECT_EQ(m.layer(4).output.h, 39);  // 100 -> 47 -> 43 -> 39
}

TEST(ModelLoad, ContentHashIsFnv1aOverFileWithHashZeroed) {
  const auto bytes = BuildModel(test::SmallSpec());
  Model m;
  ASSERT_TRUE(Model::LoadBytes(bytes.data(), bytes.size(), &m).ok());
  // Find the stored hash in the file and recompute it independently.
  const uint64_t stored = m.content_hash();
  size_t hole = bytes.size();
  for (size_t i = 0; i + 8 <= bytes.size(); ++i) {
    uint64_t v;
    std::memcpy(&v, &bytes[i], 8);
    if (v == stored) {
      hole = i;
      break;
    }
  }
  ASSERT_LT(hole, bytes.size());
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < bytes.size(); ++i)
    h = (h ^ (i >= hole && i < hole + 8 ? 0 : bytes[i])) * 0x100000001b3ull;
  EXPECT_EQ(h, stored);
}

TEST(ModelLoad, FromFileAndMissingFile) {
  const hndp::test::ScratchDir scratch("hndp_model_load_test");
  const std::filesystem::path dir = scratch.path();
  const std::string path = (dir / "small.hndp").string();
  Status s = WriteModelFile(test::SmallSpec(), path);
  ASSERT_TRUE(s.ok()) << s.message();
  // Atomic write: nothing but the final file is left behind.
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir))
    files += e.path().filename() == "small.hndp" ? 1 : 100;
  EXPECT_EQ(files, 1);
  Model m;
  s = Model::Load(path.c_str(), &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.image().width, 16);

  const std::string missing = (dir / "nope.hndp").string();
  s = Model::Load(missing.c_str(), &m);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(std::string(s.message()).find("nope.hndp"), std::string::npos) << s.message();
  EXPECT_FALSE(m.loaded());
  s = Model::Load(dir.string().c_str(), &m);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_NE(std::string(s.message()).find("not a regular file"), std::string::npos) << s.message();
}

TEST(ModelLoad, WriterRefusesAModelItsRuntimeWouldRefuse) {
  const hndp::test::ScratchDir scratch("hndp_model_refuse_test");
  const std::filesystem::path dir = scratch.path();
  ModelSpec spec = test::SmallSpec();
  spec.layers[0].weights[3] = NAN;
  const std::string path = (dir / "bad.hndp").string();
  Status s = WriteModelFile(spec, path);
  EXPECT_EQ(s.code(), StatusCode::kNonFiniteWeight);
  EXPECT_FALSE(std::filesystem::exists(path));
}

// A model written by schema version 1, checked in: every later runtime must
// keep loading it (schemas/README.md). Regenerate only when the schema version
// changes, as a new file: HNDP_WRITE_TEST_DATA=1 writes it.
TEST(ModelLoad, CheckedInVersion1ModelStillLoads) {
  const std::string path = std::string(HNDP_TEST_DATA_DIR) + "/model/v1_small.hndp";
  if (std::getenv("HNDP_WRITE_TEST_DATA")) {
    ModelSpec spec = test::SmallSpec(2024);
    spec.name = "v1-small";
    spec.created_utc = "2026-12-12T22:00:00Z";
    ASSERT_TRUE(WriteModelFile(spec, path).ok());
  }
  Model m;
  Status s = Model::Load(path.c_str(), &m);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(m.schema_version(), 1u);
  EXPECT_STREQ(m.name(), "v1-small");
  EXPECT_EQ(m.provenance().seed, 2024u);
  EXPECT_EQ(m.image().width, 16);
  EXPECT_EQ(m.layer_count(), 9);
  EXPECT_EQ(m.head().n_basis, 5);
  EXPECT_EQ(m.head().points, 100);
  EXPECT_EQ(m.layer(0).weight_count, size_t(8 * 3 * 3 * 3));
  // What it computes is checked against the network oracle in policy_oracle_test.
}

// The fuzzer's seed corpus (tests/data/model/fuzz_corpus): valid_* files load,
// bad_* files fail with a named error. HNDP_WRITE_TEST_DATA=1 regenerates it.
TEST(ModelLoad, FuzzCorpusSeedsBehave) {
  const std::filesystem::path dir = std::string(HNDP_TEST_DATA_DIR) + "/model/fuzz_corpus";
  if (std::getenv("HNDP_WRITE_TEST_DATA")) {
    auto put = [&](const std::string& name, std::vector<uint8_t> bytes) {
      hndp::io::WriteFileAtomic(
          (dir / name).string(),
          std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
    };
    put("valid_small_rgb.hndp", BuildModel(test::SmallSpec(1)));
    put("valid_small_gray.hndp", BuildModel(test::SmallSpec(2, 1)));
    put("valid_vanilla.hndp", BuildModel(test::VanillaSmallSpec(3)));
    ModelSpec unscaled = test::SmallSpec(4);
    unscaled.head.forcing_scaled = false;
    unscaled.head.substeps = 2;
    put("valid_unscaled_substeps.hndp", BuildModel(unscaled));
    auto good = BuildModel(test::SmallSpec(5));
    put("bad_truncated.hndp",
        std::vector<uint8_t>(good.begin(), good.begin() + long(good.size() / 2)));
    auto id = good;
    std::memcpy(&id[4], "HNDQ", 4);
    put("bad_identifier.hndp", id);
    ModelSpec nan = test::SmallSpec(6);
    nan.layers[0].weights[0] = NAN;
    put("bad_nan.hndp", BuildModel(nan));
    ModelSpec shape = test::SmallSpec(7);
    shape.layers[2].in_channels = 5;
    put("bad_shape.hndp", BuildModel(shape));
    ModelSpec state = StateModelSpec(PandaRobotSpec(), 24, 0, 7, {16, 16});
    FillRandomWeights(&state, 8);
    put("valid_state.hndp", BuildModel(state));
    state.state.joint_velocity_offset = 20;
    put("bad_state_offset.hndp", BuildModel(state));
  }
  int valid = 0, bad = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::ifstream f(e.path(), std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), {});
    Model m;
    const Status s = Model::LoadBytes(bytes.data(), bytes.size(), &m);
    const std::string name = e.path().filename().string();
    if (name.rfind("valid_", 0) == 0) {
      EXPECT_TRUE(s.ok()) << name << ": " << s.message();
      ++valid;
    } else {
      EXPECT_FALSE(s.ok()) << name;
      ++bad;
    }
  }
  EXPECT_GE(valid, 5);
  EXPECT_GE(bad, 5);
}

}  // namespace
}  // namespace hndp
