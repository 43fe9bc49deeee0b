hndp_add_gtest(NAME rl_frames_test SOURCES frames_test.cpp
               LIBS hndp::rl hndp_test_scratch_dir LABELS rl)
