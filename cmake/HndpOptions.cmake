# Project-wide compile settings applied per target (never globally, so that
# third-party headers and generated code are not held to our warning level).

function(hndp_target_defaults target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra)
    if(HNDP_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
  # GCC 12 at -O2/-O3 reports -Wrestrict inside libstdc++ for ordinary
  # std::string concatenation (GCC bug 105329, fixed in 13): a false positive.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>)
  endif()
  if(HNDP_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# Adds every <dir>/*/CMakeLists.txt below `dir`, so that independent modules
# (each owned by its own folder) can be added without editing a shared list.
function(hndp_add_module_dirs dir)
  file(GLOB children LIST_DIRECTORIES true "${dir}/*")
  list(SORT children)
  foreach(child IN LISTS children)
    if(IS_DIRECTORY "${child}" AND EXISTS "${child}/CMakeLists.txt")
      add_subdirectory("${child}")
    endif()
  endforeach()
endfunction()

# Includes every <dir>/*/module.cmake: modules add their sources to an
# existing library target with target_sources().
macro(hndp_include_modules dir)
  file(GLOB _hndp_modules "${dir}/*/module.cmake")
  list(SORT _hndp_modules)
  foreach(_m IN LISTS _hndp_modules)
    include("${_m}")
  endforeach()
endmacro()

# hndp_add_gtest(NAME name SOURCES ... LIBS ... LABELS ...)
# One GoogleTest executable registered with CTest; labels select suites
# (runtime, bridge, trainer, cli, slow) in tools/test.
function(hndp_add_gtest)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  hndp_target_defaults(${T_NAME})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${T_NAME} PRIVATE
    HNDP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    HNDP_BRIDGE_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/firmware_bridge/config/panda_bus.json"
    HNDP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()
