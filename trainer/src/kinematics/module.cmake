target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/min_jerk.cpp
                                    ${CMAKE_CURRENT_LIST_DIR}/ik.cpp
                                    ${CMAKE_CURRENT_LIST_DIR}/trajectory_check.cpp)
