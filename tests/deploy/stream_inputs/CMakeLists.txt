# hndp::deploy's parsers for `hndp stream`: trajectory CSV files and
# --sim-fault specs (library tests; tests/cli/stream runs them through the CLI).
hndp_add_gtest(NAME stream_inputs_test SOURCES trajectory_csv_test.cpp sim_fault_test.cpp
  LIBS hndp::deploy hndp_test_scratch_dir LABELS "deploy;bridge")
