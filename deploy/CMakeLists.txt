# deploy/: the layer between the programs (tools/) and the controller
# libraries (firmware_bridge/, runtime/), docs/ARCHITECTURE.md.
#   io/         hndp::io — atomic writes, error types, clock, lists (C++ + POSIX only)
#   recording/  hndp::recording — the recording folder (hndp/recording.h)
#   src/        hndp::deploy — bus spec, drive session, images, model messages
#   camera/     libhndp_camera_opencv.so, the --camera plugin (OpenCV builds)
# Everything but the camera plugin builds with HNDP_RUNTIME_ONLY: hndp-run
# is made of it.
add_subdirectory(io)

# nlohmann/json.hpp, header only (found by path: no CMake package needed in
# HNDP_RUNTIME_ONLY builds). Only recording.cpp includes it; the runtime never.
find_path(HNDP_NLOHMANN_INCLUDE nlohmann/json.hpp REQUIRED)
add_library(hndp_recording recording/recording.cpp)
add_library(hndp::recording ALIAS hndp_recording)
set_target_properties(hndp_recording PROPERTIES EXPORT_NAME recording OUTPUT_NAME hndp_recording)
target_include_directories(hndp_recording PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(hndp_recording SYSTEM PRIVATE ${HNDP_NLOHMANN_INCLUDE})
target_link_libraries(hndp_recording PUBLIC hndp::runtime PRIVATE hndp::io)
hndp_target_defaults(hndp_recording)

# stb_image / stb_image_write from Debian's libstb-dev (header only).
find_path(HNDP_STB_INCLUDE stb/stb_image.h REQUIRED)
add_library(hndp_deploy STATIC
  src/bus_spec.cpp
  src/drive_session.cpp
  src/image_io.cpp
  src/image_io_stb.cpp
  src/model_message.cpp
  src/program_dir.cpp
  src/replay.cpp
  src/sim_fault.cpp
  src/trajectory_csv.cpp)
add_library(hndp::deploy ALIAS hndp_deploy)
hndp_target_defaults(hndp_deploy)
target_include_directories(hndp_deploy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(hndp_deploy SYSTEM PRIVATE ${HNDP_STB_INCLUDE})
# Third-party implementation file: not held to our warning level.
set_source_files_properties(src/image_io_stb.cpp PROPERTIES COMPILE_OPTIONS "-w")
target_link_libraries(hndp_deploy PUBLIC hndp::recording hndp::firmware_bridge hndp::runtime
                                         hndp::io ${CMAKE_DL_LIBS})

# Installed data is found relative to the program (<bin>/../share/hndp): the
# build tree gets the same layout beside tools/<program>/, so no build-tree
# path is compiled into a binary (DefaultBusConfigPath()).
configure_file(${PROJECT_SOURCE_DIR}/firmware_bridge/config/panda_bus.json
               ${PROJECT_BINARY_DIR}/tools/share/hndp/panda_bus.json COPYONLY)

# --camera: OpenCV videoio in a plugin that hndp-run dlopen()s only when a
# camera is asked for (linking OpenCV into hndp-run would cost every start
# 1-2 s and make OpenCV a run-time dependency of the controller binary).
# Built next to hndp-run, where GrabCameraFrame looks first.
if(NOT HNDP_RUNTIME_ONLY)
  find_package(OpenCV QUIET COMPONENTS core imgproc videoio)
  if(OpenCV_FOUND)
    add_library(hndp_camera_opencv MODULE camera/camera_opencv.cpp)
    hndp_target_defaults(hndp_camera_opencv)
    target_link_libraries(hndp_camera_opencv PRIVATE ${OpenCV_LIBS})
    set_target_properties(hndp_camera_opencv PROPERTIES PREFIX "lib"
      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools/hndp-run)
    install(TARGETS hndp_camera_opencv LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hndp
            COMPONENT hndp_runtime)
  endif()
endif()
