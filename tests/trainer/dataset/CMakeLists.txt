hndp_add_gtest(NAME trainer_dataset_test SOURCES dataset_test.cpp
               LIBS hndp::trainer hndp_test_scratch_dir LABELS trainer)
