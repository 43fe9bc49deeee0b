find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(support)

# Suites live in tests/<area>/<module>/CMakeLists.txt and use hndp_add_gtest().
hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/runtime)
hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/bridge)
hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/deploy)
if(NOT HNDP_RUNTIME_ONLY)
  hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/trainer)
  hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/cli)
  hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/rl)
endif()
if(HNDP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR}/bench)
endif()
# Fuzz targets: libFuzzer binaries with HNDP_FUZZ, seed-corpus replay tests otherwise.
add_subdirectory(fuzz)
