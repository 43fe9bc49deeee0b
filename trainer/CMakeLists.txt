# hndp::trainer — datasets, Ceres local fits, CNN training, H-NDP loop,
# baselines, simulated tasks, export. Deps: runtime, Ceres, Eigen, OpenCV.
add_library(hndp_trainer src/source_fingerprint.cpp)
add_library(hndp::trainer ALIAS hndp_trainer)
set_target_properties(hndp_trainer PROPERTIES EXPORT_NAME trainer)
target_include_directories(hndp_trainer PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(hndp_trainer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                                                ${CMAKE_CURRENT_BINARY_DIR}/generated)
# zlib: PNG image data is checked before OpenCV/libpng decode it (src/io/png_pixel_data.h).
find_package(ZLIB REQUIRED)
target_link_libraries(hndp_trainer PUBLIC hndp::runtime hndp::io Ceres::ceres ${OpenCV_LIBS}
                                          nlohmann_json::nlohmann_json Threads::Threads)
target_link_libraries(hndp_trainer PRIVATE ZLIB::ZLIB)
hndp_target_defaults(hndp_trainer)

# The trainer's source fingerprint (TrainerSourceFingerprint()), recomputed at
# every build: kept Table I cells say which code trained them.
set(_hndp_fingerprint ${CMAKE_CURRENT_BINARY_DIR}/generated/hndp_trainer_source.h)
add_custom_target(hndp_trainer_source_fingerprint
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUT=${_hndp_fingerprint}
          -P ${PROJECT_SOURCE_DIR}/cmake/HndpSourceFingerprint.cmake
  BYPRODUCTS ${_hndp_fingerprint}
  VERBATIM)
add_dependencies(hndp_trainer hndp_trainer_source_fingerprint)

# Modules (io, fit, kinematics, tasks, nn, hndp, ...) live in src/<module>/ and
# add their sources through src/<module>/module.cmake.
hndp_include_modules(${CMAKE_CURRENT_SOURCE_DIR}/src)
