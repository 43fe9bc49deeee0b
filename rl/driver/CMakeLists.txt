# hndp::rl_driver — RL training runs and deployment (docs/RL.md, "Training
# runs", "Export"): the methods (H-NDP, NDP-PPO, PPO, PPO-DnC, multi-action
# PPO) on one env-step budget and evaluation, the run folder (atomic
# checkpoints, log, resume), export of the global NDP policy to .hndp and its
# replay through the runtime in MuJoCo, the Fig. 7 benchmark. The CLI
# (tools/hndp/cmd_rl.cpp) is a thin layer over it. Deps: rl (MuJoCo envs,
# regions, frames), rl_learn (the learners), runtime (Policy::InferState),
# trainer (atomic writes, plots).
add_library(hndp_rl_driver
  src/rl_method.cpp
  src/episode_seeding.cpp
  src/policy_export.cpp
  src/model_episode.cpp
  src/training_run.cpp
  src/success_interval.cpp
  src/rl_bench.cpp)
add_library(hndp::rl_driver ALIAS hndp_rl_driver)
set_target_properties(hndp_rl_driver PROPERTIES EXPORT_NAME rl_driver)
target_include_directories(hndp_rl_driver PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/rl/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hndp_rl_driver PUBLIC hndp::rl hndp::rl_learn hndp::runtime hndp::trainer
                                     PRIVATE nlohmann_json::nlohmann_json)
hndp_target_defaults(hndp_rl_driver)
