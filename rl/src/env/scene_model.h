// Scene models parsed once per process (docs/RL.md, "Environment throughput"):
// every env of a run loads the same MJCF, and parsing it is most of an env's
// construction (10 envs per learner, 5 learners for H-NDP).
#ifndef HNDP_RL_SRC_ENV_SCENE_MODEL_H_
#define HNDP_RL_SRC_ENV_SCENE_MODEL_H_

#include <mujoco/mujoco.h>

#include <string>

namespace hndp::rl {

// A fresh copy (mj_copyModel) of the model in `path`, parsed by mj_loadXML the
// first time the path is asked for; the caller owns it (mj_deleteModel). On a
// parse error: null, the error in `error`, and nothing kept. Thread-safe.
mjModel* CopySceneModel(const std::string& path, char* error, int error_size);

}  // namespace hndp::rl

#endif  // HNDP_RL_SRC_ENV_SCENE_MODEL_H_
