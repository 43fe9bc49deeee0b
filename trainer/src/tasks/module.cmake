# Simulated tasks: one file per task (<name>_task.cpp) plus helpers; the
# writing task keeps its parts in writing/. Globbed so each task's owner adds
# files without editing this list. The registry is told which tasks exist.
file(GLOB _hndp_task_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp
     ${CMAKE_CURRENT_LIST_DIR}/writing/*.cpp)
target_sources(hndp_trainer PRIVATE ${_hndp_task_sources})
foreach(_t scoop pour write)
  if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/${_t}_task.cpp)
    string(TOUPPER ${_t} _T)
    set_property(SOURCE ${CMAKE_CURRENT_LIST_DIR}/task_registry.cpp APPEND PROPERTY
                 COMPILE_DEFINITIONS HNDP_HAVE_${_T}_TASK=1)
  endif()
endforeach()
