hndp_add_gtest(NAME trainer_dataset_test SOURCES dataset_test.cpp LIBS hndp::trainer LABELS trainer)
