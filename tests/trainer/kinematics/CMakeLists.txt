hndp_add_gtest(NAME trainer_kinematics_test SOURCES ik_test.cpp min_jerk_test.cpp trajectory_check_test.cpp
               LIBS hndp::trainer LABELS trainer)
