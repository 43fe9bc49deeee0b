# rl/env: the MuJoCo Jaco environment (servo loop, gravity compensation,
# observation) and the three tasks.
file(GLOB _hndp_rl_env_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
target_sources(hndp_rl PRIVATE ${_hndp_rl_env_sources})
# Build tree only: installed programs find the scenes under share/hndp/rl.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/assets.cpp PROPERTIES
  COMPILE_DEFINITIONS "HNDP_RL_BUILD_TREE_ASSETS=\"${HNDP_RL_ASSET_DIR}\"")
