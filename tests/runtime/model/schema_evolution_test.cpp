// What a runtime of schema v1 does with the files this one writes. The v1
// schema (tests/data/model/schema_v1.fbs) is compiled here into a v1 reader;
// a v1 runtime checks, in order: identifier, FlatBuffers Verifier, then
// schema_version <= 1. schemas/README.md rule 3 demands that a file using a
// new kind reaches that last check and fails it (future_schema_version), i.e.
// that the old Verifier still accepts it: an old runtime must refuse a new
// model clearly, never misread it.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "model_test_util.h"
#include "schema_v1_generated.h"

namespace hndp {
namespace {

constexpr uint32_t kVersion1 = 1;  // kSchemaVersion of a v1 runtime

std::vector<uint8_t> ReadFile(const std::string& name) {
  std::ifstream f(std::string(HNDP_TEST_DATA_DIR) + "/model/" + name, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), {});
}

// A v1 runtime's verdict on `bytes` before any semantic check.
void ExpectVersion1ReaderRefusesByVersion(const std::vector<uint8_t>& bytes, const char* what) {
  ASSERT_GT(bytes.size(), 8u) << what;
  EXPECT_TRUE(flatbuffers::BufferHasIdentifier(bytes.data(), fb_v1::ModelIdentifier())) << what;
  flatbuffers::Verifier verifier(bytes.data(), bytes.size());
  EXPECT_TRUE(fb_v1::VerifyModelBuffer(verifier)) << what << ": a v1 runtime would say "
                                                  << "verifier_failed, not future_schema_version";
  const fb_v1::Model* m = fb_v1::GetModel(bytes.data());
  EXPECT_LE(m->schema_version(), kSchemaVersion) << what;
  EXPECT_GT(m->schema_version(), kVersion1) << what << ": a v1 runtime would go on reading it";
}

TEST(SchemaEvolution, AVersion1RuntimeRefusesVersion2FilesByTheirVersion) {
  ExpectVersion1ReaderRefusesByVersion(ReadFile("v2_state.hndp"), "v2_state.hndp");
  ExpectVersion1ReaderRefusesByVersion(ReadFile("v2_small.hndp"), "v2_small.hndp");
  ExpectVersion1ReaderRefusesByVersion(ReadFile("v3_state_action.hndp"), "v3_state_action.hndp");
  ModelSpec state = StateModelSpec(PandaRobotSpec(), 24, 0, 7, {16});
  FillRandomWeights(&state, 3);
  ExpectVersion1ReaderRefusesByVersion(BuildModel(state), "a state model built now");
  ModelSpec tanh = test::SmallSpec(4);
  tanh.layers.insert(tanh.layers.end() - 1, LayerSpec::Tanh("squash"));
  ExpectVersion1ReaderRefusesByVersion(BuildModel(tanh), "an image model with a tanh built now");
}

TEST(SchemaEvolution, AVersion1RuntimeReadsImageModelsWrittenNow) {
  // A model that uses nothing v2 is written as v1 (RequiredSchemaVersion), so
  // a robot cell still on a v1 runtime runs a model trained today.
  const ModelSpec spec = test::SmallSpec(4);
  EXPECT_EQ(RequiredSchemaVersion(spec), 1u);
  const std::vector<uint8_t> bytes = BuildModel(spec);
  flatbuffers::Verifier verifier(bytes.data(), bytes.size());
  ASSERT_TRUE(fb_v1::VerifyModelBuffer(verifier));
  const fb_v1::Model* old_view = fb_v1::GetModel(bytes.data());
  EXPECT_EQ(old_view->schema_version(), kVersion1);
  Model now;
  ASSERT_TRUE(Model::LoadBytes(bytes.data(), bytes.size(), &now).ok());
  ASSERT_EQ(old_view->layers()->size(), uint32_t(now.layer_count()));
  for (uint32_t i = 0; i < old_view->layers()->size(); ++i)
    EXPECT_LE(static_cast<int>(old_view->layers()->Get(i)->op_type()),
              static_cast<int>(fb_v1::LayerOp::MAX))
        << "layer " << i;
}

TEST(SchemaEvolution, WhatAVersion1ReaderWouldHaveSeenInAStateModel) {
  // Had it not checked the version: an empty image and a layer op it does
  // not know (its loader's "unknown op 6"), never a plausible network.
  const std::vector<uint8_t> bytes = ReadFile("v2_state.hndp");
  flatbuffers::Verifier verifier(bytes.data(), bytes.size());
  ASSERT_TRUE(fb_v1::VerifyModelBuffer(verifier));
  const fb_v1::Model* m = fb_v1::GetModel(bytes.data());
  ASSERT_NE(m->image(), nullptr);
  EXPECT_EQ(m->image()->width(), 0u);
  EXPECT_EQ(m->image()->mean(), nullptr);
  ASSERT_NE(m->layers(), nullptr);
  EXPECT_EQ(static_cast<int>(m->layers()->Get(1)->op_type()), 6);  // Tanh, appended in v2
  EXPECT_GT(static_cast<int>(m->layers()->Get(1)->op_type()),
            static_cast<int>(fb_v1::LayerOp::MAX));
}

TEST(SchemaEvolution, Version1FilesReadTheSameThroughBothSchemas) {
  const std::vector<uint8_t> bytes = ReadFile("v1_small.hndp");
  flatbuffers::Verifier verifier(bytes.data(), bytes.size());
  ASSERT_TRUE(fb_v1::VerifyModelBuffer(verifier));
  const fb_v1::Model* old_view = fb_v1::GetModel(bytes.data());
  Model now;
  ASSERT_TRUE(Model::LoadBytes(bytes.data(), bytes.size(), &now).ok());
  EXPECT_EQ(now.input_kind(), InputKind::kImage);
  EXPECT_EQ(old_view->schema_version(), now.schema_version());
  EXPECT_EQ(old_view->image()->width(), uint32_t(now.image().width));
  ASSERT_EQ(old_view->layers()->size(), uint32_t(now.layer_count()));
  const auto* w = old_view->layers()->Get(0)->op_as_Conv2D()->weights();
  ASSERT_EQ(w->size(), now.layer(0).weight_count);
  for (uint32_t i = 0; i < w->size(); ++i) ASSERT_EQ(w->Get(i), now.layer(0).weights[i]) << i;
}

}  // namespace
}  // namespace hndp
