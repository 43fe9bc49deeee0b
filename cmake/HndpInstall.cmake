# Installation and packaging (included once, at the end of the top CMakeLists.txt).
#
#   cmake --install build/release --prefix /opt/hndp
#
# installs
#   include/hndp/*.h, include/hndp/version.h (generated), include/hndp/bridge/*.h
#   include/hndp/io/*.h
#   lib/libhndp_runtime.a, lib/libhndp_io.a, lib/libhndp_recording.a, lib/libhndp_bridge.a
#   lib/hndp/libhndp_camera_opencv.so           (hndp-run --camera plugin, OpenCV builds)
#   bin/hndp, bin/hndp-run                       (installed by tools/hndp, tools/hndp-run)
#   lib/cmake/hndp/hndp{Config,ConfigVersion,Targets}.cmake
#   lib/pkgconfig/hndp.pc
#   share/hndp/hndp_model.fbs, share/hndp/panda_bus.json
# so that a downstream project can do
#   find_package(hndp 0.1 REQUIRED)
#   target_link_libraries(app PRIVATE hndp::runtime)           # or hndp::firmware_bridge
# or   c++ app.cpp $(pkg-config --cflags --libs hndp).
#
# Targets owned by other modules may not exist yet (or not in every build
# flavour): everything is guarded with if(TARGET ...). The version comes from
# project(VERSION) in the top CMakeLists.txt and nowhere else.
include_guard(GLOBAL)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(HNDP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/hndp CACHE STRING
    "Where hndpConfig.cmake is installed (relative to the prefix)")
set(HNDP_INSTALL_PKGCONFIGDIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig CACHE STRING
    "Where hndp.pc is installed (relative to the prefix)")

# ---- public headers ---------------------------------------------------------
# Only the folders that hold public headers; sources' private headers
# (runtime/src/**) are never installed.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/runtime/include/hndp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT hndp_development
        FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/runtime/include/hndp/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hndp
        COMPONENT hndp_development)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/include/hndp/recording.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hndp
        COMPONENT hndp_development)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/io/include/hndp/io
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hndp
        COMPONENT hndp_development
        FILES_MATCHING PATTERN "*.h")
if(TARGET hndp_bridge AND EXISTS ${PROJECT_SOURCE_DIR}/firmware_bridge/include/hndp/bridge)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/firmware_bridge/include/hndp/bridge
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hndp
          COMPONENT hndp_development
          FILES_MATCHING PATTERN "*.h")
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/schemas/hndp_model.fbs)
  # The model format, for people who want to read .hndp files with their own
  # flatc-generated code (Python, Rust, ...).
  install(FILES ${PROJECT_SOURCE_DIR}/schemas/hndp_model.fbs
          DESTINATION ${CMAKE_INSTALL_DATADIR}/hndp
          COMPONENT hndp_development)
endif()

# ---- libraries + exported targets --------------------------------------------
# hndp_schema is an INTERFACE target (generated headers, build tree only) that
# hndp_runtime links; a static hndp_runtime carries it as $<LINK_ONLY:...>, so
# it must be in the export set too. Its include dir is $<BUILD_INTERFACE:>
# only: the generated header is not part of the installed API.
set(_hndp_export_targets)
foreach(_t IN ITEMS hndp_schema hndp_io hndp_runtime hndp_recording hndp_bridge)
  if(TARGET ${_t})
    list(APPEND _hndp_export_targets ${_t})
  endif()
endforeach()
if(TARGET hndp_schema)
  set_target_properties(hndp_schema PROPERTIES EXPORT_NAME schema)
endif()
install(TARGETS ${_hndp_export_targets}
        EXPORT hndpTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT hndp_development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT hndp_runtime
                NAMELINK_COMPONENT hndp_development
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT hndp_runtime
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT hndpTargets
        NAMESPACE hndp::
        DESTINATION ${HNDP_INSTALL_CMAKEDIR}
        COMPONENT hndp_development)

# ---- CMake package -----------------------------------------------------------
set(HNDP_HAS_BRIDGE OFF)
if(TARGET hndp_bridge)
  set(HNDP_HAS_BRIDGE ON)
endif()
configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/hndpConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/hndpConfig.cmake
  INSTALL_DESTINATION ${HNDP_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_DATADIR)
# 0.x: the API may still change between minor versions, so a request for 0.1
# is only satisfied by 0.1.z (from 1.0 on this becomes SameMajorVersion).
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_hndp_compat SameMinorVersion)
else()
  set(_hndp_compat SameMajorVersion)
endif()
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/cmake/hndpConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY ${_hndp_compat})
install(FILES ${PROJECT_BINARY_DIR}/cmake/hndpConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/hndpConfigVersion.cmake
        DESTINATION ${HNDP_INSTALL_CMAKEDIR}
        COMPONENT hndp_development)

# ---- pkg-config --------------------------------------------------------------
# The .pc file is relocatable: prefix is computed from the file's own location
# (${pcfiledir}), so `cmake --install --prefix X` works for any X.
if(IS_ABSOLUTE "${HNDP_INSTALL_PKGCONFIGDIR}")
  set(HNDP_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH _hndp_pc_up "/hndp_prefix/${HNDP_INSTALL_PKGCONFIGDIR}" "/hndp_prefix")
  string(REGEX REPLACE "/$" "" _hndp_pc_up "${_hndp_pc_up}")
  set(HNDP_PC_PREFIX "\${pcfiledir}/${_hndp_pc_up}")
endif()
# Static libraries in link order (users first); unused ones cost nothing.
set(HNDP_PC_LIBS "-lhndp_runtime -lhndp_io")
if(TARGET hndp_recording)
  set(HNDP_PC_LIBS "-lhndp_recording ${HNDP_PC_LIBS}")
endif()
if(HNDP_HAS_BRIDGE)
  set(HNDP_PC_LIBS "-lhndp_bridge ${HNDP_PC_LIBS}")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/hndp.pc.in ${PROJECT_BINARY_DIR}/cmake/hndp.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/cmake/hndp.pc
        DESTINATION ${HNDP_INSTALL_PKGCONFIGDIR}
        COMPONENT hndp_development)

unset(_hndp_export_targets)
unset(_hndp_compat)
unset(_hndp_pc_up)
