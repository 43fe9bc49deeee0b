// `hndp eval --model` end to end: a bring-up model (random weights, it barely
// moves) must fail every held-out scooping scene for the judge's reasons, and
// the plots must be written; a broken model file is a one-line named error.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "run_command.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using Result = hndp::test::CommandResult;

Result RunHndp(const std::string& args) {
  return hndp::test::RunCommand(std::string(HNDP_EXE) + " " + args);
}

TEST(EvalCli, BringUpModelFailsEveryHeldOutScoopWithReasonsAndPlots) {
  const fs::path dir = fs::path(HNDP_BINARY_DIR) / "tests" / "eval_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string model = (dir / "m.hndp").string();
  ASSERT_EQ(RunHndp("model init --task scoop --seed 3 --out " + model).code, 0);

  const Result r = RunHndp("eval --task scoop --model " + model +
                           " --split test --trials 1 --plots " + (dir / "plots").string());
  ASSERT_EQ(r.code, 0) << r.out;
  // 10 held-out bowl locations, one trial each; a model that holds still never scoops.
  EXPECT_NE(r.out.find("scoop test: 0/10 succeeded = 0% (95% CI 0-28%, Wilson)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("FAILURE - "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RMS jerk"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "plots" / "test-00-0_joints.png"));
  EXPECT_TRUE(fs::exists(dir / "plots" / "test-09-0_outcome.png"));
}

TEST(EvalCli, BrokenModelIsANamedError) {
  const fs::path dir = fs::path(HNDP_BINARY_DIR) / "tests" / "eval_cli_bad";
  fs::create_directories(dir);
  const std::string model = (dir / "bad.hndp").string();
  std::ofstream(model, std::ios::binary) << "not a model at all";
  const Result r = RunHndp("eval --task scoop --model " + model + " --split test");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("hndp: error: " + model + ": model: "), std::string::npos) << r.out;
}

TEST(EvalCli, ModelAndTrajectoriesAreExclusive) {
  const Result r = RunHndp("eval --task scoop --model a.hndp --trajectories d");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("either --model or --trajectories"), std::string::npos) << r.out;
}

}  // namespace
