# Recordings (hndp/recording.h): the folder hndp-run writes on the controller
# and `hndp replay` / round-based training read. A library of its own
# (hndp_recording, alias hndp::recording) so that hndp_runtime keeps its
# Eigen + FlatBuffers-only dependency list: this one also uses nlohmann/json,
# header-only (found by path, so it works in HNDP_RUNTIME_ONLY builds too).
add_library(hndp_recording ${CMAKE_CURRENT_LIST_DIR}/recording.cpp)
add_library(hndp::recording ALIAS hndp_recording)
set_target_properties(hndp_recording PROPERTIES EXPORT_NAME recording OUTPUT_NAME hndp_recording)
find_path(HNDP_NLOHMANN_INCLUDE nlohmann/json.hpp REQUIRED)
target_include_directories(hndp_recording SYSTEM PRIVATE ${HNDP_NLOHMANN_INCLUDE})
target_link_libraries(hndp_recording PUBLIC hndp_runtime PRIVATE hndp::io)
hndp_target_defaults(hndp_recording)
