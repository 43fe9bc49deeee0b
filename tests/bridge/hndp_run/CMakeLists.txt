# hndp-run end to end on simulated drives (--bus sim): runtime + bridge only,
# so it also runs in HNDP_RUNTIME_ONLY and cross (aarch64) builds.
if(TARGET hndp-run)
  hndp_add_gtest(NAME hndp_run_test SOURCES hndp_run_test.cpp
    LIBS hndp::deploy hndp_test_command hndp_test_scratch_dir LABELS bridge)
  # Cross builds: hndp-run runs under the emulator too (qemu-aarch64 -L ...).
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _hndp_run_emulator)
  target_compile_definitions(hndp_run_test PRIVATE HNDP_RUN_EXE="$<TARGET_FILE:hndp-run>"
                                                   HNDP_RUN_EMULATOR="${_hndp_run_emulator}")
  unset(_hndp_run_emulator)
  add_dependencies(hndp_run_test hndp-run)
endif()

# hndp-run links neither Ceres nor OpenCV (readelf on the binary); runs in the
# runtime-only sanitizer build too (label bridge).
if(TARGET hndp-run)
  find_program(HNDP_READELF NAMES readelf)
  set(_hndp_readelf "${CMAKE_READELF}")
  if(NOT _hndp_readelf)
    set(_hndp_readelf "${HNDP_READELF}")
  endif()
  set(_hndp_plugin "")
  if(TARGET hndp_camera_opencv)
    set(_hndp_plugin "$<TARGET_FILE:hndp_camera_opencv>")
  endif()
  add_test(NAME hndp_run_links_no_ceres_opencv
           COMMAND ${CMAKE_COMMAND} -DREADELF=${_hndp_readelf} -DEXE=$<TARGET_FILE:hndp-run>
                   -DPLUGIN=${_hndp_plugin} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_needed.cmake)
  set_tests_properties(hndp_run_links_no_ceres_opencv PROPERTIES LABELS bridge)
  unset(_hndp_readelf)
  unset(_hndp_plugin)
endif()
