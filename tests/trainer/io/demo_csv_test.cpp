// Demo CSV: what parses, what is rejected (one line naming file and line), resampling.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "hndp/trainer/atomic_file.h"
#include "hndp/trainer/demo_csv.h"
#include "scratch_dir.h"

namespace hndp::trainer {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseDemoCsv(text, "d.csv");
  } catch (const FileFormatError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DemoCsv, ParsesHeaderRowsWhitespaceAndCrlf) {
  const Demo d = ParseDemoCsv("t, j1 ,j2\r\n0,1,2\r\n\r\n0.5,1.5,2.5\n1.0 ,2, 3\n", "d.csv");
  ASSERT_EQ(d.dof(), 2);
  EXPECT_EQ(d.joints[0], "j1");
  EXPECT_EQ(d.joints[1], "j2");
  ASSERT_EQ(d.rows(), 3);
  EXPECT_DOUBLE_EQ(d.t[2], 1.0);
  EXPECT_DOUBLE_EQ(d.at(1, 1), 2.5);
  EXPECT_DOUBLE_EQ(d.duration(), 1.0);
}

// A spreadsheet's "CSV UTF-8" export: a byte order mark before the header.
TEST(DemoCsv, SpreadsheetExportWithByteOrderMark) {
  const Demo d = ParseDemoCsv("\xEF\xBB\xBFt,j1\r\n0,1\r\n0.5,2\r\n1,3\r\n", "d.csv");
  ASSERT_EQ(d.dof(), 1);
  EXPECT_EQ(d.joints[0], "j1");
  ASSERT_EQ(d.rows(), 3);
  EXPECT_DOUBLE_EQ(d.at(1, 0), 2.0);
}

TEST(DemoCsv, BadFilesGiveOneLineErrorsNamingFileAndLine) {
  EXPECT_EQ(ErrorOf(""), "d.csv: empty file (expected a header 't,j1,...,jD')");
  EXPECT_EQ(ErrorOf("\n \n"), "d.csv: empty file (expected a header 't,j1,...,jD')");
  EXPECT_EQ(ErrorOf("time,j1\n0,1\n"),
            "d.csv:1: header must start with column 't' (time in s), found 'time'");
  EXPECT_EQ(ErrorOf("t\n0\n1\n2\n"), "d.csv:1: no joint columns: expected header 't,j1,...,jD'");
  EXPECT_EQ(ErrorOf("t,j1,j2\n0,1,2\n1,2\n"), "d.csv:3: expected 3 columns, found 2");
  EXPECT_EQ(ErrorOf("t,j1,j2\n0,1,2\n1,2,3,4\n"), "d.csv:3: expected 3 columns, found 4");
  EXPECT_EQ(ErrorOf("t,j1,j2\n0,1,2\n1,x,3\n"),
            "d.csv:3: column 2 'j1' is not a finite decimal number ('x')");
  EXPECT_EQ(ErrorOf("t,j1,j2\n0,1,2\n1,2,\n"),
            "d.csv:3: column 3 'j2' is not a finite decimal number ('')");
  EXPECT_EQ(ErrorOf("t,j1,j2\n0,1,2\n1,nan,3\n"),
            "d.csv:3: column 2 'j1' is not a finite decimal number ('nan')");
  EXPECT_EQ(ErrorOf("t,j1\n0,1\n1,inf\n"),
            "d.csv:3: column 2 'j1' is not a finite decimal number ('inf')");
  // strtod alone read 0x10 as 16 rad.
  EXPECT_EQ(ErrorOf("t,j1\n0,1\n1,0x10\n"),
            "d.csv:3: column 2 'j1' is not a finite decimal number ('0x10')");
  // A 10 MB cell is named, not printed.
  EXPECT_EQ(ErrorOf("t,j1\n0,1\n1," + std::string(1000, '1') + "\n"),
            "d.csv:3: column 2 'j1' is not a finite decimal number ('" + std::string(40, '1') +
                "...' (1000 bytes))");
  // More joint columns than a DMP has, refused at the header.
  std::string wide = "t";
  for (int j = 1; j <= 65; ++j) wide += ",j" + std::to_string(j);
  EXPECT_EQ(ErrorOf(wide + "\n"), "d.csv:1: 65 joint columns; a demo has 1..64");
  EXPECT_EQ(ErrorOf("t,j1\n0,1\n0.5,1\n0.5,2\n"),
            "d.csv:4: t = 0.5 is not greater than the previous t = 0.5 (time must increase "
            "strictly)");
  EXPECT_EQ(ErrorOf("t,j1\n0,1\n1,2\n"), "d.csv: 2 data rows; a demo needs at least 3");
  EXPECT_EQ(ErrorOf("t,j1,\n0,1,2\n"), "d.csv:1: header column 3 has no name");
}

TEST(DemoCsv, MissingFileIsNamed) {
  try {
    ReadDemoCsv("/nonexistent/demo.csv");
    FAIL();
  } catch (const FileFormatError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/demo.csv: missing (or a broken symlink)");
  }
}

// Point j of a T-point rollout is at normalised time j/T; the first sample is y0.
TEST(DemoCsv, ResamplesLinearlyAtThePointTimes) {
  // Irregular sampling of q = 2 + 3 t (exact under linear interpolation).
  const Demo d = ParseDemoCsv("t,a,b\n1,5,0\n1.3,5.9,1\n2.5,9.5,0\n3,11,-1\n", "d.csv");
  const std::vector<double> r = ResampleDemo(d, 4);
  ASSERT_EQ(r.size(), 8u);
  for (int j = 1; j <= 4; ++j) {
    const double t = 1 + 2.0 * j / 4;
    EXPECT_NEAR(r[(j - 1) * 2], 2 + 3 * t, 1e-12) << j;
  }
  EXPECT_DOUBLE_EQ(r[7], -1.0);                              // last point = last sample
  const std::vector<double> s = SampleDemo(d, {0.0, 0.15});  // t = 1, 1.3
  EXPECT_DOUBLE_EQ(s[0], 5);
  EXPECT_NEAR(s[2], 5.9, 1e-12);
  EXPECT_NEAR(s[3], 1.0, 1e-12);
}

// The rollout CSV of `hndp dmp rollout` reads as a trajectory (y columns only).
TEST(DemoCsv, ReadsRolloutCsvPositions) {
  const Demo d = ParseDemoCsv(
      "k,y_0,y_1,dy_0,dy_1,ddy_0,ddy_1\n1,1,2,9,9,9,9\n2,3,4,9,9,9,9\n3,5,6,9,9,9,9\n", "y.csv");
  ASSERT_EQ(d.dof(), 2);
  EXPECT_EQ(d.joints[1], "y_1");
  EXPECT_DOUBLE_EQ(d.at(2, 1), 6);
}

TEST(DemoCsv, WriteThenReadRoundTripsAndIsAtomic) {
  const hndp::test::ScratchDir scratch("hndp_demo_csv_test");
  const std::filesystem::path dir = scratch.path();
  const std::string path = (dir / "demo.csv").string();
  WriteDemoCsv(path, {"j1", "j2"}, {0, 0.1, 0.2}, {0.1, -0.2, 0.3, 0.4, 0.123456789, 1e-9});
  const Demo d = ReadDemoCsv(path);
  EXPECT_EQ(d.rows(), 3);
  EXPECT_DOUBLE_EQ(d.at(2, 0), 0.123456789);
  EXPECT_DOUBLE_EQ(d.at(2, 1), 1e-9);
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u) << "temp file left behind";
  EXPECT_THROW(WriteFileAtomically((dir / "no" / "x.csv").string(), "x"), std::runtime_error);
}

}  // namespace
}  // namespace hndp::trainer
