# The command-line programs. `hndp` is the user's tool (needs the trainer);
# `hndp-run` (controller binary) is added by tools/hndp-run when present.
if(NOT HNDP_RUNTIME_ONLY)
  add_subdirectory(hndp)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hndp-run/CMakeLists.txt)
  add_subdirectory(hndp-run)
endif()
