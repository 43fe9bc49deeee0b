# Generates the C++ accessors for hndp_model.fbs at build time (never checked
# in) into the build tree and exposes them through the INTERFACE target
# hndp_schema (alias hndp::schema): #include "hndp_model_generated.h".
set(HNDP_SCHEMA_FBS ${CMAKE_CURRENT_SOURCE_DIR}/hndp_model.fbs)
set(HNDP_SCHEMA_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(HNDP_SCHEMA_HEADER ${HNDP_SCHEMA_OUT_DIR}/hndp_model_generated.h)

add_custom_command(
  OUTPUT ${HNDP_SCHEMA_HEADER}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${HNDP_SCHEMA_OUT_DIR}
  COMMAND flatbuffers::flatc --cpp --scoped-enums --gen-mutable -o ${HNDP_SCHEMA_OUT_DIR} ${HNDP_SCHEMA_FBS}
  DEPENDS ${HNDP_SCHEMA_FBS} flatbuffers::flatc
  COMMENT "flatc: generating hndp_model_generated.h"
  VERBATIM)
add_custom_target(hndp_schema_generate DEPENDS ${HNDP_SCHEMA_HEADER})

add_dependencies(hndp_schema hndp_schema_generate)
target_include_directories(hndp_schema INTERFACE $<BUILD_INTERFACE:${HNDP_SCHEMA_OUT_DIR}>)
target_link_libraries(hndp_schema INTERFACE flatbuffers::flatbuffers)
# Weight vectors are force_align'ed to 64 bytes (AVX-512 loads); FlatBuffers'
# builder asserts alignments above its default maximum of 32.
target_compile_definitions(hndp_schema INTERFACE FLATBUFFERS_MAX_ALIGNMENT=64)
