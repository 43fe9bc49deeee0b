# Recording folders: round trip, atomic append, named errors for corrupted files.
hndp_add_gtest(NAME recording_test SOURCES recording_test.cpp
  LIBS hndp::recording hndp_test_scratch_dir LABELS "deploy;runtime")
