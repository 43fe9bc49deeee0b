# Fuzz targets, one per parser a user feeds (docs/FORMATS.md, "Fuzzing").
# Each tests/fuzz/<name>/ defines LLVMFuzzerTestOneInput in <name>_fuzzer.cpp
# and registers it with hndp_add_fuzz_target():
#   - HNDP_FUZZ=ON (clang, tools/fuzz): a libFuzzer binary, the libraries it
#     explores instrumented for coverage;
#   - otherwise: the same target linked with replay_main.cpp, and a ctest
#     `fuzz_<name>_seeds` (label fuzz) that runs every file of its checked-in
#     seed corpus through it, so that no target rots between fuzzing runs.
if(HNDP_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "tests/fuzz: libFuzzer needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
  return()
endif()

if(NOT HNDP_FUZZ)
  add_library(hndp_fuzz_replay_main STATIC support/replay_main.cpp)
  hndp_target_defaults(hndp_fuzz_replay_main)
endif()

# hndp_add_fuzz_target(NAME n SOURCES ... LIBS ... INSTRUMENT lib... CORPUS dir LABELS ...)
# INSTRUMENT: our libraries whose code the fuzzer should see (coverage).
# CORPUS: the seed folder, relative to the project root.
function(hndp_add_fuzz_target)
  cmake_parse_arguments(F "" "NAME;CORPUS" "SOURCES;LIBS;INSTRUMENT;LABELS" ${ARGN})
  set(exe ${F_NAME}_fuzzer)
  add_executable(${exe} ${F_SOURCES})
  hndp_target_defaults(${exe})
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz/support)
  target_link_libraries(${exe} PRIVATE ${F_LIBS})
  if(HNDP_FUZZ)
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    foreach(lib IN LISTS F_INSTRUMENT)
      target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
    endforeach()
  else()
    target_link_libraries(${exe} PRIVATE hndp_fuzz_replay_main)
    add_test(NAME fuzz_${F_NAME}_seeds
             COMMAND ${exe} ${PROJECT_SOURCE_DIR}/${F_CORPUS})
    set_tests_properties(fuzz_${F_NAME}_seeds PROPERTIES LABELS "fuzz;${F_LABELS}" TIMEOUT 120)
  endif()
endfunction()

hndp_add_module_dirs(${CMAKE_CURRENT_SOURCE_DIR})
