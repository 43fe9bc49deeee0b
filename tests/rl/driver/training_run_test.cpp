// Run folders: a run stopped after some chunks and resumed writes the same
// checkpoint bytes and log numbers as one never stopped (NDP-PPO, H-NDP,
// DnC, PPO); a folder holding a run is not overwritten; a resume with other
// settings is refused naming the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "hndp/rl/training_run.h"
#include "scratch_dir.h"

namespace hndp::rl {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A folder that does not exist yet, inside a scratch folder removed after the test.
class Fresh {
 public:
  explicit Fresh(const std::string& name) : scratch_("rl_driver_" + name) {}
  operator fs::path() const { return fs::path(scratch_ / "run"); }
  fs::path operator/(const std::string& f) const { return fs::path(*this) / f; }
  std::string string() const { return fs::path(*this).string(); }

 private:
  test::ScratchDir scratch_;
};

RunSettings Small(RlMethod method, int64_t steps) {
  RunSettings s;
  s.task = "throw";
  s.method = method;
  s.steps = steps;
  s.seed = 3;
  s.eval_episodes = 3;
  s.log_points = 4;
  return s;
}

void ExpectSameRows(const std::vector<RunLogRow>& a, const std::vector<RunLogRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].chunk, b[i].chunk);
    EXPECT_EQ(a[i].env_steps, b[i].env_steps);
    EXPECT_EQ(a[i].eval_success, b[i].eval_success);
    EXPECT_EQ(a[i].eval_return, b[i].eval_return) << "row " << i;
    EXPECT_EQ(a[i].train_success, b[i].train_success);
    EXPECT_EQ(a[i].train_return, b[i].train_return) << "row " << i;
    EXPECT_EQ(a[i].train_episodes, b[i].train_episodes);
  }
}

// Straight through vs `stop_after` chunks, a new process-like object, the rest.
void CheckResume(RlMethod method, int64_t steps, int stop_after) {
  const std::string name = RlMethodName(method);
  RunSettings s = Small(method, steps);
  s.regions = 2;  // hndp, dnc: two locals keep the test short
  const Fresh a(name + "_straight"), b(name + "_resumed");
  std::vector<RunLogRow> rows;
  {
    TrainingRun run(s, a.string(), false);
    ASSERT_GT(run.chunks(), stop_after);
    while (!run.finished()) run.Advance();
    rows = run.log();
    EXPECT_EQ(rows.back().env_steps, run.env_steps());
  }
  {
    TrainingRun run(s, b.string(), false);
    for (int i = 0; i < stop_after; ++i) run.Advance();
  }
  {
    TrainingRun run(s, b.string(), true);
    EXPECT_EQ(run.chunks_done(), stop_after);
    while (!run.finished()) run.Advance();
    ExpectSameRows(rows, run.log());
  }
  const std::string ca = Slurp(a / "checkpoint.bin"), cb = Slurp(b / "checkpoint.bin");
  EXPECT_GT(ca.size(), 1000u);
  EXPECT_TRUE(ca == cb) << name << ": checkpoints differ";
  // The log file holds the rows the run reports.
  std::ifstream log(b / "log.jsonl");
  int lines = 0;
  for (std::string l; std::getline(log, l);) ++lines;
  EXPECT_EQ(lines, int(rows.size()));
  EXPECT_TRUE(fs::exists(b / "policy.hndp"));
}

TEST(TrainingRun, NdpPpoResumesBitForBit) { CheckResume(RlMethod::kNdp, 2000, 2); }
TEST(TrainingRun, PpoResumesBitForBit) { CheckResume(RlMethod::kPpo, 1500, 1); }
// 2 regions x 1 local update (+ 1 global update) = 1500 (1000) steps per iteration.
TEST(TrainingRun, HndpResumesBitForBit) { CheckResume(RlMethod::kHndp, 3000, 1); }
TEST(TrainingRun, DncResumesBitForBit) { CheckResume(RlMethod::kDnc, 2000, 1); }

TEST(TrainingRun, BudgetSplitsIntoChunks) {
  const Fresh d("chunks");
  RunSettings s = Small(RlMethod::kHndp, 1'000'000);
  TrainingRun run(s, d.string(), false);
  // min(50, 1e6 / (500 * 5 * 8)) = 50 local and global updates: 125k steps an iteration.
  EXPECT_EQ(run.local_updates(), 50);
  EXPECT_EQ(run.global_updates(), 50);
  EXPECT_EQ(run.chunks(), 8);
  const Fresh d2("chunks_ppo");
  TrainingRun ppo(Small(RlMethod::kPpo, 100'000), d2.string(), false);
  EXPECT_EQ(ppo.chunks(), 4);  // 200 updates in 4 chunks of 50
}

TEST(TrainingRun, RefusesToOverwriteAndMismatchedResume) {
  const Fresh d("refuse");
  const RunSettings s = Small(RlMethod::kNdp, 1000);
  { TrainingRun run(s, d.string(), false); }
  try {
    TrainingRun again(s, d.string(), false);
    FAIL() << "overwrote a run";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("holds a run (run.json): --resume continues it"),
              std::string::npos)
        << e.what();
  }
  RunSettings other = s;
  other.steps = 4000;
  try {
    TrainingRun resumed(other, d.string(), true);
    FAIL() << "resumed with another budget";
  } catch (const RunError& e) {
    EXPECT_EQ(std::string(e.what()),
              (d / "run.json").string() + ": steps is 1000, the command asks for 4000");
  }
  try {
    TrainingRun none(s, (d / "nothing").string(), true);
    FAIL();
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("no run here to resume"), std::string::npos);
  }
  // A damaged checkpoint is named, not loaded.
  {
    TrainingRun run(s, d.string(), true);
    run.Advance();
  }
  std::string bytes = Slurp(d / "checkpoint.bin");
  bytes[bytes.size() / 2] ^= 1;
  std::ofstream(d / "checkpoint.bin", std::ios::binary) << bytes;
  try {
    TrainingRun damaged(s, d.string(), true);
    FAIL();
  } catch (const RunError& e) {
    EXPECT_EQ(std::string(e.what()),
              (d / "checkpoint.bin").string() + ": checksum mismatch (damaged file)");
  }
}

TEST(TrainingRun, SettingsErrorsNameTheField) {
  RunSettings s;
  s.steps = kMaxRunSteps + 1;
  EXPECT_EQ(RunSettingsError(s), "steps 200000001 is outside [500, 200000000]");
  s = RunSettings();
  s.task = "juggle";
  EXPECT_EQ(RunSettingsError(s), "task 'juggle' is unknown (throw, pick, catch)");
  s = RunSettings();
  s.eval_episodes = 0;
  EXPECT_EQ(RunSettingsError(s), "eval_episodes 0 is outside [1, 100000]");
}

}  // namespace
}  // namespace hndp::rl
