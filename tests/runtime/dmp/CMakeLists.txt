# DMP core: oracle vs response map, golden parity with the NDP reference, allocations.
# The golden files are JSON; nlohmann/json is header-only and used only by this
# test (never by the runtime). In the runtime-only build CMake does not look for
# it, so the test falls back to the system include path (__has_include) and
# skips the golden cases with a message if the header is absent.
hndp_add_gtest(NAME dmp_test
               SOURCES dmp_integrator_test.cpp dmp_response_map_test.cpp dmp_golden_test.cpp
               LIBS hndp::runtime hndp_test_alloc_counter
               LABELS runtime)
if(TARGET nlohmann_json::nlohmann_json)
  target_link_libraries(dmp_test PRIVATE nlohmann_json::nlohmann_json)
endif()
