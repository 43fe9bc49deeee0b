hndp_add_gtest(NAME dmp_fit_test SOURCES dmp_fit_test.cpp LIBS hndp::trainer LABELS trainer)
