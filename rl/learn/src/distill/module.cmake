# rl/learn/distill: the local/global losses (KL to the global, L_BC, DnC distillation)
# and the loops that use them (H-NDP RL, PPO-DnC).
file(GLOB _hndp_rl_distill_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
target_sources(hndp_rl_learn PRIVATE ${_hndp_rl_distill_sources})
