find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(support)

# Suites live in tests/<area>/<module>/CMakeLists.txt and use hndp_add_gtest().
hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/runtime)
hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/bridge)
if(NOT HNDP_RUNTIME_ONLY)
  hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/trainer)
  hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/cli)
endif()
if(HNDP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/bench)
endif()
if(HNDP_FUZZ)
  hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
endif()
