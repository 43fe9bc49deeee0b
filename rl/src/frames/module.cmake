# rl/frames: MuJoCo's offscreen renderer in a headless EGL context, PNG frames
# and contact sheets of an episode.
file(GLOB _hndp_rl_frames_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
target_sources(hndp_rl PRIVATE ${_hndp_rl_frames_sources})
