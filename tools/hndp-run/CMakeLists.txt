# hndp-run: the controller binary, a thin client of hndp::deploy (runtime +
# firmware bridge + recording; no OpenCV, the camera is a plugin).
add_executable(hndp-run main.cpp)
hndp_target_defaults(hndp-run)
target_link_libraries(hndp-run PRIVATE hndp::deploy)
if(TARGET hndp_camera_opencv)
  add_dependencies(hndp-run hndp_camera_opencv)
endif()
install(TARGETS hndp-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT hndp_runtime)
