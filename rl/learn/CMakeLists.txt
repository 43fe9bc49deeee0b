# hndp::rl_learn — the learning half of the RL tasks (docs/RL.md, "Learning"):
# MLP policies, PPO, NDP-PPO, the local/global (H-NDP, DnC) losses, rollout
# collection over rl/env.h environments, and the training state as bytes.
# Deps: trainer (nn/gemm, nn/adam, nn/ndp_head, rng) and runtime (dmp.h); no MuJoCo:
# it codes against the Env interface only.
add_library(hndp_rl_learn)
add_library(hndp::rl_learn ALIAS hndp_rl_learn)
set_target_properties(hndp_rl_learn PROPERTIES EXPORT_NAME rl_learn)
target_include_directories(hndp_rl_learn PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/rl/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hndp_rl_learn PUBLIC hndp::trainer hndp::runtime)
hndp_target_defaults(hndp_rl_learn)

# Modules (nn, ppo, distill) live in src/<module>/ and add their sources
# through src/<module>/module.cmake.
hndp_include_modules(${CMAKE_CURRENT_SOURCE_DIR}/src)
