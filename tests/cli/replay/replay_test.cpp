// `hndp replay` on recordings written by hndp-run (simulated drives).
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_command.h"
#include "scratch_dir.h"

#include "hndp/deploy/image_io.h"
#include "hndp/model_builder.h"
#include "hndp/recording.h"

namespace {

using Result = hndp::test::CommandResult;
using hndp::test::Contains;
using hndp::test::ReadFile;

Result Shell(const std::string& cmd) { return hndp::test::RunCommand(cmd); }

class Replay : public ::testing::Test {
 protected:
  static inline std::unique_ptr<hndp::test::ScratchDir> scratch_;

  static std::string Path(const std::string& n) { return *scratch_ / n; }

  static Result Hndp(const std::string& args) { return Shell(std::string(HNDP_EXE) + " " + args); }

  static void SetUpTestSuite() {
    scratch_ = std::make_unique<hndp::test::ScratchDir>("hndp_replay_test");
    hndp::ModelSpec spec = hndp::SmallModelSpec(hndp::PandaRobotSpec());
    hndp::FillRandomWeights(&spec, 5);
    ASSERT_TRUE(hndp::WriteModelFile(spec, Path("m.hndp")).ok());
    // The same model with one parameter changed: the head's bias of the j1
    // goal (+0.05 -> the j1 goal moves by goal_scale * 0.05 = 0.01 rad).
    hndp::ModelSpec perturbed = spec;
    hndp::LayerSpec& head = perturbed.layers.back();
    ASSERT_EQ(head.kind, hndp::LayerKind::kDense);
    head.bias[0] += 0.05f;
    ASSERT_TRUE(hndp::WriteModelFile(perturbed, Path("perturbed.hndp")).ok());

    // Two scenes, one recording with a run for each.
    WritePng(Path("a.png"), 0);
    WritePng(Path("b.png"), 1);
    for (const char* img : {"a.png", "b.png"}) {
      const Result r = Shell(std::string(HNDP_RUN_EXE) + " --quiet --model " + Path("m.hndp") +
                             " --image " + Path(img) + " --bus sim --record " + Path("rec"));
      ASSERT_EQ(r.code, 0) << r.out;
    }
  }

  static void TearDownTestSuite() { scratch_.reset(); }

  static void WritePng(const std::string& path, int variant);
};

void Replay::WritePng(const std::string& path, int variant) {
  // 32x24 RGB: a bright blob (left or right) on a gradient.
  hndp::deploy::Image im;
  im.width = 32;
  im.height = 24;
  im.channels = 3;
  const int cx = variant ? 8 : 22;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const bool blob = (x - cx) * (x - cx) + (y - 12) * (y - 12) < 20;
        im.pixels.push_back(uint8_t(blob ? 240 - 50 * c : (x * 3 + y * 2 + c * 20) & 255));
      }
  std::vector<uint8_t> png;
  std::string error;
  ASSERT_TRUE(hndp::deploy::EncodePng(im, &png, &error)) << error;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
}

TEST_F(Replay, SameModelPasses) {
  const Result r = Hndp("replay --model " + Path("m.hndp") + " --recording " + Path("rec") +
                        " --junit " + Path("same.xml"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "PASS " + Path("rec") + "/run-0001")) << r.out;
  EXPECT_TRUE(Contains(r.out, "PASS " + Path("rec") + "/run-0002\n"))
      << r.out;  // no trailing blanks
  EXPECT_FALSE(Contains(r.out, " \n")) << r.out;
  EXPECT_TRUE(Contains(r.out, "max |diff| 0.0e+00 rad"))
      << r.out;  // same model, same CPU: bit for bit
  EXPECT_TRUE(Contains(r.out, "sim drives done (125 cycles")) << r.out;
  EXPECT_TRUE(Contains(r.out, "summary: 2 runs: 2 passed, 0 failed, 0 skipped -> ok")) << r.out;
  const std::string xml = ReadFile(Path("same.xml"));
  EXPECT_TRUE(Contains(xml, "tests=\"2\" failures=\"0\" skipped=\"0\"")) << xml;
  EXPECT_TRUE(Contains(xml, "<testcase classname=\"" + Path("rec") + "\" name=\"run-0001\""))
      << xml;
}

TEST_F(Replay, PerturbedModelFailsWithAReadableDiff) {
  const Result r = Hndp("replay --model " + Path("perturbed.hndp") + " --recording " + Path("rec") +
                        " --junit " + Path("perturbed.xml") + " --plots " + Path("plots"));
  ASSERT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(
      Contains(r.out, "FAIL " + Path("rec") + "/run-0001  regression: 1 joint over 1e-03 rad"))
      << r.out;
  // Only j1 moved; its goal by ~0.01 rad, so the largest difference is near the end.
  const size_t at = r.out.find("j1   max |diff| ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double diff = std::strtod(r.out.c_str() + at + 16, nullptr);
  EXPECT_GT(diff, 5e-3) << r.out;
  EXPECT_LE(diff, 0.0101) << r.out;
  EXPECT_FALSE(Contains(r.out, "j2   max |diff|")) << r.out;
  EXPECT_TRUE(Contains(r.out, "recorded with model")) << r.out;
  EXPECT_TRUE(Contains(r.out, "summary: 2 runs: 0 passed, 2 failed, 0 skipped -> REGRESSION"))
      << r.out;
  const std::string xml = ReadFile(Path("perturbed.xml"));
  EXPECT_TRUE(Contains(xml, "tests=\"2\" failures=\"2\"")) << xml;
  EXPECT_TRUE(Contains(xml, "<failure message=\"regression: 1 joint over 1e-03 rad")) << xml;
  struct stat st;
  EXPECT_EQ(::stat((Path("plots") + "/rec_run-0001.png").c_str(), &st), 0) << "plot missing";
}

TEST_F(Replay, ToleranceIsTheThreshold) {
  const Result r = Hndp("replay --model " + Path("perturbed.hndp") + " --recording " + Path("rec") +
                        " --tolerance 0.05 --no-stream");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "2 passed")) << r.out;
}

TEST_F(Replay, UnapprovedRunsAreSkipped) {
  ASSERT_EQ(Shell("rm -rf '" + Path("rec_unsafe") + "'").code, 0);
  const Result run =
      Shell(std::string(HNDP_RUN_EXE) + " --quiet --model " + Path("m.hndp") + " --image " +
            Path("a.png") + " --limit-scale 0.001 --record " + Path("rec_unsafe"));
  ASSERT_EQ(run.code, 1) << run.out;
  const Result r = Hndp("replay --model " + Path("m.hndp") + " --recording " + Path("rec_unsafe"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(
      Contains(r.out, "SKIP " + Path("rec_unsafe") + "/run-0001  recorded run was not approved"))
      << r.out;
}

TEST_F(Replay, CorruptedRecordingIsANamedError) {
  const std::string bad = Path("rec_bad");
  ASSERT_EQ(Shell("rm -rf '" + bad + "' && cp -r '" + Path("rec") + "' '" + bad + "'").code, 0);
  // Drop the last column of the trajectory's second data row (line 3).
  ASSERT_EQ(Shell("sed -i '3s/,[^,]*$//' '" + bad + "/run-0002/trajectory.csv'").code, 0);
  Result r = Hndp("replay --model " + Path("m.hndp") + " --recording " + Path("rec") + " " + bad);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Contains(
      r.out, "hndp: error: wrong_column_count: " + bad +
                 "/run-0002/trajectory.csv:3: 7 columns, expected 8 (t,j1,j2,j3,j4,j5,j6,j7)"))
      << r.out;
  EXPECT_FALSE(Contains(r.out, "PASS"))
      << "nothing is replayed before every recording has been checked";

  ASSERT_EQ(Shell("rm -rf '" + bad + "' && cp -r '" + Path("rec") + "' '" + bad + "' && rm '" +
                  bad + "/run-0001/image.png'")
                .code,
            0);
  r = Hndp("replay --model " + Path("m.hndp") + " --recording " + bad);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Contains(r.out, "hndp: error: missing_file: " + bad + "/run-0001/image.png: missing"))
      << r.out;

  ASSERT_EQ(Shell("rm -rf '" + bad + "' && cp -r '" + Path("rec") + "' '" + bad +
                  "' && echo '{' > '" + bad + "/recording.json'")
                .code,
            0);
  r = Hndp("replay --model " + Path("m.hndp") + " --recording " + bad);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Contains(r.out, "hndp: error: bad_json: " + bad + "/recording.json: parse error"))
      << r.out;
}

TEST_F(Replay, ModelForAnotherRobotIsRefused) {
  hndp::RobotSpec robot = hndp::PandaRobotSpec();
  robot.joint_names[0] = "shoulder";
  hndp::ModelSpec spec = hndp::SmallModelSpec(robot);
  hndp::FillRandomWeights(&spec, 5);
  ASSERT_TRUE(hndp::WriteModelFile(spec, Path("other.hndp")).ok());
  const Result r = Hndp("replay --model " + Path("other.hndp") + " --recording " + Path("rec"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Contains(r.out, "not the same robot")) << r.out;
}

TEST_F(Replay, ACorruptModelIsNamedOnce) {
  ASSERT_EQ(Shell("head -c 2000 '" + Path("m.hndp") + "' > '" + Path("cut.hndp") + "'").code, 0);
  const Result r = Hndp("replay --model " + Path("cut.hndp") + " --recording " + Path("rec"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(
      Contains(r.out, "hndp: error: " + Path("cut.hndp") + ": verifier_failed: FlatBuffers"))
      << r.out;
  EXPECT_EQ(r.out.find("cut.hndp"), r.out.rfind("cut.hndp")) << r.out;
}

}  // namespace
