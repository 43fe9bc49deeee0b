hndp_add_gtest(NAME rl_regions_test SOURCES regions_test.cpp LIBS hndp::rl LABELS rl)
