#include "hndp/rl/assets.h"

#include <unistd.h>

#include <string>

#include "hndp/rl/env.h"

namespace hndp::rl {
namespace {

std::string ProgramDir() {
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return "";
  exe[n] = '\0';
  const std::string path(exe);
  return path.substr(0, path.find_last_of('/'));
}

}  // namespace

std::string SceneFile(const std::string& file) {
  std::string looked;
  const std::string dir = ProgramDir();
  if (!dir.empty()) {
    const std::string installed = dir + "/../share/hndp/rl/" + file;
    if (::access(installed.c_str(), R_OK) == 0) return installed;
    looked = installed;
  }
#ifdef HNDP_RL_BUILD_TREE_ASSETS
  const std::string source = std::string(HNDP_RL_BUILD_TREE_ASSETS) + "/" + file;
  if (::access(source.c_str(), R_OK) == 0) return source;
  looked += (looked.empty() ? "" : ", ") + source;
#endif
  throw EnvError("rl: scene " + file + " not found (looked in " + looked + ")");
}

}  // namespace hndp::rl
