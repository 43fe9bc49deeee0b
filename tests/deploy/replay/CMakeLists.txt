# hndp::deploy's replay verdict and JUnit report, without the CLI
# (tests/cli/replay runs `hndp replay` end to end).
hndp_add_gtest(NAME deploy_replay_test SOURCES replay_verdict_test.cpp
  LIBS hndp::deploy hndp_test_scratch_dir LABELS "deploy;bridge")
