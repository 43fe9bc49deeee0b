# C API (hndp_runtime.h) over Model and Policy.
target_sources(hndp_runtime PRIVATE ${CMAKE_CURRENT_LIST_DIR}/hndp_runtime.cpp)
