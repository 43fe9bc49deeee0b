target_sources(hndp_runtime PRIVATE ${CMAKE_CURRENT_LIST_DIR}/forward_kinematics.cpp
                                    ${CMAKE_CURRENT_LIST_DIR}/panda.cpp)
