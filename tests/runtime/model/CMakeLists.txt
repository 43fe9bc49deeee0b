# Model file: builder/loader round trip, the checked-in v1 model, and every
# malformed-model error (runs in the runtime-only sanitizer build).
hndp_add_gtest(NAME model_test
  SOURCES model_load_test.cpp model_bad_test.cpp state_model_test.cpp
  LIBS hndp::runtime hndp::io hndp_schema hndp_test_scratch_dir LABELS runtime)
# trainer/include for the header-only project RNG (hndp/trainer/rng.h) only.
target_include_directories(model_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                              ${PROJECT_SOURCE_DIR}/trainer/include)

# Schema evolution: a v1 reader (tests/data/model/schema_v1.fbs, compiled here)
# against the files this version writes.
set(_v1_out ${CMAKE_CURRENT_BINARY_DIR}/schema_v1)
add_custom_command(
  OUTPUT ${_v1_out}/schema_v1_generated.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_v1_out}
  COMMAND flatbuffers::flatc --cpp --scoped-enums -o ${_v1_out}
          ${PROJECT_SOURCE_DIR}/tests/data/model/schema_v1.fbs
  DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/model/schema_v1.fbs flatbuffers::flatc
  COMMENT "flatc: generating the schema v1 reader for schema_evolution_test"
  VERBATIM)
hndp_add_gtest(NAME schema_evolution_test
  SOURCES schema_evolution_test.cpp ${_v1_out}/schema_v1_generated.h
  LIBS hndp::runtime hndp_schema LABELS runtime)
target_include_directories(schema_evolution_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${_v1_out})
unset(_v1_out)
