hndp_add_gtest(NAME trainer_hndp_distill_test SOURCES distill_test.cpp
               LIBS hndp::trainer LABELS trainer)
