# hndp::deploy's drive session on simulated drives: bring-up, streaming, hold,
# injected faults, stop request, and where bad options stop it (library
# tests; tests/bridge/hndp_run and tests/cli/stream run it through the CLIs).
hndp_add_gtest(NAME deploy_drive_session_test SOURCES drive_session_test.cpp
  LIBS hndp::deploy hndp_test_scratch_dir LABELS "deploy;bridge")
