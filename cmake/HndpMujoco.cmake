# MuJoCo for rl/ (Debian's libmujoco-dev, 2.2.2): defines mujoco::mujoco.
#
# Debian's package lists /usr/include/libqhull_r/ (a path of its own build) in
# mujoco::mujoco's INTERFACE_INCLUDE_DIRECTORIES; CMake refuses an imported
# include directory that does not exist, and MuJoCo's public headers never
# include qhull. So only the directories that exist are kept.
include_guard(GLOBAL)
find_package(mujoco 2.2 REQUIRED)
get_target_property(_hndp_mj_dirs mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
if(_hndp_mj_dirs)
  set(_hndp_mj_kept)
  foreach(_d IN LISTS _hndp_mj_dirs)
    if(EXISTS "${_d}")
      list(APPEND _hndp_mj_kept "${_d}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_hndp_mj_kept}")
endif()
unset(_hndp_mj_dirs)
unset(_hndp_mj_kept)
