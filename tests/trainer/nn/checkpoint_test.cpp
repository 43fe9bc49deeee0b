// Checkpoints: exact round trip (parameters, Adam state, metadata), resuming
// gives the same bytes as not stopping, the checksum is the one kept files
// carry, and damaged files are refused with a message naming the file.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "hndp/kinematics.h"
#include "hndp/trainer/nn/checkpoint.h"
#include "scratch_dir.h"

namespace hndp::trainer::nn {
namespace {

NetworkSpec Spec() {
  NetworkSpec s = DefaultNetworkSpec(PandaRobot(), 12, 12, 1, 10, 3);
  s.convs = {{3, 3, 2, 0}};
  s.hidden = {5};
  return s;
}

// Fake "training": gradient = parameters, so the trajectory depends on the state.
void Steps(Network<float>& net, Adam& adam, int n) {
  for (int i = 0; i < n; ++i) {
    std::vector<float> g = net.parameters();
    for (float& v : g) v = v * 0.5f + 0.01f;
    adam.Step(net.parameters().data(), g.data());
  }
}

TEST(Checkpoint, RoundTripAndResumeAreExact) {
  Network<float> a(Spec());
  a.Initialize(3);
  Adam adam_a(a.parameter_count(), AdamOptions{1e-2});
  Steps(a, adam_a, 5);
  const hndp::test::ScratchDir dir("checkpoint_test");
  const std::string path = dir / "roundtrip.ckpt";
  SaveCheckpoint(path, MakeCheckpoint(a, &adam_a, {{"epoch", 5}, {"round", 2}}));
  const Checkpoint c = LoadCheckpoint(path);
  EXPECT_EQ(c.meta.at("epoch"), 5);
  EXPECT_EQ(nlohmann::json(c.spec), nlohmann::json(a.spec()));
  Adam adam_b(a.parameter_count(), AdamOptions{1e-2});
  Network<float> b = NetworkFromCheckpoint(c, &adam_b);
  EXPECT_EQ(adam_b.steps(), 5);
  Steps(a, adam_a, 4);
  Steps(b, adam_b, 4);
  EXPECT_EQ(0, std::memcmp(a.parameters().data(), b.parameters().data(),
                           a.parameters().size() * sizeof(float)));
  // Saving the same state twice gives the same bytes.
  const std::string again = dir / "again.ckpt";
  SaveCheckpoint(path, MakeCheckpoint(a, &adam_a, {{"epoch", 9}}));
  SaveCheckpoint(again, MakeCheckpoint(b, &adam_b, {{"epoch", 9}}));
  std::ifstream f1(path, std::ios::binary), f2(again, std::ios::binary);
  const std::string s1((std::istreambuf_iterator<char>(f1)), {}),
      s2((std::istreambuf_iterator<char>(f2)), {});
  EXPECT_EQ(s1, s2);
}

void ExpectLoadError(const std::string& path, const std::string& bytes, const std::string& what) {
  {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
  }
  try {
    LoadCheckpoint(path);
    ADD_FAILURE() << "loaded a bad checkpoint (" << what << ")";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(Checkpoint, RefusesDamagedFiles) {
  Network<float> net(Spec());
  net.Initialize(1);
  const hndp::test::ScratchDir dir("checkpoint_test");
  const std::string path = dir / "damaged.ckpt";
  SaveCheckpoint(path, MakeCheckpoint(net, nullptr));
  std::ifstream in(path, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), {});
  in.close();
  // The trailing checksum is FNV-1a 64 from the basis version 1 has always
  // used (a digit short of FNV's): the files kept so far must go on loading.
  uint64_t h = 1469598103934665603ull, stored = 0;
  for (size_t i = 0; i + 8 < good.size(); ++i) h = (h ^ uint8_t(good[i])) * 1099511628211ull;
  std::memcpy(&stored, good.data() + good.size() - 8, 8);
  EXPECT_EQ(stored, h);
  ExpectLoadError(path, "PNG....", "bad magic");
  ExpectLoadError(path, good.substr(0, good.size() / 2), "checksum");
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  ExpectLoadError(path, flipped, "checksum");
  std::remove(path.c_str());  // a missing file is named too
  try {
    LoadCheckpoint(path);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace hndp::trainer::nn
