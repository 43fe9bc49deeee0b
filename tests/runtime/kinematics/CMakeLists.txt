hndp_add_gtest(NAME kinematics_test SOURCES kinematics_test.cpp
               LIBS hndp::runtime hndp_test_alloc_counter Eigen3::Eigen LABELS runtime)
