# rl/learn/ppo: normalisers, GAE, the PPO loss, the agent, rollout collection, state bytes.
file(GLOB _hndp_rl_ppo_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
target_sources(hndp_rl_learn PRIVATE ${_hndp_rl_ppo_sources})
