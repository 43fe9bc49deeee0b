# rl/scripted: hand-coded reference controllers (no learning) that solve
# each task for some contexts, and the IK they use.
file(GLOB _hndp_rl_scripted_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
target_sources(hndp_rl PRIVATE ${_hndp_rl_scripted_sources})
