hndp_add_gtest(NAME rl_env_test SOURCES scene_test.cpp rewards_test.cpp
               LIBS hndp::rl LABELS rl)
hndp_add_gtest(NAME rl_scripted_test SOURCES scripted_test.cpp
               LIBS hndp::rl LABELS rl)
