# Safety check of a trajectory against the robot's limits before streaming.
target_sources(hndp_runtime PRIVATE ${CMAKE_CURRENT_LIST_DIR}/safety.cpp)
