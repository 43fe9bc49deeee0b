# hndp::rl — the reinforcement-learning half of the paper (docs/RL.md): the
# simulated Jaco tasks (throw, pick, catch) in MuJoCo, their regions, frames
# of an episode, scripted reference controllers. Deps: trainer (RNG, nn, the
# atomic writer, OpenCV), MuJoCo 2.2 (Debian's libmujoco-dev), EGL for
# MuJoCo's offscreen renderer. hndp::trainer itself never sees MuJoCo.
include(HndpMujoco)
find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)

add_library(hndp_rl)
add_library(hndp::rl ALIAS hndp_rl)
set_target_properties(hndp_rl PROPERTIES EXPORT_NAME rl)
target_include_directories(hndp_rl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(hndp_rl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Public: jaco_env.h hands out mjModel / mjData.
target_link_libraries(hndp_rl PUBLIC hndp::trainer mujoco::mujoco
                              PRIVATE OpenGL::EGL OpenGL::OpenGL)
hndp_target_defaults(hndp_rl)

# The scenes: installed under share/hndp/rl (found relative to the installed
# program); the build tree falls back to the source folder.
set(HNDP_RL_ASSET_DIR ${CMAKE_CURRENT_SOURCE_DIR}/assets CACHE INTERNAL "")
file(GLOB _hndp_rl_assets CONFIGURE_DEPENDS ${HNDP_RL_ASSET_DIR}/*.xml)
install(FILES ${_hndp_rl_assets} DESTINATION ${CMAKE_INSTALL_DATADIR}/hndp/rl)

# Modules (env, regions, frames, scripted) live in src/<module>/ and add their
# sources through src/<module>/module.cmake.
hndp_include_modules(${CMAKE_CURRENT_SOURCE_DIR}/src)
