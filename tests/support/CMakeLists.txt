# Counts heap allocations so tests can prove a code path allocates nothing.
# Link with hndp_test_alloc_counter; it wraps malloc/calloc/realloc/free of
# everything linked statically into the test and replaces operator new/delete.
add_library(hndp_test_alloc_counter STATIC alloc_counter.cpp)
hndp_target_defaults(hndp_test_alloc_counter)
target_include_directories(hndp_test_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_options(hndp_test_alloc_counter INTERFACE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=aligned_alloc
  -Wl,--wrap=posix_memalign)

# The counter must itself be able to fail: it has to see new, malloc and Eigen.
hndp_add_gtest(NAME alloc_counter_test SOURCES alloc_counter_test.cpp
               LIBS hndp_test_alloc_counter Eigen3::Eigen LABELS runtime)

# RunCommand() for the end-to-end CLI tests.
add_library(hndp_test_command INTERFACE)
target_include_directories(hndp_test_command INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# MeanAbsDiff() for tests that compare renderings.
add_library(hndp_test_images INTERFACE)
target_include_directories(hndp_test_images INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# ScratchDir: a fresh temporary folder per test (suite), removed afterwards.
add_library(hndp_test_scratch_dir INTERFACE)
target_include_directories(hndp_test_scratch_dir INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
hndp_add_gtest(NAME scratch_dir_test SOURCES scratch_dir_test.cpp LIBS hndp_test_scratch_dir
               LABELS runtime)
