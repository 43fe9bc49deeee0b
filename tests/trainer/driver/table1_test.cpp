// `hndp bench table1` at the tiny budget on one task: it runs every method and
// the table has the paper's layout. (Numbers at this budget mean little.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "hndp/trainer/driver/table1.h"

namespace hndp::trainer::driver {
namespace {

TEST(Table1, TinyBudgetRunsAndTheTableIsWellFormed) {
  Table1Options o;
  o.tasks = {"scoop"};
  o.trials = 3;
  o.budget = "tiny";
  o.out_dir = (std::filesystem::path(testing::TempDir()) / "hndp_table1_tiny").string();
  std::filesystem::remove_all(o.out_dir);
  const Table1Result r = RunTable1(o);
  ASSERT_EQ(r.cells.size(), 8u);
  for (const auto& c : r.cells) {
    EXPECT_EQ(c.test.trials, 3);
    EXPECT_GE(c.test.successes, 0);
    EXPECT_TRUE(std::isfinite(c.test.rms_jerk));
    EXPECT_GT(c.test.rms_jerk, 0);
  }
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
  EXPECT_EQ(method_rows, 16);  // 8 methods, success and jerk tables
  EXPECT_NE(table.find("| **H-NDP (ours)** | 1x | K |"), std::string::npos) << table;
  EXPECT_NE(table.find("| *No local-to-global structure:* |"), std::string::npos);
  for (const char* f :
       {"table1.md", "table1.json", "fig6_success_vs_round.png", "fig4_scoop_joints.png"})
    EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/" + f)) << f;
  std::filesystem::remove_all(o.out_dir);
}

}  // namespace
}  // namespace hndp::trainer::driver
