# hndp::runtime — what runs on the robot controller. Deps: Eigen, FlatBuffers.
# Never links Ceres or OpenCV (checked by the HNDP_RUNTIME_ONLY build).
configure_file(include/hndp/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/hndp/version.h @ONLY)

add_library(hndp_runtime src/version.cpp)
add_library(hndp::runtime ALIAS hndp_runtime)
set_target_properties(hndp_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME hndp_runtime)
target_include_directories(hndp_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(hndp_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hndp_runtime PUBLIC Eigen3::Eigen)
# The model writer's atomic write (deploy/io: C++ and POSIX only).
target_link_libraries(hndp_runtime PRIVATE hndp::io)
hndp_target_defaults(hndp_runtime)

# Each module (dmp, model, kernels, kinematics, ...) lives in src/<module>/ and
# adds its sources through src/<module>/module.cmake.
hndp_include_modules(${CMAKE_CURRENT_SOURCE_DIR}/src)
