// A scratch folder per fuzzing process for targets whose parser reads files:
// made once with mkdtemp under $TMPDIR (default /tmp), named after the
// target, removed when the process exits normally (a crash leaves it, for a
// look). Each input is written into it and the real loader reads it back.
#pragma once

#include <stdlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace hndp::fuzz {

class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& target) {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern =
        (tmp && *tmp ? std::string(tmp) : std::string("/tmp")) + "/hndp_fuzz_" + target + "_XXXXXX";
    if (!::mkdtemp(pattern.data())) {
      std::perror(("mkdtemp " + pattern).c_str());
      std::abort();  // not a finding: the target cannot run at all
    }
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

  // Writes `name` (folders made as needed), replacing what was there. Throws
  // std::filesystem::filesystem_error if a folder cannot be made.
  std::string Write(const std::string& name, const void* data, size_t size) const {
    const std::string p = *this / name;
    std::filesystem::create_directories(std::filesystem::path(p).parent_path());
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(static_cast<const char*>(data), std::streamsize(size));
    if (!out) {
      std::perror(("write " + p).c_str());
      std::abort();
    }
    return p;
  }
  std::string Write(const std::string& name, const std::string& text) const {
    return Write(name, text.data(), text.size());
  }

 private:
  std::string path_;
};

}  // namespace hndp::fuzz
