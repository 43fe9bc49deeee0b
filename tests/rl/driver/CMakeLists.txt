# rl/driver: run folders (resume bit for bit, refusals), the export of an NDP
# policy replayed through the runtime in MuJoCo against the trainer's
# deterministic episodes, the Wilson interval, context-seeded episodes.
hndp_add_gtest(NAME rl_driver_test SOURCES training_run_test.cpp export_replay_test.cpp
                                      success_interval_test.cpp
               LIBS hndp::rl_driver hndp_test_scratch_dir LABELS rl)
