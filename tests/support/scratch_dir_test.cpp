// ScratchDir: each is a new empty folder, and it goes with what was put in it.
#include "scratch_dir.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace fs = std::filesystem;

TEST(ScratchDir, EachIsNewAndEmptyAndIsRemovedWithItsFiles) {
  std::string kept;
  {
    hndp::test::ScratchDir a("hndp_scratch_test"), b("hndp_scratch_test");
    EXPECT_NE(a.path(), b.path());
    for (const auto* d : {&a, &b}) {
      ASSERT_TRUE(fs::is_directory(d->path())) << d->path();
      EXPECT_TRUE(fs::is_empty(d->path())) << d->path();
      EXPECT_EQ(fs::path(d->path()).filename().string().rfind("hndp_scratch_test_", 0), 0u);
    }
    fs::create_directories(a / "run-0001");
    std::ofstream(a / "run-0001/trajectory.csv") << "t,j1\n";
    EXPECT_EQ(a / "run-0001", a.path() + "/run-0001");
    kept = a.path();
  }
  EXPECT_FALSE(fs::exists(kept)) << kept;
}
