# hndp::io — the one atomic file writer, the one whole-file reader, the error
# types (hndp::Error, hndp::InputError), the UTC clock, comma lists, decimal
# numbers and quoted values in messages. Depends on the C++ standard library
# and POSIX only, so the runtime and the bridge link it too and
# HNDP_RUNTIME_ONLY builds it (no nlohmann-json, no OpenCV).
add_library(hndp_io
  src/atomic_file.cpp
  src/comma_list.cpp
  src/decimal.cpp
  src/error.cpp
  src/format.cpp
  src/input_range.cpp
  src/quoted.cpp
  src/read_file.cpp
  src/utc_clock.cpp)
add_library(hndp::io ALIAS hndp_io)
set_target_properties(hndp_io PROPERTIES EXPORT_NAME io OUTPUT_NAME hndp_io)
target_include_directories(hndp_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
hndp_target_defaults(hndp_io)
