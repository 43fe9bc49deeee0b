// hndp train under mpirun on this machine (loopback, oversubscribed): the
// model is the one process's, byte for byte, on 2 and 3 ranks with other
// thread counts; a rank killed mid-run ends the job with mpirun's message
// naming the rank and host (a timeout guards against a hang), and --resume
// on 2 ranks finishes with the same bytes (docs/SCALE.md). The bytes counted
// per optimiser step; `hndp eval` with the scenes shared by the ranks.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <regex>
#include <string>
#include <thread>

#include "run_command.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using hndp::test::CommandResult;
using hndp::test::Contains;
using hndp::test::ReadFile;
using hndp::test::RunCommand;

// Open MPI refuses root without these; tests run as root in CI containers. The kill
// timeout only turns a hung rank into a failure: it stays under ctest's 600 s, and well
// above the slowest test's ~110 s on 2 loaded cores (a 120 s cap killed healthy runs).
const std::string kMpirun =
    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
    "timeout -s KILL 450 mpirun --allow-run-as-root --oversubscribe ";

bool HaveMpirun() { return RunCommand("command -v mpirun").code == 0; }

#define SKIP_WITHOUT_MPI()                                                               \
  do {                                                                                   \
    if (!HNDP_TEST_WITH_MPI) GTEST_SKIP() << "hndp was built without MPI (HNDP_MPI)";    \
    if (!HaveMpirun()) GTEST_SKIP() << "mpirun not found (tools/bootstrap installs it)"; \
  } while (0)

std::string Train(const hndp::test::ScratchDir& dir, const std::string& config,
                  const std::string& out, const std::string& extra = "") {
  return std::string(HNDP_EXE) + " train --task scoop --config " + dir / config + " --out " +
         dir / out + " " + extra;
}

void WriteConfig(const std::string& path, const std::string& json) { std::ofstream(path) << json; }

TEST(MpiTrain, TwoAndThreeRanksGiveTheModelOfOneProcess) {
  SKIP_WITHOUT_MPI();
  hndp::test::ScratchDir dir("mpi_train");
  WriteConfig(dir / "tiny.json", R"({"budget": "tiny"})");
  const CommandResult one =
      RunCommand("HNDP_THREADS=2 " + Train(dir, "tiny.json", "one.hndp", "--timings"));
  ASSERT_EQ(one.code, 0) << one.out;
  EXPECT_TRUE(Contains(one.out, "parameters): rank 0 sent 0 B, received 0 B\n")) << one.out;
  const std::string bytes = ReadFile(dir / "one.hndp");
  ASSERT_GT(bytes.size(), 1000u);

  const CommandResult two = RunCommand("HNDP_THREADS=1 " + kMpirun + "-np 2 " +
                                       Train(dir, "tiny.json", "two.hndp", "--timings"));
  ASSERT_EQ(two.code, 0) << two.out;
  EXPECT_TRUE(Contains(two.out, "mpi: 2 ranks")) << two.out;
  // The bytes counted per step are docs/SCALE.md's: rank 0 sends the fold's P floats and
  // receives the broadcast's P, rank 1 the other way round, plus the sizes and the
  // per-sample losses gathered (1 double a sample in pretraining, 3 in distillation);
  // what one sends the other receives.
  const std::regex traffic(
      "traffic per optimiser step, (pretrain|distill) \\(\\d+ steps, (\\d+) parameters\\): "
      "rank 0 sent (\\d+) B, received (\\d+) B; rank 1 sent (\\d+) B, received (\\d+) B\n");
  int phases = 0;
  for (std::sregex_iterator m(two.out.begin(), two.out.end(), traffic), end; m != end; ++m) {
    ++phases;
    const long p = std::stol((*m)[2]), sent0 = std::stol((*m)[3]), got0 = std::stol((*m)[4]),
               sent1 = std::stol((*m)[5]), got1 = std::stol((*m)[6]);
    const long per_sample = (*m)[1] == "pretrain" ? 8 : 24;
    EXPECT_EQ(sent0, got1) << m->str();
    EXPECT_EQ(sent1, got0) << m->str();
    for (const long step : {sent0, sent1}) {
      EXPECT_GE(step, 4 * p + 8) << m->str();
      EXPECT_LE(step, 4 * p + 8 + per_sample * 32) << m->str();  // batches of up to 32
    }
  }
  EXPECT_EQ(phases, 2) << two.out;
  // Rank 0 alone prints: one summary per round, not two.
  EXPECT_EQ(two.out.find("round 3/3: "), two.out.rfind("round 3/3: ")) << two.out;
  EXPECT_TRUE(ReadFile(dir / "two.hndp") == bytes) << "2 ranks x 1 thread differ from 1 x 2";

  const CommandResult three =
      RunCommand("HNDP_THREADS=2 " + kMpirun + "-np 3 " + Train(dir, "tiny.json", "three.hndp"));
  ASSERT_EQ(three.code, 0) << three.out;
  EXPECT_TRUE(Contains(three.out, "mpi: 3 ranks")) << three.out;
  EXPECT_TRUE(ReadFile(dir / "three.hndp") == bytes) << "3 ranks x 2 threads differ from 1 x 2";
}

// hndp eval under mpirun: the ranks share the scenes, rank 0 prints; the
// report, the per-scene CSV and the exit code are one process's.
TEST(MpiEval, RanksShareTheScenesAndReportWhatOneProcessReports) {
  SKIP_WITHOUT_MPI();
  hndp::test::ScratchDir dir("mpi_eval");
  const std::string model = dir / "m.hndp";
  ASSERT_EQ(
      RunCommand(std::string(HNDP_EXE) + " model init --task scoop --seed 3 --out " + model).code,
      0);
  // stdout only: mpirun adds its own lines to stderr when ranks exit 1. Each run in its
  // own folder, so that the CSV's name in the output is the same.
  auto eval = [&](const std::string& launcher, const std::string& run) {
    fs::create_directories(dir / run);
    return RunCommand("{ cd " + (dir / run) + " && " + launcher + HNDP_EXE +
                      " eval --task scoop --model " + model +
                      " --scene-seeds 100000-100010 --scenes-csv scenes.csv 2>/dev/null; }");
  };
  const CommandResult one = eval("", "one");
  ASSERT_EQ(one.code, 1) << one.out;  // a model holding still fails every scene
  ASSERT_TRUE(Contains(one.out, "0/11 succeeded")) << one.out;
  const std::string csv = ReadFile(dir / "one/scenes.csv");
  ASSERT_TRUE(Contains(csv, "100010")) << csv;
  for (const int n : {2, 3}) {
    const std::string run = "ranks" + std::to_string(n);
    CommandResult r = eval(kMpirun + "-np " + std::to_string(n) + " ", run);
    EXPECT_EQ(r.code, one.code) << r.out;
    const std::string banner = "mpi: " + std::to_string(n) + " ranks";
    ASSERT_TRUE(Contains(r.out, banner)) << r.out;
    r.out.erase(0, r.out.find('\n') + 1);  // the banner is the first line
    EXPECT_EQ(r.out, one.out) << n << " ranks";
    EXPECT_EQ(ReadFile(dir / (run + "/scenes.csv")), csv) << n << " ranks";
  }
}

TEST(MpiTrain, AnErrorOnTheRanksEndsTheJobNamingRankAndHost) {
  SKIP_WITHOUT_MPI();
  hndp::test::ScratchDir dir("mpi_error");
  WriteConfig(dir / "bad.json", R"({"budget": "tiny", "epochs": -1})");
  const CommandResult r = RunCommand(kMpirun + "-np 2 " + Train(dir, "bad.json", "m.hndp"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(Contains(r.out, "hndp: error: rank 0 of 2 on ")) << r.out;
  EXPECT_TRUE(Contains(r.out, "bad.json: field 'epochs'")) << r.out;
  EXPECT_FALSE(fs::exists(dir / "m.hndp"));
}

// The pid of rank `rank` of the job whose command line names `marker`.
pid_t FindRank(const std::string& marker, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmd = ReadFile(e.path() / "cmdline");
    if (!Contains(cmd, marker) || !Contains(cmd, "hndp")) continue;
    const std::string env = ReadFile(e.path() / "environ");
    size_t at = 0;
    for (size_t end; (end = env.find('\0', at)) != std::string::npos; at = end + 1)
      if (env.compare(at, end - at, want) == 0) return pid_t(std::stol(name));
  }
  return -1;
}

TEST(MpiTrain, AKilledRankEndsTheJobAndResumeFinishesWithTheSameBytes) {
  SKIP_WITHOUT_MPI();
  hndp::test::ScratchDir dir("mpi_kill");
  // More epochs than tiny so the job is still running when a rank is killed.
  WriteConfig(dir / "cfg.json", R"({"budget": "tiny", "epochs": 12, "pretrain_epochs": 12})");
  const CommandResult ref = RunCommand(Train(dir, "cfg.json", "ref.hndp"));
  ASSERT_EQ(ref.code, 0) << ref.out;

  const std::string ck = dir / "ck";
  std::future<CommandResult> job = std::async(std::launch::async, [&] {
    return RunCommand("HNDP_THREADS=1 " + kMpirun + "-np 2 " +
                      Train(dir, "cfg.json", "m.hndp", "--checkpoint-dir " + ck));
  });
  // Kill rank 1 once a checkpoint exists (the run is a few epochs in).
  pid_t victim = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(90);
  while (std::chrono::steady_clock::now() < deadline &&
         job.wait_for(std::chrono::milliseconds(0)) != std::future_status::ready) {
    if (fs::exists(ck + "/train.ckpt") && (victim = FindRank(ck, 1)) > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GT(victim, 0) << "no checkpoint or rank 1 before the job ended: " << job.get().out;
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  const CommandResult killed = job.get();
  EXPECT_NE(killed.code, 0) << killed.out;
  EXPECT_TRUE(Contains(killed.out, "rank 1")) << killed.out;
  EXPECT_TRUE(Contains(killed.out, "signal 9")) << killed.out;
  EXPECT_FALSE(fs::exists(dir / "m.hndp"));

  const CommandResult resumed =
      RunCommand(kMpirun + "-np 2 " +
                 Train(dir, "cfg.json", "m.hndp", "--checkpoint-dir " + ck + " --resume"));
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_TRUE(ReadFile(dir / "m.hndp") == ReadFile(dir / "ref.hndp"))
      << "resumed after a killed rank differs from an uninterrupted run";
}

TEST(MpiTrain, TableOneCellsOnTwoRanksAreTheOneProcessCells) {
  SKIP_WITHOUT_MPI();
  hndp::test::ScratchDir dir("mpi_table1");
  const std::string args =
      " bench table1 --tasks scoop --budget tiny --trials 1 "
      "--methods ndp-1x,vanilla-1x --out ";
  const CommandResult one = RunCommand(std::string(HNDP_EXE) + args + dir / "one");
  ASSERT_EQ(one.code, 0) << one.out;
  const CommandResult two =
      RunCommand("HNDP_THREADS=1 " + kMpirun + "-np 2 " + HNDP_EXE + args + dir / "two");
  ASSERT_EQ(two.code, 0) << two.out;
  // Each rank trained one cell; rank 0 printed the table once.
  EXPECT_TRUE(Contains(two.out, "rank 0: trained ndp-1x scoop")) << two.out;
  EXPECT_TRUE(Contains(two.out, "rank 1: trained vanilla-1x scoop")) << two.out;
  auto count = [](const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(two.out, "#Demos"), count(one.out, "#Demos")) << two.out;
  for (const std::string cell : {"scoop-ndp-1x.hndp", "scoop-vanilla-1x.hndp"}) {
    const std::string a = ReadFile(dir / ("one/cells/" + cell));
    ASSERT_GT(a.size(), 1000u) << cell;
    EXPECT_TRUE(ReadFile(dir / ("two/cells/" + cell)) == a) << cell << " differs on 2 ranks";
  }
  EXPECT_TRUE(fs::exists(dir / "two/table1.md"));
}

}  // namespace
