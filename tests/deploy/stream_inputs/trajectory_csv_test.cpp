#include "hndp/deploy/trajectory_csv.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <string>

#include "hndp/io/error.h"
#include "scratch_dir.h"

namespace {

using hndp::deploy::ReadTrajectoryCsv;

class TrajectoryCsv : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) {
    const std::string path = dir_ / "traj.csv";
    std::ofstream(path) << text;
    return path;
  }
  std::string ErrorOf(const std::string& text, int dof = 2) {
    const std::string path = Write(text);
    try {
      ReadTrajectoryCsv(path, dof, 0.02);
    } catch (const hndp::InputError& e) {
      const std::string what = e.what();
      return what.rfind(path, 0) == 0 ? what.substr(path.size()) : what;
    }
    return "no error";
  }
  hndp::test::ScratchDir dir_{"trajectory_csv"};
};

TEST_F(TrajectoryCsv, ReadsTimedRowsAsFloatPoints) {
  const auto t = ReadTrajectoryCsv(Write("t,a,b\n0.01,1,2\n0.02,1.5,2.5\r\n\n0.03,2,3\n"), 2, 0.5);
  EXPECT_EQ(t.points, 3);
  EXPECT_EQ(t.dof, 2);
  EXPECT_DOUBLE_EQ(t.period, 0.01);
  EXPECT_EQ(t.q, (std::vector<float>{1, 2, 1.5f, 2.5f, 2, 3}));
}

TEST_F(TrajectoryCsv, IndexedRowsTakeThePeriodGiven) {
  const auto t = ReadTrajectoryCsv(Write("k,q_0\n0,0.1\n1,0.2\n"), 1, 0.004);
  EXPECT_EQ(t.points, 2);
  EXPECT_DOUBLE_EQ(t.period, 0.004);
}

TEST_F(TrajectoryCsv, BadFilesNameTheLine) {
  EXPECT_EQ(ErrorOf(""), ":1: empty file (expected a header 't,j1..' or 'k,q_0..')");
  EXPECT_EQ(ErrorOf("x,a,b\n"),
            ":1: first column must be 't' (seconds) or 'k' (point index), got 'x'");
  EXPECT_EQ(ErrorOf("t,a\n"), ":1: 1 joint columns, the bus config has 2 joints");
  EXPECT_EQ(ErrorOf("t,a,b\n0.02,1,x\n"), ":2: column 3 'b' is not a finite decimal number ('x')");
  // strtod would read these as 16 rad and infinity.
  EXPECT_EQ(ErrorOf("t,a,b\n0.02,1,0x10\n"),
            ":2: column 3 'b' is not a finite decimal number ('0x10')");
  EXPECT_EQ(ErrorOf("t,a,b\n0.02,inf,1\n"),
            ":2: column 2 'a' is not a finite decimal number ('inf')");
  EXPECT_EQ(ErrorOf("t,a,b\n0.02,1\n"), ":2: 2 columns, expected 3");
  EXPECT_EQ(ErrorOf("t,a,b\n0.02,1,2\n"), ": need at least 2 trajectory points, got 1");
  EXPECT_EQ(ErrorOf("t,a,b\n0.02,1,2\n0.01,1,2\n"), ":3: time must increase ('t' column)");
  EXPECT_EQ(ErrorOf("t,a,b\n0,1,2\n2,1,2\n"), ":3: time step 2 s: must be in [0.0001, 1] s");
  EXPECT_EQ(ErrorOf("t,a,b\n0,1,2\n0.02,1,2\n0.05,1,2\n"),
            ":4: time step 0.030000 s differs from the first step 0.020000 s (uniform sampling "
            "required)");
}

TEST_F(TrajectoryCsv, AMissingFileIsNamed) {
  EXPECT_THROW(ReadTrajectoryCsv(dir_ / "none.csv", 2, 0.02), hndp::InputError);
}

// A FIFO would block the read until someone writes to it: refused unopened.
TEST_F(TrajectoryCsv, AFifoIsRefusedNotWaitedOn) {
  const std::string fifo = dir_ / "t.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    ReadTrajectoryCsv(fifo, 2, 0.02);
    ADD_FAILURE() << "read a FIFO";
  } catch (const hndp::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

}  // namespace
