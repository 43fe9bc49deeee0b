#include "hndp/io/read_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using hndp::io::TryReadFile;

TEST(ReadFile, ReadsARegularFileWhole) {
  hndp::test::ScratchDir dir("read_file_ok");
  const std::string text("a,b\n1,2\n\0x", 10);
  { std::ofstream(dir / "f.csv", std::ios::binary) << text; }
  std::string bytes;
  EXPECT_EQ(TryReadFile(dir / "f.csv", 100, &bytes), "");
  EXPECT_EQ(bytes, text);
}

TEST(ReadFile, AFifoIsRefusedAtOnceNotWaitedOn) {
  // A FIFO opened for reading waits for a writer: `hndp stream --trajectory
  // fifo` hung for good.
  hndp::test::ScratchDir dir("read_file_fifo");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  std::string bytes = "old";
  EXPECT_EQ(TryReadFile(dir / "fifo", 100, &bytes),
            dir / "fifo" + ": not a regular file (a device, FIFO or socket)");
  EXPECT_EQ(bytes, "");
}

TEST(ReadFile, ADeviceThatNeverEndsIsRefused) {
  std::string bytes;
  EXPECT_EQ(TryReadFile("/dev/zero", 100, &bytes),
            "/dev/zero: not a regular file (a device, FIFO or socket)");
}

TEST(ReadFile, EachRefusalNamesThePathAndWhy) {
  hndp::test::ScratchDir dir("read_file_bad");
  fs::create_directory(dir / "folder");
  fs::create_symlink(dir / "loop", dir / "loop");
  { std::ofstream(dir / "big") << std::string(101, 'x'); }
  std::string bytes;
  EXPECT_EQ(TryReadFile(dir / "missing", 100, &bytes),
            dir / "missing" + ": missing (or a broken symlink)");
  EXPECT_EQ(TryReadFile(dir / "folder", 100, &bytes),
            dir / "folder" + ": is a folder, expected a file");
  EXPECT_EQ(TryReadFile(dir / "loop", 100, &bytes), dir / "loop" + ": a symlink loop");
  EXPECT_EQ(TryReadFile(dir / "big", 100, &bytes),
            dir / "big" + ": 101 bytes; at most 100 are read");
  EXPECT_EQ(TryReadFile("", 100, &bytes), "empty path, expected a file");
  EXPECT_EQ(bytes, "");
}

}  // namespace
