// `hndp dmp rollout | fit | example-demo` as a user runs them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "hndp/dmp.h"
#include "hndp/trainer/demo_csv.h"
#include "hndp/trainer/dmp_params_json.h"
#include "scratch_dir.h"

namespace hndp::trainer {
namespace {

namespace fs = std::filesystem;

struct CliResult {
  int code;
  std::string out, err;
};

class DmpCli : public testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<hndp::test::ScratchDir>(
        "hndp_dmp_cli_" +
        std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
  }
  void TearDown() override { scratch_.reset(); }

  std::string P(const std::string& name) const { return *scratch_ / name; }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(P(name)) << text;
  }
  static std::string Slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  CliResult Hndp(const std::string& args) const {
    const std::string out = P("stdout.txt"), err = P("stderr.txt");
    const std::string cmd = std::string(HNDP_EXE) + " " + args + " >" + out + " 2>" + err;
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
  }
  std::unique_ptr<hndp::test::ScratchDir> scratch_;
};

TEST_F(DmpCli, RolloutOfAGoldenFileMatchesTheReference) {
  const std::string golden = std::string(HNDP_TEST_DATA_DIR) + "/dmp_golden/dof3_n8_t200_dy0.json";
  const CliResult r = Hndp("dmp rollout --params " + golden + " --out " + P("y.csv"));
  ASSERT_EQ(r.code, 0) << r.err;
  const Demo y = ReadDemoCsv(P("y.csv"));  // k as time, y_* columns
  ASSERT_EQ(y.rows(), 200);
  ASSERT_EQ(y.dof(), 3);
  EXPECT_EQ(Slurp(P("y.csv")).substr(0, 49), "k,y_0,y_1,y_2,dy_0,dy_1,dy_2,ddy_0,ddy_1,ddy_2\n1,");
  const DmpParams p = ReadDmpParamsJson(golden);
  std::vector<double> ref(600);
  DmpIntegrate<double>(p.settings, p.w.data(), p.goal.data(), p.y0.data(), p.dy0.data(), ref.data(),
                       nullptr, nullptr);
  for (size_t i = 0; i < ref.size(); ++i) EXPECT_NEAR(y.q[i], ref[i], 1e-8);
}

TEST_F(DmpCli, FitWritesParamsThatRollOutToTheDemoAndAPlot) {
  ASSERT_EQ(Hndp("dmp example-demo --out " + P("demo.csv")).code, 0);
  const CliResult r = Hndp("dmp fit --demo " + P("demo.csv") +
                           " --basis 12 --forcing unscaled --points 200 --out " + P("p.json") +
                           " --plot " + P("fit.png") + " --report");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("rmse [rad]"), std::string::npos);
  EXPECT_NE(r.out.find("ceres, worst of 7 fits (j"), std::string::npos) << r.out;
  const size_t last = r.out.find("joint 6:\n");  // --report: every joint's FullReport
  ASSERT_NE(last, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Solver Summary", last), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(P("fit.png")));
  const DmpParams p = ReadDmpParamsJson(P("p.json"));
  EXPECT_EQ(p.settings.points, 200);
  EXPECT_EQ(p.settings.n_basis, 12);
  EXPECT_EQ(p.settings.forcing, ForcingMode::kUnscaled);
  ASSERT_EQ(Hndp("dmp rollout --params " + P("p.json") + " --out " + P("y.csv")).code, 0);
  const Demo demo = ReadDemoCsv(P("demo.csv")), y = ReadDemoCsv(P("y.csv"));
  const std::vector<double> target = ResampleDemo(demo, 200);
  double worst = 0;
  for (size_t i = 0; i < target.size(); ++i) worst = std::max(worst, std::abs(y.q[i] - target[i]));
  EXPECT_LT(worst, 0.01);
}

// Bad demo files: exit 2, one line "hndp: error: <file>:<line>: ...", nothing written.
TEST_F(DmpCli, BadDemoFilesGiveOneLineErrorsAndWriteNothing) {
  const struct {
    const char* name;
    const char* text;
    const char* message;
  } cases[] = {
      {"empty.csv", "", ": empty file"},
      {"missing_col.csv", "t,j1,j2\n0,1,2\n0.1,1\n0.2,1,2\n", ":3: expected 3 columns, found 2"},
      {"nan.csv", "t,j1\n0,1\n0.1,nan\n0.2,1\n",
       ":3: column 2 'j1' is not a finite decimal number ('nan')"},
      {"time.csv", "t,j1\n0,1\n0.2,1\n0.1,1\n", ":4: t = 0.1 is not greater than the previous"},
      {"short.csv", "t,j1\n0,1\n0.1,1\n", ": 2 data rows; a demo needs at least 3"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    Write(c.name, c.text);
    const CliResult r = Hndp("dmp fit --demo " + P(c.name) + " --basis 5 --out " + P("p.json") +
                             " --plot " + P("fit.png"));
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind("hndp: error: " + P(c.name) + c.message, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(P("p.json")));
    EXPECT_FALSE(fs::exists(P("fit.png")));
  }
}

TEST_F(DmpCli, BadOptionsAndParamFilesAreRejected) {
  ASSERT_EQ(Hndp("dmp example-demo --out " + P("demo.csv")).code, 0);
  CliResult r = Hndp("dmp fit --demo " + P("demo.csv") + " --robust huber:-1 --out " + P("p.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("robust loss 'huber:-1'"), std::string::npos) << r.err;
  r = Hndp("dmp fit --demo " + P("demo.csv") + " --basis 1 --out " + P("p.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("n_basis must be >= 2"), std::string::npos) << r.err;
  Write("limits.json", R"({"q_min": [-1, -1], "q_max": [1, 1]})");
  r = Hndp("dmp fit --demo " + P("demo.csv") + " --limits " + P("limits.json") + " --out " +
           P("p.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("limits.json: field 'q_min' must be an array of 7 numbers"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(P("p.json")));
  Write("bad.json", R"({"dof": 1, "n_basis": 3, "substeps": 10})");
  r = Hndp("dmp rollout --params " + P("bad.json") + " --out " + P("y.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.json: missing field 'a_x'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(P("y.csv")));
}

// An --out into a folder that does not exist is bad input named before any
// work (exit 2), not a failed write after it (exit 3).
TEST_F(DmpCli, OutputIntoAMissingFolderIsBadInputNamingTheFlag) {
  const std::string golden = std::string(HNDP_TEST_DATA_DIR) + "/dmp_golden/dof3_n8_t200_dy0.json";
  const std::string out = P("missing/y.csv");
  for (const std::string& command :
       {"dmp rollout --params " + golden + " --out " + out, "dmp example-demo --out " + out}) {
    SCOPED_TRACE(command);
    const CliResult r = Hndp(command);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err,
              "hndp: error: --out " + out + ": the folder " + P("missing") + " does not exist\n");
    EXPECT_FALSE(fs::exists(P("missing")));
  }
}

}  // namespace
}  // namespace hndp::trainer
