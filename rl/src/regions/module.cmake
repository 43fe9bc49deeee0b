# rl/regions: k-means regions of a task's context range.
target_sources(hndp_rl PRIVATE ${CMAKE_CURRENT_LIST_DIR}/regions.cpp)
