# hndp-run: the controller binary (runtime + firmware bridge, nothing else).
# hndp_deploy holds what hndp-run and `hndp` share: image decoding, the drive
# session (bus + bring-up + streaming log) and the model-file error text.
if(NOT TARGET hndp_bridge)
  message(STATUS "hndp-run: skipped (no hndp_bridge target)")
  return()
endif()

# stb_image / stb_image_write from Debian's libstb-dev (header only).
find_path(HNDP_STB_INCLUDE stb/stb_image.h REQUIRED)

add_library(hndp_deploy STATIC image_io.cpp image_io_stb.cpp drive_session.cpp bus_spec.cpp
  model_message.cpp)
hndp_target_defaults(hndp_deploy)
target_include_directories(hndp_deploy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(hndp_deploy SYSTEM PRIVATE ${HNDP_STB_INCLUDE})
# Third-party implementation file: not held to our warning level.
set_source_files_properties(image_io_stb.cpp PROPERTIES COMPILE_OPTIONS "-w")
target_link_libraries(hndp_deploy PUBLIC hndp::runtime hndp::firmware_bridge hndp::io ${CMAKE_DL_LIBS})

# --camera: OpenCV videoio in a plugin that hndp-run dlopen()s only when a
# camera is asked for (linking OpenCV into hndp-run would cost every start
# 1-2 s and make OpenCV a run-time dependency of the controller binary).
if(NOT HNDP_RUNTIME_ONLY)
  find_package(OpenCV QUIET COMPONENTS core imgproc videoio)
  if(OpenCV_FOUND)
    add_library(hndp_camera_opencv MODULE camera_opencv.cpp)
    hndp_target_defaults(hndp_camera_opencv)
    target_link_libraries(hndp_camera_opencv PRIVATE ${OpenCV_LIBS})
    set_target_properties(hndp_camera_opencv PROPERTIES PREFIX "lib"
      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    install(TARGETS hndp_camera_opencv LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hndp
            COMPONENT hndp_runtime)
  endif()
endif()

add_executable(hndp-run main.cpp)
hndp_target_defaults(hndp-run)
target_link_libraries(hndp-run PRIVATE hndp_deploy hndp::recording)
if(TARGET hndp_camera_opencv)
  add_dependencies(hndp-run hndp_camera_opencv)
endif()
install(TARGETS hndp-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT hndp_runtime)

# `hndp replay` (tools/hndp/cmd_replay.cpp) streams into the same simulated
# drives and reads recordings. tools/hndp/CMakeLists.txt is processed first,
# so the hndp target exists here.
if(TARGET hndp)
  target_link_libraries(hndp PRIVATE hndp_deploy hndp::recording)
endif()
