# hndp::firmware_bridge — CAN transports, CANopen master + CiA 402, simulated
# drive, streaming loop. Deps: Linux headers and the runtime's plain types.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bridge.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/bridge.cmake)
endif()
