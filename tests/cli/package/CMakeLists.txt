# cli.package: `cmake --install` into a temp prefix, then a downstream project
# finds the package (find_package + pkg-config), builds, and must reproduce
# the trajectory the in-tree build computes.
add_executable(hndp_package_probe downstream/probe.cpp)
hndp_target_defaults(hndp_package_probe)
target_link_libraries(hndp_package_probe PRIVATE hndp::runtime)
add_executable(hndp_package_probe_c downstream/probe_c.c)
hndp_target_defaults(hndp_package_probe_c)
set_target_properties(hndp_package_probe_c PROPERTIES LINKER_LANGUAGE CXX)
target_link_libraries(hndp_package_probe_c PRIVATE hndp::runtime)

find_program(HNDP_PKG_CONFIG pkg-config)
set(_bins hndp)
if(TARGET hndp-run)
  list(APPEND _bins hndp-run)
endif()
# Lists travel as "|"-separated strings (a ";" would split the argument).
string(REPLACE ";" "|" _bins_arg "${_bins}")
add_test(NAME cli.package
         COMMAND ${CMAKE_COMMAND}
                 -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX=${CMAKE_CXX_COMPILER} -DC=${CMAKE_C_COMPILER}
                 -DPROBE=$<TARGET_FILE:hndp_package_probe>
                 -DPROBE_C=$<TARGET_FILE:hndp_package_probe_c>
                 -DMODEL=${PROJECT_SOURCE_DIR}/tests/data/model/v1_small.hndp
                 -DPKG_CONFIG=${HNDP_PKG_CONFIG}
                 -DVERSION=${PROJECT_VERSION}
                 "-DEXPECT_BINS=${_bins_arg}"
                 "-DFORBIDDEN=${PROJECT_SOURCE_DIR}/|${PROJECT_BINARY_DIR}/"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_package_test.cmake)
set_tests_properties(cli.package PROPERTIES LABELS cli TIMEOUT 300)
unset(_bins)
unset(_bins_arg)
