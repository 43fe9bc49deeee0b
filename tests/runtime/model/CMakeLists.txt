# Model file: builder/loader round trip, the checked-in v1 model, and every
# malformed-model error (runs in the runtime-only sanitizer build).
hndp_add_gtest(NAME model_test
  SOURCES model_load_test.cpp model_bad_test.cpp
  LIBS hndp::runtime hndp_schema hndp_test_scratch_dir LABELS runtime)
target_include_directories(model_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
