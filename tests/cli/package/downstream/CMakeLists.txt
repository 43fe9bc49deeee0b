# A project outside the hndp tree, as a user would write it.
cmake_minimum_required(VERSION 3.16)
project(hndp_downstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)  # the public headers are C++17
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(hndp 0.1 REQUIRED COMPONENTS runtime)

add_executable(probe probe.cpp)
target_compile_options(probe PRIVATE -Wall -Wextra -Werror)
target_link_libraries(probe PRIVATE hndp::runtime)

# The C API from a C11 program (linked by the C++ driver: the library is C++ inside).
set(CMAKE_C_STANDARD 11)
add_executable(probe_c probe_c.c)
target_compile_options(probe_c PRIVATE -Wall -Wextra -Werror)
set_target_properties(probe_c PROPERTIES LINKER_LANGUAGE CXX)
target_link_libraries(probe_c PRIVATE hndp::runtime)

if(TARGET hndp::firmware_bridge)
  add_executable(probe_bridge probe_bridge.cpp)
  target_compile_options(probe_bridge PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(probe_bridge PRIVATE hndp::firmware_bridge)
  target_compile_definitions(probe_bridge PRIVATE HNDP_DATA_DIR="${hndp_DATA_DIR}")
endif()
