# rl/learn/nn: the MLP, the diagonal Gaussian, the policy networks (Gaussian MLP, NDP).
file(GLOB _hndp_rl_nn_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
target_sources(hndp_rl_learn PRIVATE ${_hndp_rl_nn_sources})
