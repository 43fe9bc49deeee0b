// A fresh, empty folder for a test's files, removed with everything in it
// when the object goes. mkdtemp names it, so a test never sees what an
// earlier run left (a folder named by the process id is reused once the id
// comes round again) nor the files of another build's tests running at the
// same time.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace hndp::test {

class ScratchDir {
 public:
  // `prefix` says which test made it, should one be left by a crash.
  explicit ScratchDir(const std::string& prefix) {
    std::string pattern = ::testing::TempDir();
    if (pattern.empty() || pattern.back() != '/') pattern += '/';
    pattern += prefix + "_XXXXXX";
    if (!::mkdtemp(pattern.data()))
      throw std::runtime_error("mkdtemp " + pattern + " failed");  // fails the test that asked
    path_ = pattern;
  }
  ~ScratchDir() {
    std::error_code ignored;  // best effort: a destructor cannot fail the test
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace hndp::test
