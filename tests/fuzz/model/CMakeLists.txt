# libFuzzer target for Model::LoadBytes (HNDP_FUZZ=ON, clang). The runtime is
# built with the same sanitizers via HNDP_SANITIZE (tools/fuzz turns it on).
# Seed corpus: tests/data/model/fuzz_corpus (tools/fuzz copies it to a scratch dir).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "tests/fuzz/model: libFuzzer needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  return()
endif()
add_executable(model_load_fuzzer model_load_fuzzer.cpp)
hndp_target_defaults(model_load_fuzzer)
target_compile_options(model_load_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(model_load_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_libraries(model_load_fuzzer PRIVATE hndp::runtime)
# Coverage instrumentation of the library code the fuzzer explores.
target_compile_options(hndp_runtime PRIVATE -fsanitize=fuzzer-no-link)
