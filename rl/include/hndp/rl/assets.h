// Where the task scenes (MJCF, rl/assets/) are found at run time.
#ifndef HNDP_RL_ASSETS_H_
#define HNDP_RL_ASSETS_H_

#include <string>

namespace hndp::rl {

// The full path of scene `file` (e.g. "throw.xml"): installed programs find it
// in <dir of the running program>/../share/hndp/rl/, programs in the build
// tree in the source tree's rl/assets/ (a path CMake compiles into the build
// only as a fallback). Throws EnvError naming the places looked in.
std::string SceneFile(const std::string& file);

}  // namespace hndp::rl

#endif  // HNDP_RL_ASSETS_H_
