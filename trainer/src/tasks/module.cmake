# Simulated tasks: one file per task (<name>_task.cpp) plus helpers; the
# writing task keeps its parts in writing/. Globbed so each task's owner adds
# files without editing this list. Each <name>_task.cpp registers itself
# (HNDP_REGISTER_TASK in task.h); nothing references it, so a static link
# would drop it: every program linking the trainer is told to keep its
# symbol hndp_task_<name>.
file(GLOB _hndp_task_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp
     ${CMAKE_CURRENT_LIST_DIR}/writing/*.cpp)
target_sources(hndp_trainer PRIVATE ${_hndp_task_sources})
file(GLOB _hndp_task_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*_task.cpp)
foreach(_f ${_hndp_task_files})
  get_filename_component(_t ${_f} NAME_WE)
  string(REGEX REPLACE "_task$" "" _t ${_t})
  target_link_options(hndp_trainer INTERFACE "LINKER:--undefined=hndp_task_${_t}")
endforeach()
