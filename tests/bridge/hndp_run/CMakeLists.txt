# hndp-run end to end on simulated drives (--bus sim): runtime + bridge only,
# so it also runs in HNDP_RUNTIME_ONLY and cross (aarch64) builds.
if(TARGET hndp-run)
  hndp_add_gtest(NAME hndp_run_test SOURCES hndp_run_test.cpp
    LIBS hndp_deploy hndp::recording hndp_test_command LABELS bridge)
  # Cross builds: hndp-run runs under the emulator too (qemu-aarch64 -L ...).
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _hndp_run_emulator)
  target_compile_definitions(hndp_run_test PRIVATE HNDP_RUN_EXE="$<TARGET_FILE:hndp-run>"
                                                   HNDP_RUN_EMULATOR="${_hndp_run_emulator}")
  unset(_hndp_run_emulator)
  add_dependencies(hndp_run_test hndp-run)
endif()
