# The C API exercised from a C11 translation unit (compiled as C, linked with
# the C++ runtime).
add_executable(capi_test capi_test.c)
set_source_files_properties(capi_test.c PROPERTIES LANGUAGE C)
set_target_properties(capi_test PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                           LINKER_LANGUAGE CXX)
hndp_target_defaults(capi_test)
target_compile_options(capi_test PRIVATE $<$<COMPILE_LANGUAGE:C>:-pedantic>)
target_compile_definitions(capi_test PRIVATE HNDP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(capi_test PRIVATE hndp::runtime m)
add_test(NAME capi_test COMMAND capi_test)
set_tests_properties(capi_test PROPERTIES LABELS runtime)
