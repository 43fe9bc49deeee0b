// `hndp model init`, `hndp inspect`, `hndp infer` end to end, including every
// kind of bad model file (named error, exit 2) and an unsafe model (exit 1).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "run_command.h"
#include "scratch_dir.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hndp/kinematics.h"
#include "hndp/model.h"
#include "hndp/model_builder.h"
#include "hndp/policy.h"

namespace {

using Result = hndp::test::CommandResult;
using hndp::test::Contains;
using hndp::test::ReadFile;

Result Shell(const std::string& cmd) { return hndp::test::RunCommand(cmd); }

void Write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

const char* kHome = "0,-0.785398163,0,-2.35619449,0,1.570796327,0.785398163";

class ModelCli : public ::testing::Test {
 protected:
  static inline std::unique_ptr<hndp::test::ScratchDir> scratch_;
  static std::string P(const std::string& n) { return *scratch_ / n; }
  static Result Hndp(const std::string& args) {
    return Shell("SOURCE_DATE_EPOCH=1765576800 " + std::string(HNDP_EXE) + " " + args);
  }

  static void SetUpTestSuite() {
    scratch_ = std::make_unique<hndp::test::ScratchDir>("hndp_model_cli_test");
    // A camera-sized test image: gradient + a bright disc.
    cv::Mat img(240, 320, CV_8UC3);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const bool disc = (x - 200) * (x - 200) + (y - 90) * (y - 90) < 400;
        img.at<cv::Vec3b>(y, x) =
            disc ? cv::Vec3b(255, 255, 255) : cv::Vec3b(uint8_t(x / 2), uint8_t(y), uint8_t(60));
      }
    ASSERT_TRUE(cv::imwrite(P("scene.png"), img));
  }
  static void TearDownTestSuite() { scratch_.reset(); }
};

TEST_F(ModelCli, InitThenInspectShowsTheNetwork) {
  Result r = Hndp("model init --task scoop --seed 3 --out " + P("scoop.hndp"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "wrote")) << r.out;
  hndp::Model m;
  ASSERT_TRUE(hndp::Model::Load(P("scoop.hndp").c_str(), &m).ok());
  EXPECT_EQ(m.provenance().seed, 3u);
  EXPECT_STREQ(m.provenance().created_utc, "2025-12-12T22:00:00Z");  // SOURCE_DATE_EPOCH

  r = Hndp("inspect " + P("scoop.hndp"));
  ASSERT_EQ(r.code, 0) << r.out;
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016" PRIx64, m.content_hash());
  EXPECT_TRUE(Contains(r.out, hash)) << r.out;
  EXPECT_TRUE(Contains(r.out, "schema v1,")) << r.out;  // an image model needs nothing newer
  EXPECT_TRUE(Contains(r.out, "224x224x3 rgb8")) << r.out;
  EXPECT_TRUE(Contains(r.out, "conv2d 7x7/2 pad 0")) << r.out;
  EXPECT_TRUE(Contains(r.out, "109x109x64")) << r.out;
  EXPECT_TRUE(Contains(r.out, "101x101x32")) << r.out;
  EXPECT_TRUE(Contains(r.out, "NDP, 7 joints x (goal + 10 weights)")) << r.out;
  EXPECT_TRUE(Contains(r.out, "350 points every 0.02 s (7.00 s)")) << r.out;
  EXPECT_TRUE(Contains(r.out, "franka_panda")) << r.out;
  EXPECT_TRUE(Contains(r.out, "2.175")) << r.out;  // j1 velocity limit
  EXPECT_TRUE(Contains(r.out, "arena:")) << r.out;
  EXPECT_TRUE(Contains(r.out, std::to_string(m.arena_bytes()) + " bytes")) << r.out;
  EXPECT_TRUE(Contains(r.out, "seed 3")) << r.out;
}

TEST_F(ModelCli, InspectShowsAStateInputModel) {
  // 30 values: q at 3..9, dq at 12..18; tanh layers; the throwing task's a_z.
  hndp::ModelSpec spec = hndp::StateModelSpec(hndp::PandaRobotSpec(), 30, 3, 12);
  hndp::FillRandomWeights(&spec, 5);
  spec.state.mean[0] = 0.25;
  spec.state.variance[0] = 4;
  spec.state.epsilon = 0;
  spec.head.a_z = 5;
  ASSERT_TRUE(hndp::WriteModelFile(spec, P("state.hndp")).ok());
  const Result r = Hndp("inspect " + P("state.hndp"));
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* line :
       {"input:      state vector of 30 values, x = clamp((s - mean) / sd, -10, 10), sd = "
        "sqrt(var + 0)\n",
        "            the plan starts at q = s[3..9], dq = s[12..18]; per value: mean, sd\n",
        "            s[ 0]         0.25       2   s[ 1]            0       1   s[ 2]",
        "s[ 3] q1         0       1", "s[18] dq7        0       1   s[19]",
        "NDP, 7 joints x (goal + 5 weights); DMP a_x 1 a_z 5 tau 1, 8 sub-step(s) per point",
        "goal = y0 + goal_scale * out",
        "plan:       5 points every 0.05 s (0.25 s), one chunk of a continuing motion"}) {
    EXPECT_TRUE(Contains(r.out, line)) << line << "\n" << r.out;
  }
  // The layer table: dense/tanh, vector shapes from the observation on.
  EXPECT_TRUE(Contains(r.out, "fc1_tanh")) << r.out;
  EXPECT_TRUE(Contains(r.out, "tanh")) << r.out;
  EXPECT_TRUE(Contains(r.out, "30           100")) << r.out;
  EXPECT_TRUE(Contains(r.out, "100          42")) << r.out;
  EXPECT_FALSE(Contains(r.out, "image:")) << r.out;
  EXPECT_TRUE(Contains(r.out, "goal_sc   w_scale")) << r.out;
  // A vanilla-head state model (PPO's per-step actions) scales its plan by traj_scale.
  const Result v =
      Hndp("inspect " + std::string(HNDP_TEST_DATA_DIR) + "/model/v3_state_action.hndp");
  ASSERT_EQ(v.code, 0) << v.out;
  EXPECT_TRUE(Contains(v.out, "head:       vanilla")) << v.out;
  EXPECT_TRUE(Contains(v.out, "j_max   traj_sc")) << v.out;
  EXPECT_FALSE(Contains(v.out, "goal_sc")) << v.out;
  // An image infer on it is a named error, exit 2.
  const Result i = Hndp("infer --model " + P("state.hndp") + " --image " + P("scene.png") +
                        " --joints " + kHome + " --out " + P("state.csv"));
  EXPECT_EQ(i.code, 2) << i.out;
  EXPECT_TRUE(Contains(i.out, "takes a state vector of 30 values, not an image")) << i.out;
  EXPECT_TRUE(Contains(i.out, "[input_kind_mismatch]")) << i.out;
}

TEST_F(ModelCli, InferRunsAStateModelOnAStateVector) {
  hndp::ModelSpec spec = hndp::StateModelSpec(hndp::PandaRobotSpec(), 30, 3, 12);
  hndp::FillRandomWeights(&spec, 7);
  ASSERT_TRUE(hndp::WriteModelFile(spec, P("infer_state.hndp")).ok());
  // q at the Panda's home inside the observation (s[3..9]), dq = s[12..18] at rest.
  std::vector<double> s(30, 0.1);
  const double home[7] = {0, -0.785398163, 0, -2.35619449, 0, 1.570796327, 0.785398163};
  for (int d = 0; d < 7; ++d) s[size_t(3 + d)] = home[d], s[size_t(12 + d)] = 0;
  std::string list;
  for (double v : s) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%s%.17g", list.empty() ? "" : ",", v);
    list += buf;
  }
  const Result r = Hndp("infer --model " + P("infer_state.hndp") + " --state " + list + " --out " +
                        P("state_plan.csv"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "5 points x 7 joints over 0.25 s (state of 30 values")) << r.out;
  // The CSV holds the runtime's plan for that state, to the printed float.
  auto model = std::make_shared<hndp::Model>();
  ASSERT_TRUE(hndp::Model::Load(P("infer_state.hndp").c_str(), model.get()).ok());
  std::unique_ptr<hndp::Policy> policy;
  ASSERT_TRUE(hndp::Policy::Create(model, &policy).ok());
  hndp::TrajectoryView t;
  ASSERT_TRUE(policy->InferState(hndp::StateView{s.data(), int(s.size())}, &t).ok());
  std::istringstream csv(ReadFile(P("state_plan.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "t,j1,j2,j3,j4,j5,j6,j7");
  int rows = 0;
  double moved = 0;
  for (; std::getline(csv, line); ++rows) {
    std::istringstream cells(line);
    std::string cell;
    std::getline(cells, cell, ',');
    EXPECT_NEAR(std::stod(cell), 0.05 * (rows + 1), 1e-9);
    for (int d = 0; d < 7; ++d) {
      std::getline(cells, cell, ',');
      EXPECT_EQ(float(std::stod(cell)), t.q(rows, d)) << "row " << rows << " joint " << d;
      moved = std::max(moved, std::abs(std::stod(cell) - home[d]));
    }
  }
  EXPECT_EQ(rows, 5);
  EXPECT_GT(moved, 1e-6);  // the plan moves: the comparison is not of constants
  // Errors name the flag, exit 2.
  Result e = Hndp("infer --model " + P("infer_state.hndp") + " --state 1,2,3 --out " + P("x.csv"));
  EXPECT_EQ(e.code, 2) << e.out;
  EXPECT_TRUE(Contains(e.out, "--state: the model takes 30 values, got 3")) << e.out;
  e = Hndp("infer --model " + P("infer_state.hndp") + " --out " + P("x.csv"));
  EXPECT_EQ(e.code, 2) << e.out;
  EXPECT_TRUE(Contains(e.out, "give --image and --joints (image models) or --state")) << e.out;
  e = Hndp("infer --model " + P("infer_state.hndp") + " --state " + list + " --joints " + kHome +
           " --out " + P("x.csv"));
  EXPECT_EQ(e.code, 2) << e.out;
  EXPECT_TRUE(Contains(e.out, "--joints: a state model reads q from --state")) << e.out;
}

TEST_F(ModelCli, InitIsDeterministicPerSeed) {
  ASSERT_EQ(Hndp("model init --task pour --seed 9 --out " + P("a.hndp")).code, 0);
  ASSERT_EQ(Hndp("model init --task pour --seed 9 --out " + P("b.hndp")).code, 0);
  ASSERT_EQ(Hndp("model init --task pour --seed 10 --out " + P("c.hndp")).code, 0);
  EXPECT_EQ(ReadFile(P("a.hndp")), ReadFile(P("b.hndp")));
  EXPECT_NE(ReadFile(P("a.hndp")), ReadFile(P("c.hndp")));
}

TEST_F(ModelCli, InitRejectsUnknownTask) {
  Result r = Hndp("model init --task juggle --out " + P("x.hndp"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "hndp: error: --task: 'juggle' is not one of scoop, pour, write"))
      << r.out;
  EXPECT_NE(access(P("x.hndp").c_str(), F_OK), 0);
}

TEST_F(ModelCli, InferWritesASafeTrajectoryCsvAndPlot) {
  ASSERT_EQ(Hndp("model init --task scoop --seed 1 --out " + P("s.hndp")).code, 0);
  Result r = Hndp("infer --model " + P("s.hndp") + " --image " + P("scene.png") + " --joints " +
                  kHome + " --out " + P("traj.csv") + " --plot " + P("traj.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "350 points x 7 joints over 7.00 s")) << r.out;
  EXPECT_TRUE(Contains(r.out, "safety: ok")) << r.out;

  std::ifstream csv(P("traj.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "t,j1,j2,j3,j4,j5,j6,j7");
  int rows = 0;
  double last_t = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 8u) << line;
    ++rows;
    EXPECT_NEAR(v[0], rows * 0.02, 1e-9);
    last_t = v[0];
    for (int d = 0; d < 7; ++d) {
      ASSERT_TRUE(std::isfinite(v[size_t(d + 1)]));
      // A bring-up model: stays within a few centiradians of the start.
      EXPECT_NEAR(v[size_t(d + 1)], hndp::kPandaHome[d], 0.1) << line;
      if (rows == 1) {
        EXPECT_NEAR(v[size_t(d + 1)], hndp::kPandaHome[d], 1e-6);  // starts at q
      }
    }
  }
  EXPECT_EQ(rows, 350);
  EXPECT_NEAR(last_t, 7.0, 1e-9);
  const cv::Mat plot = cv::imread(P("traj.png"));
  ASSERT_FALSE(plot.empty());
  EXPECT_GT(plot.cols, 500);
}

TEST_F(ModelCli, InferWriteModelConvertsColourImagesToGray) {
  ASSERT_EQ(Hndp("model init --task write --seed 2 --out " + P("w.hndp")).code, 0);
  EXPECT_TRUE(Contains(Hndp("inspect " + P("w.hndp")).out, "100x100x1 gray8"));
  Result r = Hndp("infer --model " + P("w.hndp") + " --image " + P("scene.png") + " --joints " +
                  kHome + " --out " + P("w.csv"));
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST_F(ModelCli, InferBadArguments) {
  ASSERT_EQ(Hndp("model init --task scoop --seed 1 --out " + P("s2.hndp")).code, 0);
  Result r = Hndp("infer --model " + P("s2.hndp") + " --image " + P("scene.png") +
                  " --joints 0,0,0 --out " + P("x.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "--joints: the model's robot has 7 joints, got 3 values")) << r.out;
  r = Hndp("infer --model " + P("s2.hndp") + " --image " + P("nope.png") + " --joints " + kHome +
           " --out " + P("x.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "nope.png: missing (or a broken symlink)")) << r.out;
  EXPECT_NE(access(P("x.csv").c_str(), F_OK), 0);
}

TEST_F(ModelCli, UnsafeModelIsRefusedWithViolationsAndNothingWritten) {
  hndp::ModelSpec spec = hndp::DefaultModelSpec(hndp::Task::kScoop, hndp::PandaRobotSpec());
  hndp::FillRandomWeights(&spec, 1);
  spec.head.goal_scale.assign(7, 2000.f);
  ASSERT_TRUE(hndp::WriteModelFile(spec, P("unsafe.hndp")).ok());
  Result r = Hndp("infer --model " + P("unsafe.hndp") + " --image " + P("scene.png") +
                  " --joints " + kHome + " --out " + P("unsafe.csv"));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(Contains(r.out, "hndp: unsafe:")) << r.out;
  EXPECT_TRUE(Contains(r.out, "joint ")) << r.out;
  EXPECT_NE(access(P("unsafe.csv").c_str(), F_OK), 0);
}

TEST_F(ModelCli, BadModelFilesAreNamedErrors) {
  ASSERT_EQ(Hndp("model init --task scoop --seed 4 --out " + P("g.hndp")).code, 0);
  const std::string good = ReadFile(P("g.hndp"));
  hndp::Model m;
  ASSERT_TRUE(hndp::Model::Load(P("g.hndp").c_str(), &m).ok());
  const size_t weight_at =
      size_t(reinterpret_cast<const uint8_t*>(m.layer(2).weights + 100) - m.file_data());

  struct Case {
    std::string name, bytes, expect;
  };
  std::vector<Case> cases;
  cases.push_back({"truncated", good.substr(0, good.size() / 3), "verifier_failed"});
  std::string id = good;
  std::memcpy(&id[4], "ONNX", 4);
  cases.push_back({"identifier", id, "wrong_identifier"});
  std::string flipped = good;
  flipped[weight_at] ^= 0x10;
  cases.push_back({"hash", flipped, "hash_mismatch"});
  cases.push_back({"empty", "", "too_small"});
  {
    hndp::ModelSpec spec = hndp::DefaultModelSpec(hndp::Task::kScoop, hndp::PandaRobotSpec());
    hndp::FillRandomWeights(&spec, 4);
    spec.layers[4].weights[10] = NAN;
    const auto b = hndp::BuildModel(spec);
    cases.push_back({"nan", std::string(b.begin(), b.end()), "non_finite_weight"});
    spec = hndp::DefaultModelSpec(hndp::Task::kScoop, hndp::PandaRobotSpec());
    hndp::FillRandomWeights(&spec, 4);
    spec.schema_version = hndp::kSchemaVersion + 1;
    const auto f = hndp::BuildModel(spec);
    cases.push_back({"future", std::string(f.begin(), f.end()), "future_schema_version"});
  }
  for (const Case& c : cases) {
    const std::string path = P("bad_" + c.name + ".hndp");
    Write(path, c.bytes);
    // Every command that takes a model names a bad one the same way (hndp-run's form).
    const std::string named = "hndp: error: " + path + ": " + c.expect + ": ";
    for (const std::string& command :
         {"inspect " + path,
          "infer --model " + path + " --image " + P("scene.png") + " --joints " + kHome +
              " --out " + P("bad.csv"),
          "eval --task scoop --model " + path + " --split test",
          "stream --model " + path + " --image " + P("scene.png") + " --bus sim",
          "replay --model " + path + " --recording " + P("no_recording")}) {
      const Result r = Hndp(command);
      EXPECT_EQ(r.code, 2) << command << ": " << r.out;
      EXPECT_TRUE(Contains(r.out, named)) << command << ": " << r.out;
    }
  }
  Result r = Hndp("inspect " + P("missing.hndp"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "missing.hndp: io_error: cannot open")) << r.out;
  EXPECT_NE(access(P("bad.csv").c_str(), F_OK), 0);
}

}  // namespace
