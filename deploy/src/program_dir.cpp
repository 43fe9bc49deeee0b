#include "hndp/deploy/program_dir.h"

#include <unistd.h>

namespace hndp::deploy {

std::string ProgramDir() {
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return ".";
  const std::string path(exe, size_t(n));
  return path.substr(0, path.find_last_of('/'));
}

std::string InstalledDataFile(const std::string& name) {
  const std::string path = ProgramDir() + "/../share/hndp/" + name;
  return ::access(path.c_str(), R_OK) == 0 ? path : std::string();
}

}  // namespace hndp::deploy
