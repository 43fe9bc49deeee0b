// `hndp bench table1` at the tiny budget on one task: it runs every method,
// the table has the paper's layout, and finished cells are kept and reused
// while an interrupted one continues to the uninterrupted result. (Success
// numbers at this budget mean little.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hndp/trainer/driver/table1.h"
#include "hndp/trainer/source_fingerprint.h"
#include "scratch_dir.h"

namespace hndp::trainer::driver {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  static const hndp::test::ScratchDir dir("hndp_table1");  // removed at exit
  fs::remove_all(dir / name);
  return dir / name;
}

// Table I at the tiny budget on scooping only, into a fresh folder.
Table1Options TinyScoop(int trials, std::vector<std::string> methods, const std::string& dir) {
  Table1Options o;
  o.tasks = {"scoop"};
  o.trials = trials;
  o.budget = "tiny";
  o.methods = std::move(methods);
  o.out_dir = FreshDir(dir);
  o.test_seeds = ParseSceneSeeds("100000-100004");  // five test scenes keep it fast
  return o;
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// What RunTable1(o) refuses with ("" if it runs).
std::string Table1ErrorOf(const Table1Options& o) {
  try {
    RunTable1(o);
  } catch (const Table1Error& e) {
    return e.what();
  }
  return "";
}

TEST(Table1, TinyBudgetRunsAndTheTableIsWellFormed) {
  Table1Options o = TinyScoop(3, {}, "hndp_table1_tiny");
  std::vector<std::string> log;
  o.log = [&](const std::string& l) { log.push_back(l); };
  const Table1Result r = RunTable1(o);
  ASSERT_EQ(r.cells.size(), 8u);
  // The eight cells pretrain one trunk: the first trains and keeps it, the
  // other seven start from it.
  std::vector<std::string> kept;
  for (const auto& f : fs::directory_iterator(o.out_dir + "/pretrained"))
    kept.push_back(f.path().string());
  ASSERT_EQ(kept.size(), 1u);
  int pretrained = 0, reused = 0;
  for (const std::string& l : log)
    if (l.find(" scoop pretrain: ") != std::string::npos)
      ++(l.find(" (kept in " + kept[0] + ")") != std::string::npos ? reused : pretrained);
  EXPECT_EQ(pretrained, 1);
  EXPECT_EQ(reused, 7);
  EXPECT_TRUE(r.complete);
  int over = 0, over_passed = 0;
  for (const auto& c : r.cells) {
    EXPECT_TRUE(c.done);
    EXPECT_FALSE(c.reused);
    EXPECT_EQ(c.validation.trials, 3);
    EXPECT_EQ(c.test.trials, 5);
    EXPECT_GE(c.test.successes, 0);
    EXPECT_TRUE(std::isfinite(c.test.rms_jerk));
    EXPECT_GT(c.test.rms_jerk, 0);
    // Off, the check passes what it failed for rates alone, and nothing else.
    EXPECT_EQ(c.rates_off.trials, 5) << c.method;
    EXPECT_EQ(c.test.successes, c.rates_off.successes - c.rates_off.over_rate_limits_succeeded)
        << c.method;
    over += c.rates_off.over_rate_limits, over_passed += c.rates_off.over_rate_limits_succeeded;
  }
  EXPECT_GT(over, 0);  // the tiny vanilla heads exceed a limit: the check was off
  EXPECT_GT(over_passed, 0);
  // Iterative methods report success per round.
  EXPECT_EQ(r.Cell(7, 0)->train_success.size(), size_t(BudgetPreset("tiny").rounds));
  EXPECT_EQ(r.Cell(7, 0)->test_success.size(), size_t(BudgetPreset("tiny").rounds));
  const std::string table = FormatTable1(r, 3);
  std::stringstream ss(table);
  std::string line;
  int rows = 0, method_rows = 0;
  while (std::getline(ss, line)) {
    if (line.rfind("|", 0) != 0) continue;
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), '|'), 5) << line;  // method, demos, iter, 1 task
    if (line.find("| 1x |") != std::string::npos || line.find("| 5x |") != std::string::npos)
      ++method_rows;
  }
  EXPECT_EQ(method_rows, 32);  // 8 methods: success, jerk, rate-limits-off, validation tables
  EXPECT_NE(table.find("| Validation success (95% CI) | #Demos |"), std::string::npos) << table;
  EXPECT_NE(table.find("Test: one scene per test seed (100000-100004) per cell, nothing tuned on "
                       "them; validation: the first 3 scenes of seed 0"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| Rate-limit check off: success (95% CI), over a limit | #Demos |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| **H-NDP (ours)** | 1x | K |"), std::string::npos) << table;
  EXPECT_NE(table.find("| *No local-to-global structure:* |"), std::string::npos);
  EXPECT_EQ(table.find(" - |"), std::string::npos) << table;
  const std::string here = TrainerSourceFingerprint();
  EXPECT_EQ(here.size(), 16u) << here;
  EXPECT_NE(table.find("Trainer source " + here + " (`hndp --version`) for every cell."),
            std::string::npos)
      << table;
  for (const char* f :
       {"table1.md", "table1.json", "fig6_success_vs_round.png", "fig4_scoop_joints.png"})
    EXPECT_TRUE(fs::exists(o.out_dir + "/" + f)) << f;
  for (const Table1Method& m : Table1Methods()) {
    std::ifstream cell(o.out_dir + "/cells/scoop-" + m.key + ".json");
    ASSERT_TRUE(cell) << m.key;
    const nlohmann::json j = nlohmann::json::parse(cell);
    EXPECT_EQ(j.at("task"), "scoop") << m.key;
    EXPECT_EQ(j.at("method"), m.name) << m.key;
    EXPECT_TRUE(fs::exists(o.out_dir + "/cells/scoop-" + m.key + ".hndp")) << m.key;
    EXPECT_FALSE(fs::exists(o.out_dir + "/cells/scoop-" + m.key + ".work")) << m.key;
    EXPECT_EQ(j.at("trials"), 3) << m.key;  // the kept cell holds its validation count
  }
  // The reported figure is the kept model on the test seeds, one scene each.
  const Table1Cell* ours = r.Cell(7, 0);
  const auto task = MakeTask("scoop");
  const std::string model = ReadAll(o.out_dir + "/cells/scoop-hndp-1x-k.hndp");
  const EvalResult again = EvaluateSceneSeeds(
      *task, std::vector<uint8_t>(model.begin(), model.end()), Split::kTest, o.test_seeds);
  EXPECT_EQ(again.successes, ours->test.successes);
  EXPECT_EQ(again.rms_jerk, ours->test.rms_jerk);
  ASSERT_EQ(again.details.size(), 5u);
  EXPECT_EQ(again.details[3].scene.seed, 100003u);
  EXPECT_EQ(again.details[3].scene.region, 3);
  const nlohmann::json cells = nlohmann::json::parse(ReadAll(o.out_dir + "/table1.json"));
  EXPECT_EQ(cells[7].at("trials"), 5);
  EXPECT_EQ(cells[7].at("test_scene_seeds"), "100000-100004");
  EXPECT_EQ(cells[7].at("validation").at("trials"), 3);
  EXPECT_EQ(cells[7].at("validation").at("successes"), ours->validation.successes);
  fs::remove_all(o.out_dir);
}

TEST(Table1, KeptCellsAreReusedAndCellsNotRunPrintAsDash) {
  Table1Options o = TinyScoop(3, {"ndp-1x"}, "hndp_table1_kept");
  std::vector<std::string> log;
  o.log = [&](const std::string& l) { log.push_back(l); };
  const Table1Result first = RunTable1(o);
  EXPECT_FALSE(first.complete);
  ASSERT_TRUE(first.Cell(0, 0)->done);
  for (int m = 1; m < 8; ++m) EXPECT_FALSE(first.Cell(m, 0)->done) << m;
  const std::string table = FormatTable1(first, 3);
  std::stringstream ss(table);
  for (std::string line; std::getline(ss, line);)
    if (line.rfind("|", 0) == 0) {
      EXPECT_EQ(std::count(line.begin(), line.end(), '|'), 5) << line;
    }
  EXPECT_NE(table.find("| NDP | 1x | 1 | 0."), std::string::npos) << table;
  EXPECT_NE(table.find("| **H-NDP (ours)** | 1x | K | - |"), std::string::npos) << table;
  EXPECT_NE(table.find("- = not run"), std::string::npos) << table;

  // Nothing asked for that is not kept: nothing trains, the numbers are the kept ones.
  log.clear();
  const Table1Result again = RunTable1(o);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0], "kept ndp-1x scoop from " + o.out_dir + "/cells/scoop-ndp-1x.json (finished " +
                        first.Cell(0, 0)->finished_utc + ")");
  EXPECT_EQ(first.Cell(0, 0)->finished_utc.size(), 20u) << first.Cell(0, 0)->finished_utc;
  EXPECT_TRUE(again.Cell(0, 0)->reused);
  EXPECT_EQ(again.Cell(0, 0)->test.successes, first.Cell(0, 0)->test.successes);
  EXPECT_EQ(again.Cell(0, 0)->test.rms_jerk, first.Cell(0, 0)->test.rms_jerk);
  // Measured again on the kept model: what its training run measured.
  EXPECT_EQ(again.Cell(0, 0)->rates_off.trials, 5);
  EXPECT_EQ(again.Cell(0, 0)->validation.successes, first.Cell(0, 0)->validation.successes);
  EXPECT_EQ(again.Cell(0, 0)->rates_off.successes, first.Cell(0, 0)->rates_off.successes);
  EXPECT_EQ(again.Cell(0, 0)->rates_off.over_rate_limits,
            first.Cell(0, 0)->rates_off.over_rate_limits);
  EXPECT_EQ(FormatTable1(again, 3), table);

  // --report: the kept cells of every task asked for, whole, training nothing.
  Table1Options report = o;
  report.tasks = {"write", "scoop"};
  report.methods = {};
  report.train = false;
  log.clear();
  const Table1Result shown = RunTable1(report);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].rfind("kept ndp-1x scoop from ", 0), 0u) << log[0];
  EXPECT_FALSE(shown.complete);
  EXPECT_FALSE(shown.Cell(0, 0)->done);  // writing: nothing kept
  ASSERT_TRUE(shown.Cell(0, 1)->done);
  EXPECT_EQ(shown.Cell(0, 1)->test.successes, first.Cell(0, 0)->test.successes);
  for (int m = 1; m < 8; ++m) EXPECT_FALSE(shown.Cell(m, 1)->done) << m;
  const std::string whole = ReadAll(o.out_dir + "/table1.md");
  EXPECT_EQ(whole, FormatTable1(shown, 3));
  EXPECT_NE(whole.find("| Test success (95% CI) | #Demos | #Iter | Writing | Scooping |"),
            std::string::npos)
      << whole;
  EXPECT_NE(whole.find("| NDP | 1x | 1 | - | 0."), std::string::npos) << whole;
  for (const auto& e : fs::directory_iterator(o.out_dir + "/cells"))
    EXPECT_EQ(e.path().filename().string().rfind("scoop-ndp-1x.", 0), 0u) << e.path();
  report.out_dir = "";
  EXPECT_EQ(Table1ErrorOf(report),
            "a table of the kept cells needs the folder they are kept in (out_dir)");
  // No finished cell there for the tasks asked: an error, and the table the
  // folder has is left as it was (not replaced by an empty one).
  report.out_dir = o.out_dir;
  report.tasks = {"write", "pour"};
  EXPECT_EQ(Table1ErrorOf(report),
            o.out_dir +
                "/cells: no finished cell for tasks write,pour; nothing written (the table "
                "comes from the --out its cells were trained in)");
  EXPECT_EQ(ReadAll(o.out_dir + "/table1.md"), whole);
  report.out_dir = o.out_dir + "/elsewhere";
  report.tasks = {"scoop"};
  EXPECT_NE(Table1ErrorOf(report).find("/elsewhere/cells: no finished cell for tasks scoop;"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(report.out_dir));

  // A cell another build trained is reused (same experiment), and says so.
  const std::string kept = o.out_dir + "/cells/scoop-ndp-1x.json";
  const std::string here = TrainerSourceFingerprint();
  nlohmann::json cell = nlohmann::json::parse(ReadAll(kept));
  EXPECT_EQ(cell.at("trainer_source"), here);
  cell["trainer_source"] = "0123456789abcdef";
  std::ofstream(kept) << cell.dump(1);
  log.clear();
  const Table1Result older = RunTable1(o);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0], "kept ndp-1x scoop from " + kept + " (finished " +
                        first.Cell(0, 0)->finished_utc +
                        "; trainer source 0123456789abcdef, this build " + here + ")");
  EXPECT_NE(FormatTable1(older, 3).find("Trainer source 0123456789abcdef (`hndp --version`) for "
                                        "every cell."),
            std::string::npos);
  // Cells from two builds: the table names each cell's.
  o.methods = {"vanilla-1x"};
  const Table1Result mixed = RunTable1(o);
  EXPECT_NE(FormatTable1(mixed, 3).find("Cells from 2 trainer sources: scoop-ndp-1x "
                                        "0123456789abcdef; scoop-vanilla-1x " +
                                        here + "."),
            std::string::npos)
      << FormatTable1(mixed, 3);
  EXPECT_NE(ReadAll(o.out_dir + "/table1.md").find("Cells from 2 trainer sources"),
            std::string::npos);
  // Cells kept before the fingerprint was recorded.
  cell.erase("trainer_source");
  std::ofstream(kept) << cell.dump(1);
  log.clear();
  RunTable1(o);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0], "kept ndp-1x scoop from " + kept + " (finished " +
                        first.Cell(0, 0)->finished_utc +
                        "; trainer source not recorded, this build " + here + ")");
  cell["trainer_source"] = here;
  std::ofstream(kept) << cell.dump(1);
  for (const char* ext : {".json", ".hndp"})
    fs::remove(o.out_dir + "/cells/scoop-vanilla-1x" + ext);
  o.methods = {"ndp-1x"};

  // A kept cell of another experiment is never mixed into the table.
  o.trials = 4;
  EXPECT_EQ(Table1ErrorOf(o),
            o.out_dir +
                "/cells/scoop-ndp-1x.json: kept cell is another experiment (trials 3, this "
                "run 4); use another --out, or delete the file to train this cell again");
  o.trials = 3;
  TrainConfig other = BudgetPreset("tiny");
  other.lr *= 2;
  o.config = &other;
  std::string error = Table1ErrorOf(o);
  EXPECT_NE(error.find("(config.lr 0.003, this run 0.006)"), std::string::npos) << error;
  // Fields that scooping does not read are no part of its cells.
  other = ParseTrainConfig(nlohmann::json::parse(R"({"budget":"tiny","writer_obs":7})"), "c");
  other.real_digits = 0.5;
  log.clear();
  EXPECT_TRUE(RunTable1(o).Cell(0, 0)->reused);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].rfind("kept ndp-1x scoop from ", 0), 0u) << log[0];
  o.config = nullptr;
  o.methods = {"hndp-1x-q"};
  EXPECT_EQ(Table1ErrorOf(o).rfind("unknown method 'hndp-1x-q' (known: ndp-1x ", 0), 0u);
  fs::remove_all(o.out_dir);
}

// Writing trains at its own rate and with other writers' digits: a kept
// writing cell is another experiment when either differs. A scooping run into
// the same folder shows the kept writing cell beside its own.
TEST(Table1, KeptWritingCellKnowsTheWritingRateAndWriterDigits) {
  Table1Options o = TinyScoop(2, {"ndp-1x"}, "hndp_table1_write");
  o.tasks = {"write"};
  ASSERT_TRUE(RunTable1(o).Cell(0, 0)->done);
  TrainConfig other = BudgetPreset("tiny");
  o.config = &other;
  EXPECT_TRUE(RunTable1(o).Cell(0, 0)->reused);
  other = ParseTrainConfig(nlohmann::json::parse(R"({"budget":"tiny","lr":1e-4})"), "c");
  std::string error = Table1ErrorOf(o);
  EXPECT_NE(error.find("(config.lr 5e-05, this run 0.0001)"), std::string::npos) << error;
  other = ParseTrainConfig(nlohmann::json::parse(R"({"budget":"tiny","writer_obs":3})"), "c");
  error = Table1ErrorOf(o);
  EXPECT_NE(error.find("(config.writer_obs 2, this run 3)"), std::string::npos) << error;

  // Training another task's cell into the folder: the table written keeps the
  // writing column (in the paper's order) and trains nothing for writing.
  o.config = nullptr;
  o.tasks = {"scoop"};
  std::vector<std::string> log;
  o.log = [&](const std::string& l) { log.push_back(l); };
  const Table1Result both = RunTable1(o);
  ASSERT_EQ(both.tasks, (std::vector<std::string>{"write", "scoop"}));
  EXPECT_TRUE(both.Cell(0, 0)->reused);
  EXPECT_TRUE(both.Cell(0, 1)->done);
  EXPECT_FALSE(both.Cell(0, 1)->reused);
  EXPECT_FALSE(both.Cell(1, 0)->done);  // shown, never trained: not asked for
  EXPECT_EQ(log.front().rfind("kept ndp-1x write from ", 0), 0u) << log.front();
  const std::string table = ReadAll(o.out_dir + "/table1.md");
  EXPECT_EQ(table, FormatTable1(both, 2));
  EXPECT_NE(table.find("| #Demos | #Iter | Writing | Scooping |"), std::string::npos) << table;
  const nlohmann::json cells = nlohmann::json::parse(ReadAll(o.out_dir + "/table1.json"));
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[0].at("task"), "write");
  EXPECT_EQ(cells[1].at("task"), "scoop");
  EXPECT_FALSE(fs::exists(o.out_dir + "/cells/write-vanilla-1x.json"));
  fs::remove_all(o.out_dir);
}

TEST(Table1, StoppedCellContinuesToTheUninterruptedModel) {
  Table1Options o = TinyScoop(2, {"hndp-1x-k"}, "hndp_table1_whole");
  const Table1Result whole = RunTable1(o);
  const std::string whole_model = ReadAll(o.out_dir + "/cells/scoop-hndp-1x-k.hndp");
  ASSERT_FALSE(whole_model.empty());

  // Stop in the second round (round 0's model is on disk), then twice more.
  o.out_dir = FreshDir("hndp_table1_parts");
  const TrainConfig tiny = BudgetPreset("tiny");
  o.max_epochs = tiny.pretrain_epochs + tiny.epochs + 1;
  const Table1Result part = RunTable1(o);
  EXPECT_TRUE(part.stopped);
  EXPECT_FALSE(part.Cell(7, 0)->done);
  EXPECT_TRUE(fs::exists(o.out_dir + "/cells/scoop-hndp-1x-k.work/train.ckpt"));
  EXPECT_TRUE(fs::exists(o.out_dir + "/cells/scoop-hndp-1x-k.work/model-0.hndp"));
  EXPECT_FALSE(fs::exists(o.out_dir + "/cells/scoop-hndp-1x-k.json"));
  // Wall time so far, as fresh as the checkpoint (a call that stops mid-round counts too).
  const std::string seconds_file = o.out_dir + "/cells/scoop-hndp-1x-k.work/seconds";
  auto seconds_so_far = [&] {
    double v = -1;
    std::ifstream(seconds_file) >> v;
    return v;
  };
  const double after_part = seconds_so_far();
  EXPECT_GT(after_part, 0);
  std::vector<std::string> log;
  o.log = [&](const std::string& l) { log.push_back(l); };
  o.max_epochs = 1;
  EXPECT_TRUE(RunTable1(o).stopped);
  const double after_epoch = seconds_so_far();
  EXPECT_GT(after_epoch, after_part);
  const std::string ckpt = o.out_dir + "/cells/scoop-hndp-1x-k.work/train.ckpt";
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log[0], "continuing hndp-1x-k scoop from " + ckpt + " (round 2, distill epoch 1)");
  log.clear();
  o.max_epochs = 0;
  const Table1Result rest = RunTable1(o);
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log[0], "continuing hndp-1x-k scoop from " + ckpt + " (round 2, distill epoch 2)");
  // Each round's summary, named by its cell.
  EXPECT_NE(std::find_if(log.begin(), log.end(),
                         [](const std::string& l) {
                           return l.rfind("hndp-1x-k scoop round 3/3: local RMSE ", 0) == 0;
                         }),
            log.end());
  EXPECT_FALSE(rest.stopped);
  const Table1Cell* a = whole.Cell(7, 0);
  const Table1Cell* b = rest.Cell(7, 0);
  ASSERT_TRUE(b->done);
  EXPECT_EQ(ReadAll(o.out_dir + "/cells/scoop-hndp-1x-k.hndp"), whole_model);
  EXPECT_EQ(b->train_success, a->train_success);
  EXPECT_EQ(b->test_success, a->test_success);
  EXPECT_EQ(b->test.successes, a->test.successes);
  EXPECT_EQ(b->test.rms_jerk, a->test.rms_jerk);
  EXPECT_GT(b->seconds, after_epoch);
  EXPECT_FALSE(fs::exists(o.out_dir + "/cells/scoop-hndp-1x-k.work"));
  fs::remove_all(o.out_dir);
}

}  // namespace
}  // namespace hndp::trainer::driver
