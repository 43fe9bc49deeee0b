# Kernels: reference against hand-computed cases, every fast ISA against the
# reference, allocation-free. Runs in the runtime-only (sanitizer) build.
hndp_add_gtest(NAME kernels_test
  SOURCES kernels_reference_test.cpp kernels_fast_test.cpp
  LIBS hndp::runtime hndp_test_alloc_counter LABELS runtime)
target_include_directories(kernels_test PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)

# Our resize against cv::resize (OpenCV is only in the full build).
if(NOT HNDP_RUNTIME_ONLY)
  hndp_add_gtest(NAME kernels_resize_opencv_test SOURCES resize_opencv_test.cpp
    LIBS hndp::runtime ${OpenCV_LIBS} LABELS trainer)
  target_include_directories(kernels_resize_opencv_test PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
endif()
