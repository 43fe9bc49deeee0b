# Policy: runs a loaded Model inside one arena (allocation-free Infer; InferState
# for state-input models in state_policy.cpp).
target_sources(hndp_runtime PRIVATE ${CMAKE_CURRENT_LIST_DIR}/policy.cpp
                                    ${CMAKE_CURRENT_LIST_DIR}/state_policy.cpp)
