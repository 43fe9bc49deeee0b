# Installs the build tree into a fresh prefix, then builds and runs a
# downstream project against it: once through find_package(hndp) and once
# through pkg-config. Run by CTest (see CMakeLists.txt); -D inputs:
#   BINARY_DIR  the hndp build tree          SOURCE_DIR  this folder
#   WORK_DIR    scratch folder (wiped)       GENERATOR   CMake generator
#   CXX, C      compilers                    PROBE       in-tree probe binary
#   PROBE_C     in-tree C API probe          MODEL       .hndp file for the C probe
#   PKG_CONFIG  pkg-config executable        EXPECT_BINS programs that must be installed
#   FORBIDDEN   paths that must not appear in installed CMake/pkg-config files
cmake_minimum_required(VERSION 3.25)

function(run)
  cmake_parse_arguments(R "" "WHAT;OUTPUT" "COMMAND" ${ARGN})
  execute_process(COMMAND ${R_COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "package test: ${R_WHAT} failed (exit ${rc}):\n${out}\n${err}")
  endif()
  if(R_OUTPUT)
    set(${R_OUTPUT} "${out}" PARENT_SCOPE)
  endif()
endfunction()

string(REPLACE "|" ";" EXPECT_BINS "${EXPECT_BINS}")
string(REPLACE "|" ";" FORBIDDEN "${FORBIDDEN}")
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# ---- 1. install ---------------------------------------------------------------
run(WHAT "cmake --install" COMMAND ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix})

foreach(f include/hndp/version.h include/hndp/policy.h include/hndp/model.h
          include/hndp/trajectory.h lib/cmake/hndp/hndpConfig.cmake
          lib/cmake/hndp/hndpConfigVersion.cmake lib/cmake/hndp/hndpTargets.cmake
          lib/pkgconfig/hndp.pc lib/libhndp_runtime.a)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "package test: ${f} was not installed")
  endif()
endforeach()
foreach(b IN LISTS EXPECT_BINS)
  if(NOT EXISTS ${prefix}/bin/${b})
    message(FATAL_ERROR "package test: bin/${b} was not installed")
  endif()
endforeach()
file(GLOB_RECURSE private_headers ${prefix}/include/*.cpp ${prefix}/include/*_impl.h)
if(private_headers)
  message(FATAL_ERROR "package test: private sources installed: ${private_headers}")
endif()

# An installed package must not point back into the source or build tree: it
# has to work on a controller where only the prefix was copied.
file(GLOB_RECURSE package_files ${prefix}/lib/cmake/hndp/*.cmake ${prefix}/lib/pkgconfig/*.pc)
foreach(f IN LISTS package_files)
  file(STRINGS ${f} lines)
  foreach(line IN LISTS lines)
    foreach(bad IN LISTS FORBIDDEN)
      string(FIND "${line}" "${bad}" at)
      if(NOT at EQUAL -1)
        string(STRIP "${line}" line)
        message(FATAL_ERROR "package test: ${f} refers to the build machine's tree "
                            "(${bad}), so it breaks on any other machine:\n  ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()

# ---- 2. the reference output: the same probe built inside the hndp tree -------
run(WHAT "in-tree probe" COMMAND ${PROBE} OUTPUT expected)
run(WHAT "in-tree C probe" COMMAND ${PROBE_C} ${MODEL} OUTPUT expected_c)

# ---- 3. find_package(hndp) ------------------------------------------------------
set(build ${WORK_DIR}/downstream)
run(WHAT "configure downstream project"
    COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/downstream -B ${build} -G ${GENERATOR}
            -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_C_COMPILER=${C}
            -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run(WHAT "build downstream project" COMMAND ${CMAKE_COMMAND} --build ${build})
run(WHAT "downstream probe" COMMAND ${build}/probe OUTPUT got)
if(NOT got STREQUAL expected)
  message(FATAL_ERROR "package test: installed library gives different results\n"
                      "in-tree:\n${expected}\ninstalled:\n${got}")
endif()
message(STATUS "find_package route:\n${got}")
run(WHAT "downstream C probe" COMMAND ${build}/probe_c ${MODEL} OUTPUT got_c)
if(NOT got_c STREQUAL expected_c)
  message(FATAL_ERROR "package test: installed C API gives different results\n"
                      "in-tree:\n${expected_c}\ninstalled:\n${got_c}")
endif()
message(STATUS "C API:\n${got_c}")
if(EXISTS ${build}/probe_bridge)
  run(WHAT "downstream probe_bridge" COMMAND ${build}/probe_bridge OUTPUT out)
  message(STATUS "bridge: ${out}")
endif()

# ---- 4. pkg-config ---------------------------------------------------------------
if(PKG_CONFIG)
  run(WHAT "pkg-config --cflags --libs hndp"
      COMMAND ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${prefix}/lib/pkgconfig
              ${PKG_CONFIG} --cflags --libs hndp OUTPUT flags)
  string(STRIP "${flags}" flags)
  separate_arguments(flags UNIX_COMMAND "${flags}")
  run(WHAT "compile with pkg-config flags"
      COMMAND ${CXX} -std=c++17 -Wall -Wextra -Werror ${SOURCE_DIR}/downstream/probe.cpp
              -o ${WORK_DIR}/probe_pc ${flags})
  run(WHAT "pkg-config probe" COMMAND ${WORK_DIR}/probe_pc OUTPUT got_pc)
  if(NOT got_pc STREQUAL expected)
    message(FATAL_ERROR "package test: pkg-config build gives different results:\n${got_pc}")
  endif()
  run(WHAT "pkg-config --modversion hndp"
      COMMAND ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${prefix}/lib/pkgconfig
              ${PKG_CONFIG} --modversion hndp OUTPUT pc_version)
  string(STRIP "${pc_version}" pc_version)
  if(NOT pc_version STREQUAL VERSION)
    message(FATAL_ERROR "package test: hndp.pc says ${pc_version}, project is ${VERSION}")
  endif()
endif()

# ---- 5. the installed CLI runs and reports the same version ----------------------
if(EXISTS ${prefix}/bin/hndp)
  run(WHAT "installed hndp --version" COMMAND ${prefix}/bin/hndp --version OUTPUT v)
  string(FIND "${v}" "${VERSION}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "package test: hndp --version printed '${v}', expected ${VERSION}")
  endif()
endif()

# ---- 6. installed data is found beside the installed program ---------------------
# `hndp stream` without --config reads <prefix>/share/hndp/panda_bus.json (via
# <bin>/../share/hndp), and no program has a build-machine path compiled in.
if(EXISTS ${prefix}/bin/hndp)
  # Ten points holding the Panda's home pose ('k' rows: one per --period).
  set(csv "k,q_0,q_1,q_2,q_3,q_4,q_5,q_6\n")
  foreach(k RANGE 0 9)
    string(APPEND csv "${k},0,-0.7854,0,-2.3562,0,1.5708,0.7854\n")
  endforeach()
  file(WRITE ${WORK_DIR}/hold.csv "${csv}")
  run(WHAT "installed hndp stream without --config"
      COMMAND ${prefix}/bin/hndp stream --trajectory ${WORK_DIR}/hold.csv --bus sim
              --virtual-time --hold 0.1 OUTPUT out)
  string(FIND "${out}" "final:      all 7 drives at the last point" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "package test: installed hndp stream printed:\n${out}")
  endif()
endif()
foreach(b IN LISTS EXPECT_BINS)
  file(STRINGS ${prefix}/bin/${b} paths REGEX "panda_bus\\.json")
  foreach(line IN LISTS paths)
    foreach(bad IN LISTS FORBIDDEN)
      string(FIND "${line}" "${bad}" at)
      if(NOT at EQUAL -1)
        message(FATAL_ERROR "package test: bin/${b} has a build machine's path compiled in:\n"
                            "  ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
