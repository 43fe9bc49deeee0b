#include <gtest/gtest.h>

#include "hndp/trainer/driver/labels.h"

namespace hndp::trainer::driver {
namespace {

const std::vector<std::string> kRegions{"train-00", "train-01", "train-02"};

std::string Error(const std::string& text) {
  try {
    ParseLabelsCsv(text, "L.csv", kRegions);
  } catch (const LabelsError& e) {
    return e.what();
  }
  return "no error";
}

TEST(LabelsCsv, ParsesNamesIdsAndSuccessSpellings) {
  const auto l = ParseLabelsCsv(
      "region,round,success\n# operator: A.\ntrain-02,1,1\n\n0,1,no\ntrain-01,1,TRUE\n", "L.csv",
      kRegions);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0].region, 2);
  EXPECT_EQ(l[0].line, 3);
  EXPECT_TRUE(l[0].success);
  EXPECT_EQ(l[1].region, 0);
  EXPECT_FALSE(l[1].success);
  EXPECT_EQ(l[1].line, 5);
  EXPECT_TRUE(l[2].success);
  EXPECT_EQ(l[2].round, 1);
  EXPECT_TRUE(l[2].run.empty());
}

TEST(LabelsCsv, OptionalRunColumn) {
  const auto l =
      ParseLabelsCsv("region,round,success,run\ntrain-01,0,0,run-0004\n", "L.csv", kRegions);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0].run, "run-0004");
}

// What LibreOffice or Excel write as "CSV UTF-8": a byte order mark, CRLF.
TEST(LabelsCsv, SpreadsheetExportWithByteOrderMarkAndCrlf) {
  const auto l =
      ParseLabelsCsv("\xEF\xBB\xBFregion,round,success\r\ntrain-01,2,yes\r\n", "L.csv", kRegions);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0].region, 1);
  EXPECT_EQ(l[0].round, 2);
  EXPECT_TRUE(l[0].success);
}

TEST(LabelsCsv, OneLineErrorsNameFileAndLine) {
  EXPECT_EQ(Error("region,round,success\ntrain-00,1,1\ntrain-09,1,1\n"),
            "L.csv:3: unknown region 'train-09' (known: train-00 .. train-02 or 0..2)");
  EXPECT_EQ(Error("region,round,success\n3,1,1\n"),
            "L.csv:2: unknown region '3' (known: train-00 .. train-02 or 0..2)");
  EXPECT_EQ(Error("region,round,success\ntrain-00,1,maybe\n"),
            "L.csv:2: success must be 1/0, true/false or yes/no, got 'maybe'");
  EXPECT_EQ(Error("region,round,success\ntrain-00,-1,1\n"),
            "L.csv:2: round must be a non-negative integer, got '-1'");
  EXPECT_EQ(Error("region,round,success\ntrain-00,1\n"), "L.csv:2: expected 3 columns, got 2");
  EXPECT_EQ(Error("where,when,ok\n"),
            "L.csv:1: header must be 'region,round,success' or 'region,round,success,run', got "
            "'where,when,ok'");
  EXPECT_EQ(Error(""), "L.csv: empty (expected the header 'region,round,success')");
}

TEST(LabelsCsv, MissingFileNamed) {
  try {
    ReadLabelsCsv("/nonexistent/L.csv", kRegions);
    FAIL();
  } catch (const LabelsError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/L.csv: missing (or a broken symlink)");
  }
}

}  // namespace
}  // namespace hndp::trainer::driver
