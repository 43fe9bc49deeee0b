hndp_add_gtest(NAME dmp_fit_test SOURCES dmp_fit_test.cpp LIBS hndp::trainer LABELS trainer)
hndp_add_gtest(NAME example_demo_test SOURCES example_demo_test.cpp LIBS hndp::trainer
               LABELS trainer)
