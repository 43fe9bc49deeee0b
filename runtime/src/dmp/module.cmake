# DMP core: step integrator (header, templated) + precomputed response map.
target_sources(hndp_runtime PRIVATE ${CMAKE_CURRENT_LIST_DIR}/dmp_response_map.cpp)
