#include "hndp/io/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hndp/io/error.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using hndp::io::AtomicFile;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> Names(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(AtomicFile, WritesTheBytesWithMode0644AndNoTempFileLeft) {
  hndp::test::ScratchDir dir("atomic_write");
  const std::string bytes("a\0b\nc", 5);
  hndp::io::WriteFileAtomic(dir / "x.bin", bytes);
  EXPECT_EQ(Slurp(dir / "x.bin"), bytes);
  struct stat st;
  ASSERT_EQ(::stat((dir / "x.bin").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"x.bin"});
}

TEST(AtomicFile, ReplacesAnExistingFileWhole) {
  hndp::test::ScratchDir dir("atomic_replace");
  hndp::io::WriteFileAtomic(dir / "x.txt", std::string(10000, 'a'));
  hndp::io::WriteFileAtomic(dir / "x.txt", "short");
  EXPECT_EQ(Slurp(dir / "x.txt"), "short");
}

TEST(AtomicFile, UncommittedWritesLeaveTheOldFileAndNoTemp) {
  hndp::test::ScratchDir dir("atomic_discard");
  hndp::io::WriteFileAtomic(dir / "log", "old\n");
  {
    AtomicFile f;
    std::string error;
    ASSERT_TRUE(f.Open(dir / "log", &error)) << error;
    f.Write("new\n", 4);
    EXPECT_EQ(Names(dir.path()).size(), 2u);  // the temp file beside it
    EXPECT_EQ(Slurp(dir / "log"), "old\n");
  }  // destroyed without Commit, as after an error in the caller
  EXPECT_EQ(Slurp(dir / "log"), "old\n");
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"log"});
}

TEST(AtomicFile, TwoWritersOfOnePathNeverShareATempFile) {
  hndp::test::ScratchDir dir("atomic_two");
  AtomicFile a, b;
  std::string error;
  ASSERT_TRUE(a.Open(dir / "f", &error)) << error;
  ASSERT_TRUE(b.Open(dir / "f", &error)) << error;
  a.Write("first", 5);
  b.Write("second", 6);
  ASSERT_TRUE(a.Commit(&error)) << error;
  EXPECT_EQ(Slurp(dir / "f"), "first");
  ASSERT_TRUE(b.Commit(&error)) << error;
  EXPECT_EQ(Slurp(dir / "f"), "second");
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"f"});
}

TEST(AtomicFile, AMissingFolderIsAnErrorNamingThePath) {
  hndp::test::ScratchDir dir("atomic_missing");
  const std::string path = dir / "no_such_folder/x.txt";
  const std::string why = hndp::io::TryWriteFileAtomic(path, "x");
  EXPECT_NE(why.find(path + ": cannot create a temporary file beside it"), std::string::npos)
      << why;
  try {
    hndp::io::WriteFileAtomic(path, "x");
    ADD_FAILURE() << "no throw";
  } catch (const hndp::InputError&) {
    ADD_FAILURE() << "a failed write is not bad input";
  } catch (const hndp::Error& e) {
    EXPECT_EQ(std::string(e.what()), why);
  }
  EXPECT_FALSE(fs::exists(dir / "no_such_folder"));
}

TEST(AtomicFile, ARenameOntoAFolderFailsAndRemovesTheTemp) {
  hndp::test::ScratchDir dir("atomic_onto_dir");
  fs::create_directory(dir / "taken");
  fs::create_directory(dir / "taken/inside");  // a non-empty folder: rename(2) refuses
  const std::string why = hndp::io::TryWriteFileAtomic(dir / "taken", "x");
  EXPECT_NE(why.find(": rename failed: "), std::string::npos) << why;
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"taken"});
}

TEST(AtomicFile, NeverReplacesAFifoOrDevice) {
  // As root, `--out /dev/null` renamed a regular file over /dev/null.
  hndp::test::ScratchDir dir("atomic_fifo");
  const std::string fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_EQ(hndp::io::TryWriteFileAtomic(fifo, "x"),
            fifo + ": exists and is not a regular file (a device, FIFO or socket): never replaced");
  struct stat st;
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"fifo"});
  EXPECT_THROW(hndp::io::WriteFileAtomic(fifo, "x"), hndp::InputError);  // the user's path
}

TEST(AtomicFile, ASymlinkIsReplacedNotItsTarget) {
  hndp::test::ScratchDir dir("atomic_link");
  { std::ofstream(dir / "target") << "old"; }
  fs::create_symlink(dir / "target", dir / "link");
  EXPECT_EQ(hndp::io::TryWriteFileAtomic(dir / "link", "new"), "");
  EXPECT_EQ(Slurp(dir / "target"), "old");
  EXPECT_EQ(Slurp(dir / "link"), "new");
  EXPECT_FALSE(fs::is_symlink(dir / "link"));
}

TEST(AtomicFile, CommitWithoutOpenIsAnError) {
  AtomicFile f;
  std::string error;
  EXPECT_FALSE(f.Commit(&error));
  EXPECT_NE(error.find("not open"), std::string::npos);
}

}  // namespace
