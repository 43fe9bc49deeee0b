# Policy: runs a loaded Model inside one arena (allocation-free Infer).
target_sources(hndp_runtime PRIVATE ${CMAKE_CURRENT_LIST_DIR}/policy.cpp)
