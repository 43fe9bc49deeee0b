# hndp::firmware_bridge — CAN transports, CANopen master + CiA 402 CSP,
# simulated drive, streaming loop. Deps: Linux headers, the runtime's plain
# types (robot.h, trajectory.h) and header-only nlohmann/json for the bus config.
add_library(hndp_bridge
  ${CMAKE_CURRENT_LIST_DIR}/transport/can_error.cpp
  ${CMAKE_CURRENT_LIST_DIR}/transport/inproc_bus.cpp
  ${CMAKE_CURRENT_LIST_DIR}/transport/socketcan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/transport/candump_log.cpp
  ${CMAKE_CURRENT_LIST_DIR}/canopen/canopen.cpp
  ${CMAKE_CURRENT_LIST_DIR}/canopen/cia402.cpp
  ${CMAKE_CURRENT_LIST_DIR}/canopen/fault.cpp
  ${CMAKE_CURRENT_LIST_DIR}/canopen/bus_config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/canopen/bus_load.cpp
  ${CMAKE_CURRENT_LIST_DIR}/canopen/target_guard.cpp
  ${CMAKE_CURRENT_LIST_DIR}/canopen/master.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sim_drive/sim_drive.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sim_drive/sim_bus.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stream/clock.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stream/hermite.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stream/jitter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stream/realtime.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stream/streamer.cpp)
add_library(hndp::firmware_bridge ALIAS hndp_bridge)
set_target_properties(hndp_bridge PROPERTIES EXPORT_NAME firmware_bridge OUTPUT_NAME hndp_bridge)
target_include_directories(hndp_bridge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nlohmann/json.hpp is used header-only (no CMake package needed in HNDP_RUNTIME_ONLY builds).
find_path(HNDP_NLOHMANN_INCLUDE nlohmann/json.hpp REQUIRED)
target_include_directories(hndp_bridge SYSTEM PRIVATE ${HNDP_NLOHMANN_INCLUDE})
target_link_libraries(hndp_bridge PUBLIC hndp::runtime hndp::io Threads::Threads)
hndp_target_defaults(hndp_bridge)

# The shipped Panda bus layout (nodes 1..7). Programs find it beside
# themselves, <bin>/../share/hndp (deploy/CMakeLists.txt mirrors that in the
# build tree); tests read the source copy (HNDP_BRIDGE_DEFAULT_CONFIG).
install(FILES ${CMAKE_CURRENT_LIST_DIR}/config/panda_bus.json
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hndp)
