# hndp-run end to end on simulated drives (--bus sim): runtime + bridge only,
# so it also runs in HNDP_RUNTIME_ONLY and cross (aarch64) builds.
if(TARGET hndp-run)
  hndp_add_gtest(NAME hndp_run_test SOURCES hndp_run_test.cpp
    LIBS hndp_deploy hndp::recording LABELS bridge)
  target_compile_definitions(hndp_run_test PRIVATE HNDP_RUN_EXE="$<TARGET_FILE:hndp-run>")
  add_dependencies(hndp_run_test hndp-run)
endif()
