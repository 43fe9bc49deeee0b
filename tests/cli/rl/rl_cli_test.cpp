// `hndp rl` and `hndp bench rl` end to end at tiny budgets.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "run_command.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;

using hndp::test::Contains;
using Result = hndp::test::CommandResult;

Result RunHndp(const std::string& args) {
  return hndp::test::RunCommand(std::string(HNDP_EXE) + " " + args);
}

TEST(RlCli, TrainResumeEvalAndFrames) {
  const hndp::test::ScratchDir scratch("rl_cli_train");
  const fs::path run = scratch / "ndp";
  const std::string base =
      "rl train --task throw --method ndp --steps 1000 --seed 2 "
      "--eval-episodes 3 --out " +
      run.string();
  Result r = RunHndp(base);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "ndp on throw, 1000 env steps, seed 2, 2 chunks")) << r.out;
  // The progress line: steps, rate, evaluation success and return, ETA.
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex(R"(\[1/2\] 500/1000 steps  50%  \d+ steps/s  eval success \d+% return )"
                        R"(-?[0-9.]+  train success \d+%  ETA \d+m\d\ds)")))
      << r.out;
  EXPECT_TRUE(Contains(
      r.out, "wrote " + run.string() + "/run.json, log.jsonl, checkpoint.bin, policy.hndp"))
      << r.out;
  for (const char* f : {"run.json", "log.jsonl", "checkpoint.bin", "policy.hndp"})
    EXPECT_TRUE(fs::exists(run / f)) << f;

  // Again without --resume: refused, the run kept.
  r = RunHndp(base);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(
      r.out, "hndp: error: " + run.string() + " holds a run (run.json): --resume continues it"))
      << r.out;
  // --resume of a finished run trains nothing and reports the last row.
  r = RunHndp("rl train --resume --out " + run.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "(resumed at chunk 2)")) << r.out;
  EXPECT_FALSE(Contains(r.out, "[2/2]")) << r.out;
  r = RunHndp("rl train --resume --steps 5000 --out " + run.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(Contains(r.out, "run.json: steps is 1000, the command asks for 5000")) << r.out;

  // Evaluation of the exported policy through the runtime, with frames.
  const fs::path frames = run / "frames";
  fs::create_directories(frames);
  r = RunHndp("rl eval --model " + (run / "policy.hndp").string() +
              " --episodes 5 --context-seed 9 --frames " + frames.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex(R"(on throw: success \d/5 = [0-9.]+ % \[95% CI [0-9.]+, [0-9.]+\] )"
                        R"(\(Wilson\), mean return [0-9.]+; contexts seed 9)")))
      << r.out;
  EXPECT_TRUE(Contains(r.out, "plans 50, flagged by the runtime's safety check")) << r.out;
  EXPECT_TRUE(fs::exists(frames / "frame_050.png"));
  EXPECT_TRUE(fs::exists(frames / "sheet.png"));
}

TEST(RlCli, OneLineErrorsForBadInput) {
  const hndp::test::ScratchDir scratch("rl_cli_errors");
  const fs::path d = scratch / "run";
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"rl train --task throw --method ndp --steps 300000000 --out " + d.string(),
       "hndp: error: steps 300000000 is outside [500, 200000000]"},
      {"rl train --task juggle --out " + d.string(),
       "hndp: error: task 'juggle' is unknown (throw, pick, catch)"},
      {"rl train --method sac --out " + d.string(),
       "hndp: error: --method: unknown method 'sac' (hndp, ndp, ppo, dnc, mppo)"},
      {"rl train --task throw", "hndp: error: --out DIR is required"},
      {"rl train --resume --out " + (d / "none").string(),
       "hndp: error: " + (d / "none").string() + "/run.json: no run here to resume"},
      {"rl eval --model " + (d / "no.hndp").string(), "hndp: error: " + (d / "no.hndp").string()},
      {"rl eval --model x.hndp --episodes 1000000",
       "hndp: error: --episodes 1000000 is outside [1, 100000]"},
      {"bench rl --seeds 101 --out " + d.string(), "hndp: error: --seeds 101 is outside [1, 100]"},
      {"bench rl --tasks throw,fly --out " + d.string(),
       "hndp: error: --tasks: unknown task 'fly' (throw, pick, catch)"},
      {"bench rl --steps 0 --out " + d.string(),
       "hndp: error: steps 0 is outside [500, 200000000]"},
  };
  for (const Case& c : cases) {
    const Result r = RunHndp(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_TRUE(Contains(r.out, c.message)) << c.args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.args << "\n" << r.out;
  }
  EXPECT_FALSE(fs::exists(d / "run.json"));
}

// A tiny Fig. 7: two methods, two seeds, one task; it runs and writes its files.
TEST(RlCli, BenchRlWritesFigureAndTable) {
  const hndp::test::ScratchDir scratch("rl_cli_bench");
  const fs::path d = scratch / "bench";
  const Result r = RunHndp(
      "bench rl --tasks pick --methods ndp,ppo --seeds 2 --steps 1000 "
      "--eval-episodes 2 --out " +
      d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(Contains(r.out, "| pick | ndp |")) << r.out;
  EXPECT_TRUE(Contains(r.out, "| pick | ppo |")) << r.out;
  EXPECT_TRUE(fs::exists(d / "fig7_pick.png"));
  EXPECT_TRUE(fs::exists(d / "fig7_table.md"));
  EXPECT_TRUE(fs::exists(d / "pick" / "ppo" / "seed2" / "log.jsonl"));
}

}  // namespace
